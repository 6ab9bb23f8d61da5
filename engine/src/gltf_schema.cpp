#include "gltf_schema.h"

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>

#include <nlohmann/json.hpp>

namespace obscura::detail {
namespace {

using Json = nlohmann::json;

enum class Kind : uint8_t { kObject, kArray, kString, kNumber, kIndex, kBool, kIndexMap };

struct Schema;
struct Field {
    const char* name;
    Kind kind;
    const Schema* object = nullptr;  // kObject, or kArray of objects: the element's fields
    Kind element = Kind::kNumber;    // kArray: the elements' kind
    int length = 0;                  // kArray of numbers: the required count, 0 = any
};
struct Schema {
    std::vector<Field> fields;
};

// The parts of glTF 2.0's schema that Obscura reads, and the extensions it implements.
const Schema kTextureTransform{{{"offset", Kind::kArray, nullptr, Kind::kNumber, 2},
                                {"rotation", Kind::kNumber},
                                {"scale", Kind::kArray, nullptr, Kind::kNumber, 2},
                                {"texCoord", Kind::kIndex}}};
const Schema kTextureInfoExtensions{{{"KHR_texture_transform", Kind::kObject, &kTextureTransform}}};
const Schema kTextureInfo{{{"index", Kind::kIndex}, {"texCoord", Kind::kIndex}, {"extensions", Kind::kObject, &kTextureInfoExtensions}}};
const Schema kNormalTextureInfo{
    {{"index", Kind::kIndex}, {"texCoord", Kind::kIndex}, {"scale", Kind::kNumber}, {"extensions", Kind::kObject, &kTextureInfoExtensions}}};
const Schema kOcclusionTextureInfo{
    {{"index", Kind::kIndex}, {"texCoord", Kind::kIndex}, {"strength", Kind::kNumber}, {"extensions", Kind::kObject, &kTextureInfoExtensions}}};
const Schema kPbr{{{"baseColorFactor", Kind::kArray, nullptr, Kind::kNumber, 4},
                   {"baseColorTexture", Kind::kObject, &kTextureInfo},
                   {"metallicFactor", Kind::kNumber},
                   {"roughnessFactor", Kind::kNumber},
                   {"metallicRoughnessTexture", Kind::kObject, &kTextureInfo}}};
const Schema kMaterial{{{"name", Kind::kString},
                        {"pbrMetallicRoughness", Kind::kObject, &kPbr},
                        {"normalTexture", Kind::kObject, &kNormalTextureInfo},
                        {"occlusionTexture", Kind::kObject, &kOcclusionTextureInfo},
                        {"emissiveTexture", Kind::kObject, &kTextureInfo},
                        {"emissiveFactor", Kind::kArray, nullptr, Kind::kNumber, 3},
                        {"alphaMode", Kind::kString},
                        {"alphaCutoff", Kind::kNumber},
                        {"doubleSided", Kind::kBool},
                        {"extensions", Kind::kObject}}};
const Schema kPrimitive{{{"attributes", Kind::kIndexMap},
                         {"indices", Kind::kIndex},
                         {"material", Kind::kIndex},
                         {"mode", Kind::kIndex},
                         {"targets", Kind::kArray, nullptr, Kind::kObject}}};
const Schema kMesh{{{"name", Kind::kString},
                    {"primitives", Kind::kArray, &kPrimitive, Kind::kObject},
                    {"weights", Kind::kArray, nullptr, Kind::kNumber}}};
const Schema kNode{{{"name", Kind::kString},
                    {"children", Kind::kArray, nullptr, Kind::kIndex},
                    {"mesh", Kind::kIndex},
                    {"camera", Kind::kIndex},
                    {"skin", Kind::kIndex},
                    {"matrix", Kind::kArray, nullptr, Kind::kNumber, 16},
                    {"translation", Kind::kArray, nullptr, Kind::kNumber, 3},
                    {"rotation", Kind::kArray, nullptr, Kind::kNumber, 4},
                    {"scale", Kind::kArray, nullptr, Kind::kNumber, 3}}};
const Schema kScene{{{"name", Kind::kString}, {"nodes", Kind::kArray, nullptr, Kind::kIndex}}};
const Schema kSparseIndices{{{"bufferView", Kind::kIndex}, {"byteOffset", Kind::kIndex}, {"componentType", Kind::kIndex}}};
const Schema kSparseValues{{{"bufferView", Kind::kIndex}, {"byteOffset", Kind::kIndex}}};
const Schema kSparse{{{"count", Kind::kIndex}, {"indices", Kind::kObject, &kSparseIndices}, {"values", Kind::kObject, &kSparseValues}}};
const Schema kAccessor{{{"bufferView", Kind::kIndex},
                        {"byteOffset", Kind::kIndex},
                        {"componentType", Kind::kIndex},
                        {"normalized", Kind::kBool},
                        {"count", Kind::kIndex},
                        {"type", Kind::kString},
                        {"max", Kind::kArray, nullptr, Kind::kNumber},
                        {"min", Kind::kArray, nullptr, Kind::kNumber},
                        {"sparse", Kind::kObject, &kSparse}}};
const Schema kBufferView{{{"buffer", Kind::kIndex},
                          {"byteOffset", Kind::kIndex},
                          {"byteLength", Kind::kIndex},
                          {"byteStride", Kind::kIndex},
                          {"target", Kind::kIndex}}};
const Schema kBuffer{{{"uri", Kind::kString}, {"byteLength", Kind::kIndex}}};
const Schema kTexture{{{"sampler", Kind::kIndex}, {"source", Kind::kIndex}, {"name", Kind::kString}}};
const Schema kImage{{{"uri", Kind::kString}, {"mimeType", Kind::kString}, {"bufferView", Kind::kIndex}, {"name", Kind::kString}}};
const Schema kSampler{{{"magFilter", Kind::kIndex}, {"minFilter", Kind::kIndex}, {"wrapS", Kind::kIndex}, {"wrapT", Kind::kIndex}}};
const Schema kPerspective{{{"yfov", Kind::kNumber}, {"znear", Kind::kNumber}, {"zfar", Kind::kNumber}, {"aspectRatio", Kind::kNumber}}};
const Schema kCamera{{{"type", Kind::kString}, {"perspective", Kind::kObject, &kPerspective}, {"orthographic", Kind::kObject}}};
const Schema kAsset{{{"version", Kind::kString}, {"generator", Kind::kString}, {"minVersion", Kind::kString}}};
const Schema kRoot{{{"asset", Kind::kObject, &kAsset},
                    {"scene", Kind::kIndex},
                    {"scenes", Kind::kArray, &kScene, Kind::kObject},
                    {"nodes", Kind::kArray, &kNode, Kind::kObject},
                    {"meshes", Kind::kArray, &kMesh, Kind::kObject},
                    {"accessors", Kind::kArray, &kAccessor, Kind::kObject},
                    {"bufferViews", Kind::kArray, &kBufferView, Kind::kObject},
                    {"buffers", Kind::kArray, &kBuffer, Kind::kObject},
                    {"materials", Kind::kArray, &kMaterial, Kind::kObject},
                    {"textures", Kind::kArray, &kTexture, Kind::kObject},
                    {"images", Kind::kArray, &kImage, Kind::kObject},
                    {"samplers", Kind::kArray, &kSampler, Kind::kObject},
                    {"cameras", Kind::kArray, &kCamera, Kind::kObject},
                    {"extensionsUsed", Kind::kArray, nullptr, Kind::kString},
                    {"extensionsRequired", Kind::kArray, nullptr, Kind::kString}}};

const std::set<std::string> kImplementedExtensions = {"KHR_mesh_quantization", "KHR_texture_transform", "KHR_materials_unlit",
                                                      "KHR_materials_emissive_strength", "KHR_lights_punctual"};

const char* describe(const Json& v) {
    switch (v.type()) {
        case Json::value_t::object: return "an object";
        case Json::value_t::array: return "an array";
        case Json::value_t::string: return "a string";
        case Json::value_t::boolean: return "a boolean";
        case Json::value_t::null: return "null";
        default: return "a number";
    }
}

const char* expected(Kind k) {
    switch (k) {
        case Kind::kObject: return "an object";
        case Kind::kArray: return "an array";
        case Kind::kString: return "a string";
        case Kind::kNumber: return "a number";
        case Kind::kIndex: return "an index (an integer >= 0)";
        case Kind::kBool: return "a boolean";
        case Kind::kIndexMap: return "an object of indices";
    }
    return "?";
}

bool isIndex(const Json& v) { return v.is_number_unsigned() || (v.is_number_integer() && v.get<int64_t>() >= 0); }

bool matches(const Json& v, Kind k) {
    switch (k) {
        case Kind::kObject:
        case Kind::kIndexMap: return v.is_object();
        case Kind::kArray: return v.is_array();
        case Kind::kString: return v.is_string();
        case Kind::kNumber: return v.is_number();
        case Kind::kIndex: return isIndex(v);
        case Kind::kBool: return v.is_boolean();
    }
    return false;
}

class Checker {
public:
    explicit Checker(std::vector<std::string>* out) : mOut(out) {}

    void object(const Json& v, const Schema& schema, const std::string& path) {
        for (const Field& f : schema.fields) {
            const auto it = v.find(f.name);
            if (it != v.end()) field(*it, f, path.empty() ? std::string(f.name) : path + "." + f.name);
        }
    }

private:
    void wrong(const std::string& path, Kind k, const Json& v) {
        std::string got = describe(v);
        if (k == Kind::kIndex && v.is_number()) got = v.dump();
        mOut->push_back(path + ": expected " + expected(k) + ", got " + got + "; ignored, as if absent");
    }

    void field(const Json& v, const Field& f, const std::string& path) {
        if (!matches(v, f.kind)) return wrong(path, f.kind, v);
        if (f.kind == Kind::kObject && f.object) return object(v, *f.object, path);
        if (f.kind == Kind::kIndexMap) {
            for (auto it = v.begin(); it != v.end(); ++it)
                if (!isIndex(*it)) wrong(path + "." + it.key(), Kind::kIndex, *it);
            return;
        }
        if (f.kind != Kind::kArray) return;
        if (f.length && int(v.size()) != f.length) {
            mOut->push_back(path + ": expected " + std::to_string(f.length) + " numbers, got " + std::to_string(v.size()) +
                            "; ignored, as if absent");
            return;
        }
        for (size_t i = 0; i < v.size(); ++i) {
            const std::string at = path + "[" + std::to_string(i) + "]";
            if (!matches(v[i], f.element)) {
                wrong(at, f.element, v[i]);
            } else if (f.element == Kind::kObject && f.object) {
                object(v[i], *f.object, at);
            }
        }
    }

    std::vector<std::string>* mOut;
};

// "materials[0], materials[2]" (the first eight, then how many more).
std::string listOf(const char* array, const std::vector<size_t>& indices) {
    std::string s;
    for (size_t i = 0; i < indices.size() && i < 8; ++i)
        s += (i ? ", " : "") + std::string(array) + "[" + std::to_string(indices[i]) + "]";
    if (indices.size() > 8) s += " and " + std::to_string(indices.size() - 8) + " more";
    return s;
}

// Material features the renderer does not draw, one warning per feature.
void materialFeatures(const Json& doc, std::vector<std::string>* out) {
    const auto materials = doc.find("materials");
    if (materials == doc.end() || !materials->is_array()) return;
    std::map<std::string, std::vector<size_t>> uses;  // feature -> materials
    for (size_t i = 0; i < materials->size(); ++i) {
        const Json& m = (*materials)[i];
        if (!m.is_object()) continue;
        if (const auto ext = m.find("extensions"); ext != m.end() && ext->is_object())
            for (auto it = ext->begin(); it != ext->end(); ++it)
                if (!kImplementedExtensions.count(it.key())) uses["extensions." + it.key()].push_back(i);
    }
    for (const auto& [feature, indices] : uses)
        out->push_back(listOf("materials", indices) + ": " + feature + " is not drawn (Obscura shades base colour, vertex colours, normal, occlusion, emissive and metallic-roughness textures and factors); ignored");
}

}  // namespace

namespace {

// The JSON text, or empty; *glbVersion is the binary header's version (0 for .gltf).
std::string readJson(const std::string& path, bool binary, uint32_t* glbVersion) {
    *glbVersion = 0;
    std::ifstream in(path, std::ios::binary);
    if (!in) return {};
    if (!binary) return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    // GLB: 12-byte header, then the JSON chunk's length and type.
    unsigned char head[20];
    if (!in.read(reinterpret_cast<char*>(head), sizeof head) || std::memcmp(head, "glTF", 4) != 0) return {};
    auto u32 = [&](int at) { return uint32_t(head[at]) | uint32_t(head[at + 1]) << 8 | uint32_t(head[at + 2]) << 16 | uint32_t(head[at + 3]) << 24; };
    *glbVersion = u32(4);
    const uint32_t fileLength = u32(8), chunkLength = u32(12), chunkType = u32(16);
    if (*glbVersion != 2 || chunkType != 0x4E4F534Au || chunkLength > fileLength) return {};
    // Against the bytes really there, not the header's claim: a 25-byte file
    // declaring a 486 MB chunk allocated and zeroed it all (2.7 s).
    std::error_code ec;
    const uintmax_t actual = std::filesystem::file_size(path, ec);
    if (ec || actual < sizeof head || chunkLength > actual - sizeof head) return {};
    std::string json(chunkLength, '\0');
    if (!in.read(json.data(), std::streamsize(chunkLength))) return {};
    return json;
}

bool declaresGltf1(const Json& doc) {
    if (const auto asset = doc.find("asset"); asset != doc.end() && asset->is_object())
        if (const auto v = asset->find("version"); v != asset->end() && v->is_string() && v->get<std::string>().rfind("1.", 0) == 0)
            return true;
    for (const char* key : {"meshes", "accessors", "nodes"})
        if (const auto c = doc.find(key); c != doc.end() && c->is_object()) return true;
    return false;
}

}  // namespace

namespace {

// Every buffer view an image reads within its buffer: byteOffset + byteLength <=
// byteLength. (Views of vertex data are checked against the bytes actually there,
// by the accessor reader; some files in the wild declare too short a buffer.)
void bufferViewRanges(const Json& doc, std::vector<std::string>* errors) {
    const auto buffers = doc.find("buffers"), views = doc.find("bufferViews"), images = doc.find("images");
    if (buffers == doc.end() || views == doc.end() || images == doc.end() || !buffers->is_array() || !views->is_array() ||
        !images->is_array())
        return;
    std::set<size_t> imageViews;
    for (const Json& image : *images)
        if (image.is_object())
            if (const auto v = image.find("bufferView"); v != image.end() && v->is_number_unsigned()) imageViews.insert(v->get<size_t>());
    auto unsignedField = [](const Json& o, const char* key, uint64_t fallback) -> std::optional<uint64_t> {
        const auto it = o.find(key);
        if (it == o.end()) return fallback;
        if (!it->is_number_unsigned() && !(it->is_number_integer() && it->get<int64_t>() >= 0)) return std::nullopt;
        return it->get<uint64_t>();
    };
    for (size_t i = 0; i < views->size(); ++i) {
        const Json& v = (*views)[i];
        if (!v.is_object() || !imageViews.count(i)) continue;
        const auto buffer = unsignedField(v, "buffer", UINT64_MAX), offset = unsignedField(v, "byteOffset", 0),
                   length = unsignedField(v, "byteLength", 0);
        if (!buffer || !offset || !length || *buffer >= buffers->size() || !(*buffers)[*buffer].is_object()) continue;
        const auto size = unsignedField((*buffers)[*buffer], "byteLength", 0);
        if (!size || *offset > UINT64_MAX - *length) continue;
        if (*offset + *length > *size)
            errors->push_back("bufferViews[" + std::to_string(i) + "]: byteOffset + byteLength (" + std::to_string(*offset + *length) +
                              ") exceeds buffers[" + std::to_string(*buffer) + "].byteLength (" + std::to_string(*size) + ")");
    }
}

}  // namespace

GltfPreflight preflightGltf(const std::string& path, bool binary) {
    GltfPreflight out;
    uint32_t glbVersion = 0;
    const Json doc = Json::parse(readJson(path, binary, &glbVersion), nullptr, /*allow_exceptions=*/false);
    out.gltf1 = glbVersion == 1;
    if (!doc.is_object()) return out;
    out.gltf1 = out.gltf1 || declaresGltf1(doc);
    if (const auto required = doc.find("extensionsRequired"); required != doc.end() && required->is_array())
        for (const Json& e : *required)
            if (e.is_string()) out.extensionsRequired.push_back(e.get<std::string>());
    Checker(&out.warnings).object(doc, kRoot, "");
    if (const auto used = doc.find("extensionsUsed"); used != doc.end() && used->is_array())
        for (const Json& e : *used)
            if (e.is_string() && !kImplementedExtensions.count(e.get<std::string>()))
                out.warnings.push_back("extensionsUsed: " + e.get<std::string>() + " is not implemented; drawn without it");
    materialFeatures(doc, &out.warnings);
    bufferViewRanges(doc, &out.errors);
    return out;
}

}  // namespace obscura::detail
