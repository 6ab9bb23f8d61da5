#include "obscura/gltf_loader.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <tiny_gltf.h>

#include "core/api_guard.h"
#include "core/matrix_checks.h"
#include "core/portable_math.h"
#include "gltf_accessor.h"
#include "gltf_schema.h"

namespace obscura {
namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
    for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

// Extensions whose absence would make us render the file wrongly, but that we implement.
bool extensionSupported(const std::string& name) { return name == "KHR_mesh_quantization"; }

// Image budget: each image at most 16384 x 16384 and 64 Mpixel, all images of a
// file at most 256 Mpixel (1 GiB decoded). The declared size is read from the
// PNG or JPEG header before anything is decoded, so a 65536^2 header costs nothing.
constexpr uint64_t kMaxImagePixels = uint64_t(64) << 20;
constexpr uint64_t kMaxTotalImagePixels = uint64_t(256) << 20;

struct ImageBudget {
    uint64_t decodedPixels = 0;
    std::vector<std::string> warnings;
};

bool headerSize(const unsigned char* b, int n, uint32_t* w, uint32_t* h) {
    auto be32 = [&](int i) { return uint32_t(b[i]) << 24 | uint32_t(b[i + 1]) << 16 | uint32_t(b[i + 2]) << 8 | b[i + 3]; };
    if (n >= 24 && b[0] == 0x89 && b[1] == 'P' && b[2] == 'N' && b[3] == 'G') {
        *w = be32(16);
        *h = be32(20);
        return true;
    }
    if (n >= 4 && b[0] == 0xFF && b[1] == 0xD8) {  // JPEG: find a start-of-frame segment
        int i = 2;
        while (i + 9 < n) {
            if (b[i] != 0xFF) return false;
            const int marker = b[i + 1];
            const int len = int(b[i + 2]) << 8 | b[i + 3];
            if (marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC) {
                *h = uint32_t(b[i + 5]) << 8 | b[i + 6];
                *w = uint32_t(b[i + 7]) << 8 | b[i + 8];
                return true;
            }
            i += 2 + len;
        }
    }
    return false;
}

// Returns true even when an image is refused (the file still loads, without
// that texture, and says so): tinygltf would otherwise fail the whole file.
bool loadImage(tinygltf::Image* image, const int index, std::string* err, std::string* warn, int reqWidth,
               int reqHeight, const unsigned char* bytes, int size, void* user) {
    auto* budget = static_cast<ImageBudget*>(user);
    const std::string where = "images[" + std::to_string(index) + "]";
    uint32_t w = 0, h = 0;
    if (!headerSize(bytes, size, &w, &h)) {
        budget->warnings.push_back(where + ": not a PNG or JPEG image; texture ignored");
        return true;
    }
    const uint64_t pixels = uint64_t(w) * h;
    if (w == 0 || h == 0 || w > 16384 || h > 16384 || pixels > kMaxImagePixels ||
        budget->decodedPixels + pixels > kMaxTotalImagePixels) {
        budget->warnings.push_back(where + ": declared size " + std::to_string(w) + "x" + std::to_string(h) +
                                   " exceeds the image budget (16384^2, 64 Mpixel each, 256 Mpixel per file); texture ignored");
        return true;
    }
    budget->decodedPixels += pixels;
    std::string e, wn;
    // tinygltf's stb-based decoder, which converts to 4 channels by default.
    const bool ok = tinygltf::LoadImageData(image, index, &e, &wn, reqWidth, reqHeight, bytes, size, nullptr);
    (void)err;
    (void)warn;
    if (!ok || image->bits != 8 || image->component != 4) {
        budget->warnings.push_back(where + ": could not be decoded" + (e.empty() ? "" : " (" + e + ")") + "; texture ignored");
        image->image.clear();
        image->width = image->height = 0;
    }
    return true;
}

glm::mat4 nodeMatrix(const tinygltf::Node& n) {
    if (n.matrix.size() == 16) {
        glm::mat4 m;
        for (int i = 0; i < 16; ++i) glm::value_ptr(m)[i] = float(n.matrix[size_t(i)]);  // column-major, like glTF
        return m;
    }
    glm::mat4 m(1.0f);
    if (n.translation.size() == 3)
        m = glm::translate(m, glm::vec3(float(n.translation[0]), float(n.translation[1]), float(n.translation[2])));
    if (n.rotation.size() == 4) {
        const glm::quat q(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]), float(n.rotation[2]));
        m = m * glm::mat4_cast(glm::normalize(q));
    }
    if (n.scale.size() == 3) m = glm::scale(m, glm::vec3(float(n.scale[0]), float(n.scale[1]), float(n.scale[2])));
    return m;
}

// Area-weighted vertex normals over the triangles that share each vertex: the
// replacement for a zero or non-finite normal in the file.
std::vector<float> computeNormals(const std::vector<float>& pos, const std::vector<uint32_t>& idx) {
    std::vector<glm::vec3> acc(pos.size() / 3, glm::vec3(0.0f));
    for (size_t t = 0; t + 2 < idx.size(); t += 3) {
        const glm::vec3 a(pos[3 * idx[t]], pos[3 * idx[t] + 1], pos[3 * idx[t] + 2]);
        const glm::vec3 b(pos[3 * idx[t + 1]], pos[3 * idx[t + 1] + 1], pos[3 * idx[t + 1] + 2]);
        const glm::vec3 c(pos[3 * idx[t + 2]], pos[3 * idx[t + 2] + 1], pos[3 * idx[t + 2] + 2]);
        const glm::vec3 n = glm::cross(b - a, c - a);  // length = 2 x area
        for (int k = 0; k < 3; ++k) acc[idx[t + size_t(k)]] += n;
    }
    std::vector<float> out(pos.size());
    for (size_t v = 0; v < acc.size(); ++v) {
        const float len = glm::length(acc[v]);
        const glm::vec3 n = len > 0.0f && std::isfinite(len) ? acc[v] / len : glm::vec3(0, 1, 0);
        out[3 * v] = n.x; out[3 * v + 1] = n.y; out[3 * v + 2] = n.z;
    }
    return out;
}

// Per-vertex tangents from texture coordinates (Lengyel's method: each
// triangle's uv-aligned direction, area-weighted, summed at its vertices, made
// orthogonal to the normal; w = the handedness of the sums). glTF's v runs
// down the image and its normal maps' green up it, so the bitangent that w
// orients is -dp/dv (as MikkTSpace on flipped v gives it). MikkTSpace,
// which the glTF spec recommends, gives the same frames on meshes whose
// triangles agree in handedness around each vertex; it also splits vertices
// where they do not, which this does not.
std::vector<float> computeTangents(const std::vector<float>& pos, const std::vector<float>& normals, const std::vector<float>& uv,
                                   const std::vector<uint32_t>& idx) {
    const size_t n = pos.size() / 3;
    std::vector<glm::dvec3> tan(n, glm::dvec3(0.0)), bit(n, glm::dvec3(0.0));
    for (size_t t = 0; t + 2 < idx.size(); t += 3) {
        const uint32_t i[3] = {idx[t], idx[t + 1], idx[t + 2]};
        auto p = [&](int k) { return glm::dvec3(pos[3 * i[k]], pos[3 * i[k] + 1], pos[3 * i[k] + 2]); };
        auto q = [&](int k) { return glm::dvec2(uv[2 * i[k]], uv[2 * i[k] + 1]); };
        const glm::dvec3 e1 = p(1) - p(0), e2 = p(2) - p(0);
        const glm::dvec2 d1 = q(1) - q(0), d2 = q(2) - q(0);
        const double det = d1.x * d2.y - d2.x * d1.y;
        if (!(std::fabs(det) > 0.0) || !std::isfinite(det)) continue;
        // Scaled by |det| / det: area-weighted (the cross of the edges' uv parts).
        const double s = det > 0 ? 1.0 : -1.0;
        const glm::dvec3 tdir = (e1 * d2.y - e2 * d1.y) * s, bdir = (e1 * d2.x - e2 * d1.x) * s;
        for (const uint32_t v : i) {
            tan[v] += tdir;
            bit[v] += bdir;
        }
    }
    std::vector<float> out(4 * n);
    for (size_t v = 0; v < n; ++v) {
        const glm::dvec3 nv = normals.size() == pos.size() ? glm::dvec3(normals[3 * v], normals[3 * v + 1], normals[3 * v + 2]) : glm::dvec3(0.0);
        glm::dvec3 t = tan[v] - nv * glm::dot(nv, tan[v]);
        const double len = glm::length(t);
        t = len > 0.0 && std::isfinite(len) ? t / len : glm::dvec3(1, 0, 0);
        const double w = glm::dot(glm::cross(nv, t), bit[v]) < 0.0 ? -1.0 : 1.0;
        out[4 * v] = float(t.x), out[4 * v + 1] = float(t.y), out[4 * v + 2] = float(t.z), out[4 * v + 3] = float(w);
    }
    return out;
}

class Loader {
public:
    Loader(const std::string& path, const tinygltf::Model& model, GltfLoadResult* out)
        : mPath(path), mModel(model), mOut(out) {}

    Status run(int sceneIndex);

private:
    Status err(const std::string& what) const { return Status::error(StatusCode::kBadInput, mPath + ": " + what); }
    void warn(const std::string& what) { mOut->warnings.push_back(what); }
    //! extras.semantic_id when it is an integer >= 0 (else a warning, and `inherited`).
    int semanticIdOf(const tinygltf::Value& extras, const std::string& where, int inherited) {
        if (!extras.IsObject() || !extras.Has("semantic_id")) return inherited;
        const tinygltf::Value& v = extras.Get("semantic_id");
        if (v.IsNumber() || v.IsInt()) {
            const double d = v.GetNumberAsDouble();
            if (d >= 0 && d <= 2147483647.0 && d == double(int(d))) return int(d);
        }
        warn(where + ": extras.semantic_id is not an integer >= 0; ignored");
        return inherited;
    }
    Status buildPrimitive(int meshIndex, int primIndex, uint32_t* meshOut, bool* skipped);
    uint32_t material(int index);
    void emissive(const tinygltf::Material& g, int index, Material* m);
    void light(const tinygltf::Value& ext, const std::string& where, const glm::mat4& world);
    //! `linear`: data (a normal map), not sRGB colour.
    int texture(int gltfTexture, bool linear = false);
    Status readTexcoords(const tinygltf::Primitive& p, const std::string& where, Mesh* mesh);
    Status readUv(const tinygltf::Primitive& p, int texCoord, const tinygltf::ExtensionMap& extensions, const std::string& where,
                  const Mesh& mesh, std::vector<float>* uv);
    Status readColors(const tinygltf::Primitive& p, const std::string& where, Mesh* mesh);

    const std::string& mPath;
    const tinygltf::Model& mModel;
    GltfLoadResult* mOut;
    std::map<std::pair<int, int>, int> mPrimitiveMesh;  // (mesh, primitive) -> scene mesh, -1 = skipped
    std::map<int, uint32_t> mMaterials;
    std::map<std::pair<int, bool>, int> mTextures;  // glTF texture, linear -> scene texture (-1: unusable)
    size_t mTrianglePrimitives = 0;  // triangle-mode primitives met, valid or not
    bool mWarnedLines = false, mWarnedSkins = false;
    size_t mRepairedNormals = 0, mDroppedTriangles = 0;
};

int Loader::texture(int index, bool linear) {
    if (index < 0) return -1;
    if (auto it = mTextures.find({index, linear}); it != mTextures.end()) return it->second;
    int id = -1;
    const std::string where = "textures[" + std::to_string(index) + "]";
    if (size_t(index) >= mModel.textures.size()) {
        warn(where + " does not exist; texture ignored");
    } else {
        const tinygltf::Texture& t = mModel.textures[size_t(index)];
        if (t.source < 0 || size_t(t.source) >= mModel.images.size()) {
            warn(where + ": no image source; texture ignored");
        } else {
            const tinygltf::Image& img = mModel.images[size_t(t.source)];
            if (img.width > 0 && img.height > 0 && img.image.size() == size_t(img.width) * size_t(img.height) * 4) {
                std::vector<uint32_t> texels(size_t(img.width) * size_t(img.height));
                std::memcpy(texels.data(), img.image.data(), img.image.size());
                Texture tex = makeTexture(std::move(texels), img.width, img.height, linear);
                if (t.sampler >= 0 && size_t(t.sampler) < mModel.samplers.size()) {
                    const tinygltf::Sampler& smp = mModel.samplers[size_t(t.sampler)];
                    auto wrap = [](int w) {
                        return w == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE ? TextureWrap::kClampToEdge
                               : w == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT ? TextureWrap::kMirroredRepeat : TextureWrap::kRepeat;
                    };
                    tex.wrapS = wrap(smp.wrapS);
                    tex.wrapT = wrap(smp.wrapT);
                    tex.magNearest = smp.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST;
                    tex.minNearest = smp.minFilter == TINYGLTF_TEXTURE_FILTER_NEAREST ||
                                     smp.minFilter == TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST ||
                                     smp.minFilter == TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR;
                    tex.mipmapped = !(smp.minFilter == TINYGLTF_TEXTURE_FILTER_NEAREST ||
                                      smp.minFilter == TINYGLTF_TEXTURE_FILTER_LINEAR);
                }
                mOut->scene.textures.push_back(std::move(tex));
                id = int(mOut->scene.textures.size() - 1);
            } else {
                warn(where + ": image " + std::to_string(t.source) + " has no decoded pixels; texture ignored");
            }
        }
    }
    mTextures[{index, linear}] = id;
    return id;
}

// TEXCOORD_n of a texture reference (its texCoord, with KHR_texture_transform's
// offset, rotation, scale and texCoord override baked in: a primitive has one
// material). Leaves *uv empty, with a warning, when the set is unusable.
Status Loader::readUv(const tinygltf::Primitive& p, int texCoord, const tinygltf::ExtensionMap& extensions, const std::string& where,
                      const Mesh& mesh, std::vector<float>* uv) {
    uv->clear();
    int set = texCoord;
    glm::mat3 xf(1.0f);
    if (auto ext = extensions.find("KHR_texture_transform"); ext != extensions.end() && ext->second.IsObject()) {
        const tinygltf::Value& v = ext->second;
        auto num = [&](const tinygltf::Value& a, int i, double d) {
            return a.IsArray() && a.ArrayLen() > size_t(i) && a.Get(i).IsNumber() ? a.Get(i).GetNumberAsDouble() : d;
        };
        const double ox = v.Has("offset") ? num(v.Get("offset"), 0, 0) : 0, oy = v.Has("offset") ? num(v.Get("offset"), 1, 0) : 0;
        const double sx = v.Has("scale") ? num(v.Get("scale"), 0, 1) : 1, sy = v.Has("scale") ? num(v.Get("scale"), 1, 1) : 1;
        const double r = v.Has("rotation") && v.Get("rotation").IsNumber() ? v.Get("rotation").GetNumberAsDouble() : 0;
        if (v.Has("texCoord") && v.Get("texCoord").IsInt()) set = v.Get("texCoord").Get<int>();
        // glTF: matrix = T * R * S with R = [cos sin; -sin cos] (column vectors, uv' = M uv).
        const glm::mat3 T(1, 0, 0, 0, 1, 0, float(ox), float(oy), 1);
        const float c = float(portable::cos(r)), s = float(portable::sin(r));
        const glm::mat3 R(c, -s, 0, s, c, 0, 0, 0, 1);
        const glm::mat3 S(float(sx), 0, 0, 0, float(sy), 0, 0, 0, 1);
        xf = T * R * S;
    }
    auto it = p.attributes.find("TEXCOORD_" + std::to_string(set));
    if (it == p.attributes.end()) {
        warn(where + ": the texture needs TEXCOORD_" + std::to_string(set) + ", which is missing; not drawn");
        return Status::success();
    }
    std::vector<float> out;
    if (Status s = gltf::readFloats(mModel, it->second, 2, &out); !s.ok()) return err(where + ": " + s.message);
    if (out.size() / 2 != mesh.numVertices()) {
        warn(where + ": TEXCOORD_" + std::to_string(set) + " count differs from POSITION; not drawn");
        return Status::success();
    }
    for (size_t i = 0; i < out.size(); i += 2) {
        const glm::vec3 q = xf * glm::vec3(out[i], out[i + 1], 1.0f);
        out[i] = std::isfinite(q.x) ? q.x : 0.0f;
        out[i + 1] = std::isfinite(q.y) ? q.y : 0.0f;
    }
    *uv = std::move(out);
    return Status::success();
}

// The base colour, occlusion, emissive, metallic-roughness and normal textures' coordinates, and the normal texture's
// tangents (TANGENT, else computed from its coordinates).
Status Loader::readTexcoords(const tinygltf::Primitive& p, const std::string& where, Mesh* mesh) {
    if (p.material < 0 || size_t(p.material) >= mModel.materials.size()) return Status::success();
    const tinygltf::Material& m = mModel.materials[size_t(p.material)];
    const tinygltf::TextureInfo& base = m.pbrMetallicRoughness.baseColorTexture;
    if (base.index >= 0)
        if (Status s = readUv(p, base.texCoord, base.extensions, where + " (base colour)", *mesh, &mesh->texcoords); !s.ok()) return s;
    const tinygltf::OcclusionTextureInfo& occlusion = m.occlusionTexture;
    if (occlusion.index >= 0)
        if (Status s = readUv(p, occlusion.texCoord, occlusion.extensions, where + " (occlusion texture)", *mesh, &mesh->occlusionTexcoords);
            !s.ok())
            return s;
    const tinygltf::TextureInfo& emissive = m.emissiveTexture;
    if (emissive.index >= 0)
        if (Status s = readUv(p, emissive.texCoord, emissive.extensions, where + " (emissive texture)", *mesh, &mesh->emissiveTexcoords);
            !s.ok())
            return s;
    const tinygltf::TextureInfo& metalRough = m.pbrMetallicRoughness.metallicRoughnessTexture;
    if (metalRough.index >= 0)
        if (Status s = readUv(p, metalRough.texCoord, metalRough.extensions, where + " (metallic-roughness texture)", *mesh,
                              &mesh->metallicRoughnessTexcoords);
            !s.ok())
            return s;
    const tinygltf::NormalTextureInfo& normal = m.normalTexture;
    if (normal.index < 0) return Status::success();
    if (Status s = readUv(p, normal.texCoord, normal.extensions, where + " (normal texture)", *mesh, &mesh->normalTexcoords); !s.ok())
        return s;
    if (mesh->normalTexcoords.empty()) return Status::success();
    if (auto it = p.attributes.find("TANGENT"); it != p.attributes.end()) {
        std::vector<float> t;
        if (Status s = gltf::readFloats(mModel, it->second, 4, &t); !s.ok()) return err(where + ".attributes.TANGENT: " + s.message);
        bool finite = t.size() == size_t(mesh->numVertices()) * 4;
        for (size_t i = 0; finite && i < t.size(); ++i) finite = std::isfinite(t[i]);
        if (finite) {
            mesh->tangents = std::move(t);
            return Status::success();
        }
        warn(where + ".attributes.TANGENT: not one finite VEC4 per vertex; computed from the texture coordinates instead");
    }
    mesh->tangents = computeTangents(mesh->positions, mesh->normals, mesh->normalTexcoords, mesh->indices);
    return Status::success();
}

// COLOR_0 as linear RGBA (VEC3 gets alpha 1; unsigned normalized components
// are converted by readFloats). Set 1 and beyond are not drawn, as the spec allows.
Status Loader::readColors(const tinygltf::Primitive& p, const std::string& where, Mesh* mesh) {
    const auto it = p.attributes.find("COLOR_0");
    if (it == p.attributes.end()) return Status::success();
    const int index = it->second;
    if (index < 0 || size_t(index) >= mModel.accessors.size()) return err(where + ".attributes.COLOR_0: not an accessor index");
    const int type = mModel.accessors[size_t(index)].type;
    if (type != TINYGLTF_TYPE_VEC3 && type != TINYGLTF_TYPE_VEC4) {
        warn(where + ".attributes.COLOR_0: accessors[" + std::to_string(index) + "] is not VEC3 or VEC4; vertex colours ignored");
        return Status::success();
    }
    const int components = type == TINYGLTF_TYPE_VEC3 ? 3 : 4;
    std::vector<float> c;
    if (Status s = gltf::readFloats(mModel, index, components, &c); !s.ok()) return err(where + ".attributes.COLOR_0: " + s.message);
    if (c.size() / size_t(components) != mesh->numVertices()) {
        warn(where + ".attributes.COLOR_0: count differs from POSITION; vertex colours ignored");
        return Status::success();
    }
    mesh->colors.resize(size_t(mesh->numVertices()) * 4);
    bool clamped = false;
    for (size_t v = 0; v < mesh->numVertices(); ++v)
        for (int k = 0; k < 4; ++k) {
            const float x = k < components ? c[v * size_t(components) + size_t(k)] : 1.0f;
            const float y = std::isfinite(x) ? std::clamp(x, 0.0f, 1.0f) : 0.0f;
            clamped = clamped || y != x;
            mesh->colors[v * 4 + size_t(k)] = y;
        }
    if (clamped) warn(where + ".attributes.COLOR_0: values outside [0, 1] (or not finite) clamped");
    return Status::success();
}

// A node's KHR_lights_punctual light, placed by the node's transform (it
// points down the node's -Z); a malformed one is warned and skipped.
void Loader::light(const tinygltf::Value& ext, const std::string& where, const glm::mat4& world) {
    const tinygltf::Value& index = ext.Get("light");
    if (!index.IsInt() || index.GetNumberAsInt() < 0 || size_t(index.GetNumberAsInt()) >= mModel.lights.size()) {
        warn(where + ".extensions.KHR_lights_punctual.light: not an index of the file's lights; no light");
        return;
    }
    const tinygltf::Light& g = mModel.lights[size_t(index.GetNumberAsInt())];
    const std::string name = "extensions.KHR_lights_punctual.lights[" + std::to_string(index.GetNumberAsInt()) + "]";
    Light l;
    if (g.type == "directional") l.type = Light::Type::kDirectional;
    else if (g.type == "point") l.type = Light::Type::kPoint;
    else if (g.type == "spot") l.type = Light::Type::kSpot;
    else {
        warn(name + ".type: '" + g.type + "' is not directional, point or spot; no light");
        return;
    }
    if (g.color.size() == 3) l.color = glm::vec3(float(g.color[0]), float(g.color[1]), float(g.color[2]));
    l.intensity = float(g.intensity);
    l.range = float(g.range);
    l.innerConeAngle = float(g.spot.innerConeAngle);
    l.outerConeAngle = float(g.spot.outerConeAngle);
    const bool colourOk = std::isfinite(l.color.x) && std::isfinite(l.color.y) && std::isfinite(l.color.z) &&
                          glm::all(glm::greaterThanEqual(l.color, glm::vec3(0.0f)));
    if (!colourOk || !std::isfinite(l.intensity) || l.intensity < 0.0f || !std::isfinite(l.range) || l.range < 0.0f) {
        warn(name + ": color, intensity and range must be finite and >= 0; no light");
        return;
    }
    if (l.type == Light::Type::kSpot && !(l.innerConeAngle >= 0.0f && l.innerConeAngle < l.outerConeAngle && l.outerConeAngle <= 1.5707964f)) {
        warn(name + ".spot: needs 0 <= innerConeAngle < outerConeAngle <= pi/2; no light");
        return;
    }
    l.position = glm::vec3(world[3]);
    const glm::vec3 forward = -glm::vec3(world[2]);
    if (!(glm::length(forward) > 0.0f)) {
        warn(where + ": a light under a degenerate transform; no light");
        return;
    }
    l.direction = glm::normalize(forward);
    mOut->scene.lights.push_back(l);
}

// emissiveFactor times KHR_materials_emissive_strength; a bad value is warned and dropped.
void Loader::emissive(const tinygltf::Material& g, int index, Material* m) {
    const std::string where = "materials[" + std::to_string(index) + "]";
    glm::vec3 factor(0.0f);
    if (g.emissiveFactor.size() == 3) factor = glm::vec3(float(g.emissiveFactor[0]), float(g.emissiveFactor[1]), float(g.emissiveFactor[2]));
    if (!(std::isfinite(factor.x) && std::isfinite(factor.y) && std::isfinite(factor.z)) || glm::any(glm::lessThan(factor, glm::vec3(0.0f)))) {
        warn(where + ".emissiveFactor: expected three finite numbers >= 0; no emission");
        factor = glm::vec3(0.0f);
    }
    float strength = 1.0f;
    if (const auto ext = g.extensions.find("KHR_materials_emissive_strength"); ext != g.extensions.end()) {
        const tinygltf::Value& v = ext->second.Get("emissiveStrength");
        if (v.IsNumber() && std::isfinite(v.GetNumberAsDouble()) && v.GetNumberAsDouble() >= 0.0) {
            strength = float(v.GetNumberAsDouble());
        } else if (ext->second.Has("emissiveStrength")) {
            warn(where + ".extensions.KHR_materials_emissive_strength.emissiveStrength: expected a number >= 0; 1 used");
        }
    }
    m->emissive = factor * strength;
}

uint32_t Loader::material(int index) {
    auto it = mMaterials.find(index);
    if (it != mMaterials.end()) return it->second;
    Material m;
    m.metallicRoughness = true;  // glTF's default material too: metallic 1, roughness 1
    if (index >= 0 && size_t(index) < mModel.materials.size()) {
        const tinygltf::Material& g = mModel.materials[size_t(index)];
        const std::string where = "materials[" + std::to_string(index) + "].pbrMetallicRoughness.";
        auto factor = [&](double v, const char* name) {
            if (std::isfinite(v) && v >= 0.0 && v <= 1.0) return float(v);
            warn(where + name + ": expected a number in [0, 1]; 1 used");
            return 1.0f;
        };
        m.metallic = factor(g.pbrMetallicRoughness.metallicFactor, "metallicFactor");
        m.roughness = factor(g.pbrMetallicRoughness.roughnessFactor, "roughnessFactor");
        const auto& f = g.pbrMetallicRoughness.baseColorFactor;
        if (f.size() == 4) m.baseColor = glm::vec4(float(f[0]), float(f[1]), float(f[2]), float(f[3]));
        for (int c = 0; c < 4; ++c)
            if (!std::isfinite(m.baseColor[c])) m.baseColor[c] = 1.0f;
        m.baseColor = glm::clamp(m.baseColor, glm::vec4(0.0f), glm::vec4(1.0f));
        m.doubleSided = g.doubleSided;
        m.baseColorTexture = texture(g.pbrMetallicRoughness.baseColorTexture.index);
        m.normalTexture = texture(g.normalTexture.index, true);
        m.occlusionTexture = texture(g.occlusionTexture.index, true);
        m.emissiveTexture = texture(g.emissiveTexture.index);
        m.metallicRoughnessTexture = texture(g.pbrMetallicRoughness.metallicRoughnessTexture.index, true);
        if (std::isfinite(g.occlusionTexture.strength) && g.occlusionTexture.strength >= 0.0 && g.occlusionTexture.strength <= 1.0) {
            m.occlusionStrength = float(g.occlusionTexture.strength);
        } else {
            warn("materials[" + std::to_string(index) + "].occlusionTexture.strength: expected a number in [0, 1]; 1 used");
        }
        if (std::isfinite(g.normalTexture.scale) && std::fabs(g.normalTexture.scale) < 1e6) {
            m.normalScale = float(g.normalTexture.scale);
        } else {
            warn("materials[" + std::to_string(index) + "].normalTexture.scale: expected a finite number; 1 used");
        }
        if (g.alphaMode == "MASK") m.alphaCutoff = std::isfinite(g.alphaCutoff) ? float(g.alphaCutoff) : 0.5f;
        emissive(g, index, &m);
        m.unlit = g.extensions.count("KHR_materials_unlit") > 0;
        m.alphaBlend = g.alphaMode == "BLEND";
    }
    mOut->scene.materials.push_back(m);
    const uint32_t id = uint32_t(mOut->scene.materials.size() - 1);
    mMaterials[index] = id;
    return id;
}

Status Loader::buildPrimitive(int meshIndex, int primIndex, uint32_t* meshOut, bool* skipped) {
    const auto key = std::make_pair(meshIndex, primIndex);
    if (auto it = mPrimitiveMesh.find(key); it != mPrimitiveMesh.end()) {
        *skipped = it->second < 0;
        *meshOut = uint32_t(std::max(it->second, 0));
        return Status::success();
    }
    const tinygltf::Primitive& p = mModel.meshes[size_t(meshIndex)].primitives[size_t(primIndex)];
    const std::string where = "meshes[" + std::to_string(meshIndex) + "].primitives[" + std::to_string(primIndex) + "]";
    *skipped = true;
    mPrimitiveMesh[key] = -1;
    if (p.mode != TINYGLTF_MODE_TRIANGLES && p.mode != TINYGLTF_MODE_TRIANGLE_STRIP && p.mode != TINYGLTF_MODE_TRIANGLE_FAN) {
        if (!mWarnedLines) warn(where + ": point and line primitives are skipped (mode " + std::to_string(p.mode) + ")");
        mWarnedLines = true;
        return Status::success();
    }
    ++mTrianglePrimitives;
    auto posIt = p.attributes.find("POSITION");
    if (posIt == p.attributes.end()) {
        warn(where + ": no POSITION attribute; skipped");
        return Status::success();
    }
    Mesh mesh;
    if (Status s = gltf::readFloats(mModel, posIt->second, 3, &mesh.positions); !s.ok()) return err(where + ": " + s.message);
    const size_t numVerts = mesh.positions.size() / 3;
    std::vector<uint32_t> idx;
    if (p.indices >= 0) {
        if (Status s = gltf::readIndices(mModel, p.indices, &idx); !s.ok()) return err(where + ": " + s.message);
    } else {
        idx.resize(numVerts);
        for (size_t i = 0; i < numVerts; ++i) idx[i] = uint32_t(i);
    }
    // Assemble a triangle list (glTF 2.0 3.7.2.1 for strip and fan vertex order).
    std::vector<uint32_t>& tri = mesh.indices;
    if (p.mode == TINYGLTF_MODE_TRIANGLES) {
        tri.assign(idx.begin(), idx.begin() + ptrdiff_t(idx.size() / 3 * 3));
    } else if (p.mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        for (size_t i = 0; i + 2 < idx.size(); ++i) {
            const size_t a = i, b = i + 1 + i % 2, c = i + 2 - i % 2;
            tri.insert(tri.end(), {idx[a], idx[b], idx[c]});
        }
    } else {
        for (size_t i = 1; i + 1 < idx.size(); ++i) tri.insert(tri.end(), {idx[0], idx[i], idx[i + 1]});
    }
    // Drop triangles with out-of-range indices or non-finite corners.
    size_t kept = 0, dropped = 0;
    auto vertexOk = [&](uint32_t v) {
        return v < numVerts && std::isfinite(mesh.positions[3 * v]) && std::isfinite(mesh.positions[3 * v + 1]) &&
               std::isfinite(mesh.positions[3 * v + 2]);
    };
    for (size_t t = 0; t + 2 < tri.size(); t += 3) {
        if (vertexOk(tri[t]) && vertexOk(tri[t + 1]) && vertexOk(tri[t + 2])) {
            std::copy(tri.begin() + ptrdiff_t(t), tri.begin() + ptrdiff_t(t + 3), tri.begin() + ptrdiff_t(kept));
            kept += 3;
        } else {
            ++dropped;
        }
    }
    tri.resize(kept);
    if (dropped) {
        warn(where + ": " + std::to_string(dropped) + " triangle(s) with out-of-range indices or non-finite positions dropped");
        mDroppedTriangles += dropped;
    }
    if (tri.empty()) {
        warn(where + ": no valid triangles; skipped");
        return Status::success();
    }
    auto nIt = p.attributes.find("NORMAL");
    std::vector<float> computed;
    if (nIt != p.attributes.end()) {
        if (Status s = gltf::readFloats(mModel, nIt->second, 3, &mesh.normals); !s.ok()) return err(where + ": " + s.message);
        if (mesh.normals.size() != mesh.positions.size())
            return err(where + ": NORMAL has " + std::to_string(mesh.normals.size() / 3) + " elements, POSITION " +
                       std::to_string(numVerts));
        for (size_t v = 0; v < numVerts; ++v) {
            const glm::vec3 n(mesh.normals[3 * v], mesh.normals[3 * v + 1], mesh.normals[3 * v + 2]);
            const float len = glm::length(n);
            if (std::isfinite(len) && len > 1e-12f) continue;
            if (computed.empty()) computed = computeNormals(mesh.positions, tri);
            for (int c = 0; c < 3; ++c) mesh.normals[3 * v + size_t(c)] = computed[3 * v + size_t(c)];
            ++mRepairedNormals;
        }
    }
    // No NORMAL: glTF 2.0 (3.7.2.1) asks for flat normals, which the rasterizer
    // derives per face when a mesh has none; smoothing over shared vertices would
    // shade a box's faces as gradients.
    if (Status s = readTexcoords(p, where, &mesh); !s.ok()) return s;
    if (Status s = readColors(p, where, &mesh); !s.ok()) return s;
    if (mesh.numVertices() >= (1u << 31)) return err(where + ": too many vertices");
    mOut->scene.meshes.push_back(std::move(mesh));
    const int id = int(mOut->scene.meshes.size() - 1);
    mPrimitiveMesh[key] = id;
    *meshOut = uint32_t(id);
    *skipped = false;
    return Status::success();
}

Status Loader::run(int sceneIndex) {
    const tinygltf::Model& m = mModel;
    mOut->numNodes = m.nodes.size();
    mOut->numTextures = m.textures.size();
    std::vector<int> roots;
    if (m.scenes.empty()) {
        if (sceneIndex >= 0) return err("scene " + std::to_string(sceneIndex) + " requested, but the file has no scenes");
        // No scene: render every root node (a node no other node lists as a child).
        std::vector<bool> isChild(m.nodes.size(), false);
        for (const auto& n : m.nodes)
            for (int c : n.children)
                if (c >= 0 && size_t(c) < m.nodes.size()) isChild[size_t(c)] = true;
        for (size_t i = 0; i < m.nodes.size(); ++i)
            if (!isChild[i]) roots.push_back(int(i));
        warn("the file has no scenes; rendering its root nodes");
    } else {
        int s = sceneIndex >= 0 ? sceneIndex : (m.defaultScene >= 0 ? m.defaultScene : 0);
        if (size_t(s) >= m.scenes.size())
            return err("scenes[" + std::to_string(s) + "] does not exist (" + std::to_string(m.scenes.size()) + " scenes)");
        roots = m.scenes[size_t(s)].nodes;
        mOut->scene.name = m.scenes[size_t(s)].name;
    }
    // Iterative depth-first traversal: a cycle is an error, never a stack overflow.
    struct Item {
        int node;
        glm::mat4 parent;
        bool exit;
        int semanticId;  // the nearest ancestor's extras.semantic_id, or -1
    };
    std::vector<Item> stack;
    std::vector<uint8_t> onPath(m.nodes.size(), 0), visited(m.nodes.size(), 0);
    for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.push_back({*it, glm::mat4(1.0f), false, -1});
    while (!stack.empty()) {
        const Item item = stack.back();
        stack.pop_back();
        const std::string where = "nodes[" + std::to_string(item.node) + "]";
        if (item.node < 0 || size_t(item.node) >= m.nodes.size()) return err(where + " does not exist");
        if (item.exit) {
            onPath[size_t(item.node)] = 0;
            continue;
        }
        if (onPath[size_t(item.node)]) return err(where + ": the node hierarchy has a cycle through this node");
        if (visited[size_t(item.node)]) return err(where + ": node has more than one parent");
        onPath[size_t(item.node)] = visited[size_t(item.node)] = 1;
        const tinygltf::Node& n = m.nodes[size_t(item.node)];
        const glm::mat4 world = item.parent * nodeMatrix(n);
        if (!detail::isFinite(world)) {
            warn(where + ": non-finite transform; node and its children skipped");
            onPath[size_t(item.node)] = 0;
            continue;
        }
        if (n.skin >= 0 && !mWarnedSkins) {
            warn(where + ": skins are drawn in their rest pose");
            mWarnedSkins = true;
        }
        const int nodeSemantic = semanticIdOf(n.extras, where, item.semanticId);
        if (n.mesh >= 0) {
            if (size_t(n.mesh) >= m.meshes.size()) return err(where + ": meshes[" + std::to_string(n.mesh) + "] does not exist");
            const tinygltf::Mesh& mesh = m.meshes[size_t(n.mesh)];
            const bool nodeSays = n.extras.Has("semantic_id");
            const int semantic = nodeSays ? nodeSemantic
                                          : semanticIdOf(mesh.extras, "meshes[" + std::to_string(n.mesh) + "]", nodeSemantic);
            if (m.meshes[size_t(n.mesh)].primitives.empty())
                warn("meshes[" + std::to_string(n.mesh) + "] has no primitives (missing, or not an array)");
            for (size_t p = 0; p < m.meshes[size_t(n.mesh)].primitives.size(); ++p) {
                uint32_t meshId = 0;
                bool skipped = true;
                if (Status s = buildPrimitive(n.mesh, int(p), &meshId, &skipped); !s.ok()) return s;
                if (skipped) continue;
                mOut->scene.instances.push_back({meshId, material(m.meshes[size_t(n.mesh)].primitives[p].material), world});
                mOut->instances.push_back({item.node, n.name, mesh.name, semantic});
            }
        }
        if (n.camera >= 0 && size_t(n.camera) < m.cameras.size()) {
            const tinygltf::Camera& c = m.cameras[size_t(n.camera)];
            const std::string name = "cameras[" + std::to_string(n.camera) + "]";
            GltfCamera gc;
            gc.name = c.name;
            gc.camera.eye = glm::vec3(world[3]);
            gc.camera.target = gc.camera.eye - glm::normalize(glm::vec3(world[2]));
            gc.camera.up = glm::normalize(glm::vec3(world[1]));
            const tinygltf::OrthographicCamera& o = c.orthographic;
            if (c.type == "perspective" && c.perspective.yfov > 0 && c.perspective.znear > 0) {
                gc.camera.fovYDegrees = float(c.perspective.yfov * 180.0 / 3.14159265358979);
                gc.camera.nearPlane = float(c.perspective.znear);
                gc.camera.farPlane = c.perspective.zfar > c.perspective.znear ? float(c.perspective.zfar) : 0.0f;  // 0: derive
                mOut->cameras.push_back(gc);
            } else if (c.type == "orthographic" && o.ymag > 0 && std::isfinite(o.ymag) && o.znear >= 0 && o.zfar > o.znear &&
                       std::isfinite(o.zfar)) {
                // The image's aspect ratio sets the width, as for perspective cameras
                // (xmag is not read); a near plane at 0 moves out by a millionth of the far one.
                gc.camera.orthographic = true;
                gc.camera.orthoHalfHeight = float(o.ymag);
                gc.camera.nearPlane = float(std::max(o.znear, o.zfar * 1e-6));
                gc.camera.farPlane = float(o.zfar);
                mOut->cameras.push_back(gc);
            } else {
                warn(name + ": type '" + c.type + "' with its parameters is not a camera Obscura can use (perspective: yfov > 0, " +
                     "znear > 0; orthographic: ymag > 0, zfar > znear >= 0); skipped");
            }
        }
        if (const auto ext = n.extensions.find("KHR_lights_punctual"); ext != n.extensions.end()) light(ext->second, where, world);
        stack.push_back({item.node, world, true, -1});
        for (auto it = n.children.rbegin(); it != n.children.rend(); ++it) stack.push_back({*it, world, false, nodeSemantic});
    }
    if (mRepairedNormals) warn(std::to_string(mRepairedNormals) + " zero or non-finite normal(s) replaced by computed normals");
    if (mOut->scene.instances.empty()) {
        if (mTrianglePrimitives > 0)
            return err("nothing to render: every triangle primitive of the scene was invalid (see the warnings)");
        warn("nothing to render: the scene has no triangle primitives");
    }
    return Status::success();
}

}  // namespace

bool isGltfPath(const std::string& path) {
    const std::string ext = lower(fs::path(path).extension().string());
    return ext == ".gltf" || ext == ".glb";
}

namespace {

Status loadGltfUnguarded(const std::string& path, const GltfLoadOptions& options, GltfLoadResult* out) {
    *out = GltfLoadResult{};
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) return Status::error(StatusCode::kBadInput, path + ": no such file");
    const auto size = fs::file_size(path, ec);
    if (ec || size == 0) return Status::error(StatusCode::kBadInput, path + ": the file is empty");
    const bool binary = lower(fs::path(path).extension().string()) == ".glb";
    detail::GltfPreflight preflight = detail::preflightGltf(path, binary);
    if (preflight.gltf1)
        return Status::error(StatusCode::kUnsupported, path + ": glTF 1.0 is not supported (convert it to glTF 2.0)");
    if (!preflight.errors.empty()) return Status::error(StatusCode::kBadInput, path + ": " + preflight.errors.front());
    for (const std::string& ext : preflight.extensionsRequired)
        if (!extensionSupported(ext))
            return Status::error(StatusCode::kUnsupported,
                                 path + ": extensionsRequired names " + ext + ", which Obscura does not support");

    tinygltf::TinyGLTF parser;
    ImageBudget budget;
    parser.SetImageLoader(loadImage, &budget);
    tinygltf::Model model;
    std::string error, warning;
    const bool ok = binary ? parser.LoadBinaryFromFile(&model, &error, &warning, path)
                           : parser.LoadASCIIFromFile(&model, &error, &warning, path);
    if (!warning.empty()) {
        while (!warning.empty() && warning.back() == '\n') warning.pop_back();
        out->warnings.push_back("tinygltf: " + warning);
    }
    if (!ok) {
        while (!error.empty() && error.back() == '\n') error.pop_back();
        return Status::error(StatusCode::kBadInput, path + ": " + (error.empty() ? "not a valid glTF file" : error));
    }
    if (!model.asset.version.empty() && model.asset.version[0] != '2')
        return Status::error(StatusCode::kUnsupported,
                             path + ": asset.version " + model.asset.version + " is not supported (glTF 2.0 only)");
    for (const std::string& ext : model.extensionsRequired)
        if (!extensionSupported(ext))
            return Status::error(StatusCode::kUnsupported,
                                 path + ": extensionsRequired names " + ext + ", which Obscura does not support");
    for (const std::string& w : budget.warnings) out->warnings.push_back(w);
    for (std::string& w : preflight.warnings) out->warnings.push_back(std::move(w));
    Loader loader(path, model, out);
    Status s = loader.run(options.sceneIndex);
    if (out->scene.name.empty()) out->scene.name = fs::path(path).filename().string();
    return s;
}

}  // namespace

Status loadGltf(const std::string& path, const GltfLoadOptions& options, GltfLoadResult* out) {
    const Status s = detail::guardStatus("loadGltf", options.log, [&] { return loadGltfUnguarded(path, options, out); });
    if (options.log.fn)
        for (const std::string& w : out->warnings) options.log(LogLevel::kWarning, (path + ": " + w).c_str());
    return s;
}

}  // namespace obscura
