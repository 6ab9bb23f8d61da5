// glTF loading: hand-made files with known contents, hostile inputs, and the
// whole glTF2 folder of Debian's assimp-testmodels against a table of outcomes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>

#include <glm/gtc/matrix_transform.hpp>
#include <set>

#include "obscura/color.h"
#include "obscura/frame_renderer.h"
#include "obscura/gltf_loader.h"
#include "obscura/image_io.h"
#include "test_util.h"
#include "thread_pool.h"

namespace obscura {
namespace {

namespace fs = std::filesystem;

std::string base64(const std::vector<uint8_t>& data) {
    static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < data.size(); i += 3) {
        const uint32_t b = uint32_t(data[i]) << 16 | (i + 1 < data.size() ? uint32_t(data[i + 1]) << 8 : 0u) |
                           (i + 2 < data.size() ? uint32_t(data[i + 2]) : 0u);
        out += k[(b >> 18) & 63];
        out += k[(b >> 12) & 63];
        out += i + 1 < data.size() ? k[(b >> 6) & 63] : '=';
        out += i + 2 < data.size() ? k[b & 63] : '=';
    }
    return out;
}

template <class T>
void append(std::vector<uint8_t>& buf, std::initializer_list<T> values) {
    for (T v : values) {
        uint8_t bytes[sizeof(T)];
        std::memcpy(bytes, &v, sizeof(T));
        buf.insert(buf.end(), bytes, bytes + sizeof(T));
    }
}

class TempDir {
public:
    TempDir() : mPath(fs::temp_directory_path() / ("obscura-gltf-" + std::to_string(::getpid()))) {
        fs::create_directories(mPath);
    }
    ~TempDir() { fs::remove_all(mPath); }
    std::string write(const std::string& name, const std::string& text) const {
        const fs::path p = mPath / name;
        std::ofstream(p, std::ios::binary) << text;
        return p.string();
    }
    std::string path(const std::string& name) const { return (mPath / name).string(); }

private:
    fs::path mPath;
};

std::string embeddedBuffer(const std::vector<uint8_t>& buf) {
    return R"({"byteLength": )" + std::to_string(buf.size()) + R"(, "uri": "data:application/octet-stream;base64,)" +
           base64(buf) + "\"}";
}

// Four vertices of a unit square as a strip 0,1,2,3, a strided interleaved
// vertex buffer (position + 4 bytes of padding), no normals (flat).
TEST(GltfLoader, StridedStripWithoutNormals) {
    std::vector<uint8_t> buf;
    const float pos[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
    for (auto& p : pos) {
        append<float>(buf, {p[0], p[1], p[2]});
        append<uint32_t>(buf, {0xDEADBEEFu});  // padding that a tight reader would misread
    }
    const std::string json = R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
      "nodes": [{"mesh": 0, "translation": [0, 0, -1]}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "mode": 5}]}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
                     "min": [0,0,0], "max": [1,1,0]}],
      "bufferViews": [{"buffer": 0, "byteLength": 64, "byteStride": 16}],
      "buffers": [)" + embeddedBuffer(buf) + "]}";
    TempDir dir;
    GltfLoadResult r;
    ASSERT_TRUE(loadGltf(dir.write("strip.gltf", json), {}, &r).ok());
    ASSERT_EQ(r.scene.meshes.size(), 1u);
    const Mesh& m = r.scene.meshes[0];
    ASSERT_EQ(m.positions.size(), 12u);
    for (int v = 0; v < 4; ++v)
        for (int c = 0; c < 3; ++c) EXPECT_EQ(m.positions[size_t(3 * v + c)], pos[v][c]);
    // Strip order (glTF 2.0 3.7.2.1): triangles (0,1,2) and (2,1,3)... as (i, i+1+i%2, i+2-i%2).
    EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 1, 3, 2}));
    EXPECT_TRUE(m.normals.empty()) << "no NORMAL: flat face normals (glTF 2.0 3.7.2.1)";
    EXPECT_FLOAT_EQ(r.scene.instances[0].world[3][2], -1.0f);
}

// A cube of 8 shared corners and no NORMAL attribute: glTF 2.0 asks for flat
// normals, so each of the three visible faces must render with one normal, its
// axis (smoothing over the shared corners would give a gradient per face).
TEST(GltfLoader, CubeWithoutNormalsShadesFlat) {
    std::vector<uint8_t> buf;
    for (int i = 0; i < 8; ++i) append<float>(buf, {i & 1 ? 1.0f : -1.0f, i & 2 ? 1.0f : -1.0f, i & 4 ? 1.0f : -1.0f});
    // Counter-clockwise seen from outside, two triangles per face.
    const uint16_t faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& q : faces) append<uint16_t>(buf, {q[0], q[1], q[2], q[0], q[2], q[3]});
    const std::string json = R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 8, "type": "VEC3", "min":[-1,-1,-1], "max":[1,1,1]},
                    {"bufferView": 1, "componentType": 5123, "count": 36, "type": "SCALAR"}],
      "bufferViews": [{"buffer": 0, "byteLength": 96}, {"buffer": 0, "byteOffset": 96, "byteLength": 72}],
      "buffers": [)" + embeddedBuffer(buf) + "]}";
    TempDir dir;
    GltfLoadResult r;
    const Status s = loadGltf(dir.write("cube.gltf", json), {}, &r);
    ASSERT_TRUE(s.ok()) << s.message;
    ASSERT_EQ(r.scene.meshes.size(), 1u);
    const Mesh& m = r.scene.meshes[0];
    ASSERT_EQ(m.numVertices(), 8u);
    EXPECT_TRUE(m.normals.empty());

    // Seen from (3, 2.5, 4): the +X, +Y and +Z faces.
    test::Geometry g;
    g.positions = m.positions;
    g.indices = m.indices;
    DrawCall d = g.draw(CullMode::kBack);
    const glm::mat4 view = glm::lookAt(glm::vec3(3.0f, 2.5f, 4.0f), glm::vec3(0.0f), glm::vec3(0, 1, 0));
    d.world = view;  // the helper renders with view = identity
    test::ThreadPool pool(2);
    const GBuffer buffer = test::renderDraws({d}, 96, 96, glm::perspective(glm::radians(40.0f), 1.0f, 0.1f, 100.0f), pool);
    const GBufferConstView gb = buffer.view();
    std::map<uint32_t, int> pixelsPerNormal;
    for (int y = 0; y < 96; ++y)
        for (int x = 0; x < 96; ++x)
            if (gb.depth[size_t(y) * 96 + size_t(x)] > 0.0f) ++pixelsPerNormal[gb.normal[size_t(y) * 96 + size_t(x)]];
    ASSERT_EQ(pixelsPerNormal.size(), 3u) << "one normal per visible face";
    std::set<int> axesSeen;
    for (const auto& [packed, count] : pixelsPerNormal) {
        EXPECT_GT(count, 100) << "each face covers many pixels";
        const glm::vec3 world = glm::transpose(glm::mat3(view)) * decodeOctahedral(packed);
        int axis = -1;
        for (int a = 0; a < 3; ++a)
            if (world[a] > 0.999f) axis = a;
        EXPECT_GE(axis, 0) << "normal (" << world.x << ", " << world.y << ", " << world.z << ") is no face axis";
        axesSeen.insert(axis);
    }
    EXPECT_EQ(axesSeen, (std::set<int>{0, 1, 2}));
}

// KHR_mesh_quantization: normalized UNSIGNED_BYTE positions, u8 indices of a
// fan, a sparse accessor that moves one vertex, and a node matrix.
TEST(GltfLoader, QuantizedSparseFan) {
    std::vector<uint8_t> buf;
    append<uint8_t>(buf, {0, 0, 0, 0, 255, 0, 0, 0, 255, 255, 0, 0, 0, 255, 0, 0});  // 4 x (xyz + pad)
    append<uint8_t>(buf, {0, 1, 2, 3});                                             // fan indices, offset 16
    append<uint16_t>(buf, {2, 0});                                                  // sparse index 2 (+pad), offset 20
    append<uint8_t>(buf, {51, 102, 0, 0});                                          // new value for vertex 2, offset 24
    const std::string json = R"({"asset": {"version": "2.0"}, "extensionsUsed": ["KHR_mesh_quantization"],
      "extensionsRequired": ["KHR_mesh_quantization"], "scenes": [{"nodes": [0]}],
      "nodes": [{"mesh": 0, "matrix": [2,0,0,0, 0,2,0,0, 0,0,2,0, 1,2,3,1]}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "mode": 6}]}],
      "accessors": [
        {"bufferView": 0, "componentType": 5121, "normalized": true, "count": 4, "type": "VEC3",
         "sparse": {"count": 1, "indices": {"bufferView": 2, "componentType": 5123},
                    "values": {"bufferView": 3}}},
        {"bufferView": 1, "componentType": 5121, "count": 4, "type": "SCALAR"}],
      "bufferViews": [{"buffer": 0, "byteLength": 16, "byteStride": 4},
                      {"buffer": 0, "byteOffset": 16, "byteLength": 4},
                      {"buffer": 0, "byteOffset": 20, "byteLength": 2},
                      {"buffer": 0, "byteOffset": 24, "byteLength": 3}],
      "buffers": [)" + embeddedBuffer(buf) + "]}";
    TempDir dir;
    GltfLoadResult r;
    const Status s = loadGltf(dir.write("quant.gltf", json), {}, &r);
    ASSERT_TRUE(s.ok()) << s.message;
    const Mesh& m = r.scene.meshes[0];
    const float expected[4][3] = {{0, 0, 0}, {1, 0, 0}, {0.2f, 0.4f, 0}, {0, 1, 0}};
    for (int v = 0; v < 4; ++v)
        for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(m.positions[size_t(3 * v + c)], expected[v][c]) << v << "," << c;
    EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
    EXPECT_FLOAT_EQ(r.scene.instances[0].world[0][0], 2.0f);
    EXPECT_FLOAT_EQ(r.scene.instances[0].world[3][1], 2.0f);
}

std::string minimalBox(const std::string& extra, const std::string& nodeFields = "",
                       const std::string& accessorCount = "3") {
    std::vector<uint8_t> buf;
    append<float>(buf, {0, 0, 0, 1, 0, 0, 0, 1, 0});
    append<uint16_t>(buf, {0, 1, 2, 0});
    return R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0)" + nodeFields + R"(}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min":[0,0,0], "max":[1,1,0]},
                    {"bufferView": 1, "componentType": 5123, "count": )" + accessorCount + R"(, "type": "SCALAR"}],
      "bufferViews": [{"buffer": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
      "buffers": [)" + embeddedBuffer(buf) + "]" + extra + "}";
}

TEST(GltfLoader, HostileInputsGiveClearErrors) {
    TempDir dir;
    GltfLoadResult r;
    auto expectError = [&](const std::string& name, const std::string& text, StatusCode code, const std::string& needle) {
        const Status s = loadGltf(dir.write(name, text), {}, &r);
        EXPECT_EQ(s.code, code) << name << ": " << s.message;
        EXPECT_NE(s.message.find(needle), std::string::npos) << name << ": '" << s.message << "' lacks '" << needle << "'";
        EXPECT_NE(s.message.find(name), std::string::npos) << "the message names the file";
    };
    ASSERT_TRUE(loadGltf(dir.write("ok.gltf", minimalBox("")), {}, &r).ok());
    expectError("empty.gltf", "", StatusCode::kBadInput, "empty");
    expectError("garbage.glb", "glTF\x02\0\0\0\xff\xff\xff\x7f", StatusCode::kBadInput, "");
    const std::string good = minimalBox("");
    // A real .glb cut in half.
    {
        std::ifstream in("/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb", std::ios::binary);
        const std::string glb((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        if (!glb.empty()) expectError("half.glb", glb.substr(0, glb.size() / 2), StatusCode::kBadInput, "");
    }
    expectError("truncated.gltf", good.substr(0, good.size() / 2), StatusCode::kBadInput, "");
    expectError("huge-count.gltf", minimalBox("", "", "2147483648"), StatusCode::kBadInput, "accessors[1]");
    expectError("draco.gltf", minimalBox(R"(, "extensionsRequired": ["KHR_draco_mesh_compression"])"),
                StatusCode::kUnsupported, "KHR_draco_mesh_compression");
    expectError("v1.gltf", R"({"asset": {"version": "1.0"}, "meshes": {}})", StatusCode::kUnsupported, "glTF 1.0");
    // A buffer whose declared length lies: more than the data URI holds.
    std::string lying = good;
    const size_t lengthAt = lying.find("\"buffers\": [{\"byteLength\": ") + 27;
    lying.insert(lengthAt, "99");  // 44 -> 9944 bytes declared
    expectError("lying-buffer.gltf", lying, StatusCode::kBadInput, "");
    // A cycle: node 0 is its own child.
    std::string cycle = good;
    cycle.replace(cycle.find("\"nodes\": [{\"mesh\": 0}]"), 22, "\"nodes\": [{\"mesh\": 0, \"children\": [0]}]");
    expectError("cycle.gltf", cycle, StatusCode::kBadInput, "cycle");
    // A NaN matrix (JSON has no NaN: a huge number overflows to infinity) is skipped with a warning.
    const Status s = loadGltf(dir.write("inf.gltf", minimalBox("", R"(, "matrix": [1e999,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1])")), {}, &r);
    EXPECT_FALSE(s.ok() && !r.scene.instances.empty()) << "a non-finite transform must not be drawn";
    // A declared 65536 x 65536 texture is never decoded: loading stays small.
    const std::string tex = minimalBox(R"(, "images": [{"uri": "data:image/png;base64,iVBORw0KGgoAAAANSUhEUgABAAAAAQAACAYAAAAfFcSJAAAADUlEQVR4nGNgYGD4DwABBAEAwS2OUAAAAABJRU5ErkJggg=="}],
        "textures": [{"source": 0}])");
    EXPECT_TRUE(loadGltf(dir.write("big-texture.gltf", tex), {}, &r).ok());
}

// The glTF2 folder of assimp-testmodels: every file's outcome is in this table.
enum class Outcome { kRenders, kRendersNothing, kRefused, kUnsupported };

// Fields of the wrong JSON type, which tinygltf skips in silence, extensions it
// keeps as opaque JSON, and material features Obscura does not draw: each is a
// warning naming the field's path; the file still renders.
TEST(GltfLoader, MalformedFieldsAndUndrawnFeaturesAreNamed) {
    TempDir dir;
    const std::string extra = R"(, "extensionsUsed": ["KHR_materials_clearcoat", "KHR_texture_transform"],
      "materials": [{"pbrMetallicRoughness": ["not an object"], "doubleSided": "yes"},
                    {"normalTexture": {"index": 0, "scale": "big"}, "emissiveTexture": {"index": 0}, "emissiveFactor": [1, 0, 0],
                     "extensions": {"KHR_materials_clearcoat": {}}}])";
    GltfLoadResult r;
    const Status s = loadGltf(dir.write("malformed.gltf", minimalBox(extra, R"(, "scale": [1, 1])")), {}, &r);
    ASSERT_TRUE(s.ok()) << s.message;
    EXPECT_FALSE(r.scene.instances.empty()) << "the file still renders";
    auto has = [&](const std::string& text) {
        for (const std::string& w : r.warnings)
            if (w.find(text) != std::string::npos) return true;
        return false;
    };
    for (const char* expected : {
             "materials[0].pbrMetallicRoughness: expected an object, got an array; ignored",
             "materials[0].doubleSided: expected a boolean, got a string",
             "materials[1].normalTexture.scale: expected a number, got a string",
             "nodes[0].scale: expected 3 numbers, got 2",
             "extensionsUsed: KHR_materials_clearcoat is not implemented",
             "materials[1]: extensions.KHR_materials_clearcoat is not drawn",
         })
        EXPECT_TRUE(has(expected)) << "no warning contains: " << expected;
    EXPECT_FALSE(has("normalTexture is not drawn")) << "drawn: no warning";
    EXPECT_FALSE(has("emissiveTexture is not drawn")) << "drawn: no warning";
    EXPECT_FALSE(has("extensionsUsed: KHR_texture_transform")) << "implemented: no warning";
    EXPECT_FALSE(has("emissiveFactor")) << "drawn: no warning";
}

// assimp's wrongTypes files: every one renders and names its malformed field.
// Inputs the fuzzers found (tests/engine/fuzz-regressions/): each loads to a clear
// error or a scene, never a crash (the ASan build runs this too).
// Two quads facing the camera at z = -3, left (x in [-2, -0.2]) and right (x in
// [0.2, 2]), y in [-1, 1]; `materials` is the materials array, the left quad
// uses material 0 and the right one material 1.
std::string twoQuads(const std::string& materials, const std::string& extra = "") {
    std::vector<uint8_t> buf;
    for (const float x0 : {-2.0f, 0.2f}) append<float>(buf, {x0, -1, -3, x0 + 1.8f, -1, -3, x0 + 1.8f, 1, -3, x0, 1, -3});
    append<uint16_t>(buf, {0, 1, 2, 0, 2, 3});
    return R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}])" + extra + R"(,
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 2, "material": 0},
                                 {"attributes": {"POSITION": 1}, "indices": 2, "material": 1}]}],
      "materials": )" + materials + R"(,
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-2,-1,-3], "max": [-0.2,1,-3]},
                    {"bufferView": 0, "byteOffset": 48, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0.2,-1,-3], "max": [2,1,-3]},
                    {"bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR"}],
      "bufferViews": [{"buffer": 0, "byteLength": 96}, {"buffer": 0, "byteOffset": 96, "byteLength": 12}],
      "buffers": [)" + embeddedBuffer(buf) + "]}";
}

// The image of `scene` seen from the origin down -Z.
std::vector<uint32_t> renderFromOrigin(const Scene& scene, const FrameSettings& settings, float fovYDegrees) {
    FrameRenderer r(settings);
    EXPECT_TRUE(r.setScene(scene).ok());
    test::ThreadPool pool(2);
    Camera cam;
    cam.eye = glm::vec3(0.0f);
    cam.target = glm::vec3(0, 0, -1);
    cam.fovYDegrees = fovYDegrees;
    EXPECT_TRUE(r.render(cam, pool).ok());
    return r.image();
}

// The quads' centre pixels, rendered at 64 x 32 from the origin, AO on.
std::pair<uint32_t, uint32_t> renderTwoQuads(const Scene& scene) {
    FrameSettings s;
    s.width = 64;
    s.height = 32;
    const std::vector<uint32_t> image = renderFromOrigin(scene, s, 60.0f);
    // x = 1.1 at z = -3 lies at ndc 1.1 / (3 tan 30 deg * 2): pixel 32 +- 32 * that.
    const double ndc = 1.1 / (3.0 * std::tan(glm::radians(30.0)) * 2.0);
    const int left = int(32.0 - 32.0 * ndc), right = int(32.0 + 32.0 * ndc);
    return {image[16 * 64 + size_t(left)], image[16 * 64 + size_t(right)]};
}

uint32_t srgbCode(double linear) {
    const double c = std::clamp(linear, 0.0, 1.0);
    return uint32_t(std::lround(255.0 * (c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055)));
}

uint32_t rgba(double r, double g, double b) { return srgbCode(r) | srgbCode(g) << 8 | srgbCode(b) << 16 | 0xFF000000u; }

// Unlit: the base colour's sRGB code whatever the light and AO; emissive: a
// black surface shows exactly its emission, emissiveFactor times the strength.
TEST(GltfLoader, UnlitAndEmissiveSurfacesShowTheirExactColour) {
    const std::string json = twoQuads(R"([{"pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.6, 0.9, 1]},
                                           "extensions": {"KHR_materials_unlit": {}}},
                                          {"pbrMetallicRoughness": {"baseColorFactor": [0, 0, 0, 1]},
                                           "emissiveFactor": [0.5, 0.25, 0.1],
                                           "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 2}}}])",
                                      R"(, "extensionsUsed": ["KHR_materials_unlit", "KHR_materials_emissive_strength"])");
    TempDir dir;
    GltfLoadResult r;
    const Status s = loadGltf(dir.write("lit.gltf", json), {}, &r);
    ASSERT_TRUE(s.ok()) << s.message;
    for (const std::string& w : r.warnings) ADD_FAILURE() << "unexpected warning: " << w;
    ASSERT_EQ(r.scene.materials.size(), 2u);
    EXPECT_TRUE(r.scene.materials[0].unlit);
    EXPECT_EQ(r.scene.materials[1].emissive, glm::vec3(1.0f, 0.5f, 0.2f));
    const auto [unlit, emissive] = renderTwoQuads(r.scene);
    EXPECT_EQ(unlit, rgba(0.2, 0.6, 0.9));
    EXPECT_EQ(emissive, rgba(1.0, 0.5, 0.2));
    // The same quads lit: different colours (the test sees the shading).
    r.scene.materials[0].unlit = false;
    r.scene.materials[1].emissive = glm::vec3(0.0f);
    const auto [lit, dark] = renderTwoQuads(r.scene);
    EXPECT_NE(lit, unlit);
    EXPECT_EQ(dark, 0xFF000000u);
}

TEST(GltfLoader, BadEmissionIsWarnedAndDropped) {
    const std::string json = twoQuads(R"([{"emissiveFactor": [1, -1, 0]},
                                          {"extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": "bright"}}}])");
    TempDir dir;
    GltfLoadResult r;
    ASSERT_TRUE(loadGltf(dir.write("bad.gltf", json), {}, &r).ok());
    std::string all;
    for (const std::string& w : r.warnings) all += w + "\n";
    EXPECT_NE(all.find("materials[0].emissiveFactor: expected three finite numbers >= 0; no emission"), std::string::npos) << all;
    EXPECT_NE(all.find("materials[1].extensions.KHR_materials_emissive_strength.emissiveStrength: expected a number >= 0; 1 used"),
              std::string::npos) << all;
    EXPECT_EQ(r.scene.materials[0].emissive, glm::vec3(0.0f));
}

// glTF's metallic-roughness BRDF (appendix B) in double: GGX, height-correlated
// Smith, Schlick; times pi (a light of 1 on a white Lambert surface facing it gives 1).
double brdfTimesPi(double base, double metallic, double roughness, const glm::dvec3& n, const glm::dvec3& l, const glm::dvec3& v) {
    const glm::dvec3 h = glm::normalize(l + v);
    const double nl = std::max(glm::dot(n, l), 0.0), nv = std::max(glm::dot(n, v), 1e-4), nh = std::max(glm::dot(n, h), 0.0),
                 vh = std::max(glm::dot(v, h), 0.0);
    const double a2 = std::pow(roughness, 4.0), pi = 3.14159265358979;
    const double d = a2 / (pi * std::pow(nh * nh * (a2 - 1.0) + 1.0, 2.0));
    const double vis = 0.5 / (nl * std::sqrt(nv * nv * (1 - a2) + a2) + nv * std::sqrt(nl * nl * (1 - a2) + a2));
    const double f0 = 0.04 + (base - 0.04) * metallic, f = f0 + (1.0 - f0) * std::pow(1.0 - vh, 5.0);
    return (1.0 - f) * base * (1.0 - metallic) + pi * f * d * vis;
}

// A quad at z = -3 facing the camera (white rough dielectric unless `material`), x and y in [-4, 4], lit by the
// file's KHR_lights_punctual lights (`lights`, a JSON array), placed by
// `lightNodes` (node objects, comma-separated), all roots of the scene.
std::string litWall(const std::string& lights, const std::vector<std::string>& lightNodes,
                    const std::string& material = R"({"pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 1], "metallicFactor": 0}})") {
    std::string roots = "0", nodes = R"({"mesh": 0})";
    for (size_t i = 0; i < lightNodes.size(); ++i) {
        roots += ", " + std::to_string(i + 1);
        nodes += ", " + lightNodes[i];
    }
    std::vector<uint8_t> buf;
    append<float>(buf, {-4, -4, -3, 4, -4, -3, 4, 4, -3, -4, 4, -3});
    append<float>(buf, {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1});
    append<uint16_t>(buf, {0, 1, 2, 0, 2, 3});
    return R"({"asset": {"version": "2.0"}, "extensionsUsed": ["KHR_lights_punctual"],
      "extensions": {"KHR_lights_punctual": {"lights": )" + lights + R"(}},
      "scenes": [{"nodes": [)" + roots + R"(]}], "nodes": [)" + nodes + R"(],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2, "material": 0}]}],
      "materials": [)" + material + R"(],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-4,-4,-3], "max": [4,4,-3]},
                    {"bufferView": 0, "byteOffset": 48, "componentType": 5126, "count": 4, "type": "VEC3"},
                    {"bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR"}],
      "bufferViews": [{"buffer": 0, "byteLength": 96}, {"buffer": 0, "byteOffset": 96, "byteLength": 12}],
      "buffers": [)" + embeddedBuffer(buf) + "]}";
}

constexpr int kWallW = 96, kWallH = 64;

// The wall at kWallW x kWallH from the origin (90 degree field of view), AO off, no ambient.
std::vector<uint32_t> renderWall(const Scene& scene, SimdTarget simd = SimdTarget::kBest) {
    FrameSettings s;
    s.simd = simd;
    s.width = kWallW;
    s.height = kWallH;
    s.ao.enabled = false;
    s.antialias = false;
    s.composite.ambientColor = s.composite.groundAmbientColor = glm::vec3(0.0f);
    return renderFromOrigin(scene, s, 90.0f);
}

// Where pixel (x, y)'s centre ray meets the wall.
glm::dvec3 wallPoint(int x, int y) {
    const double aspect = double(kWallW) / kWallH;
    return {3.0 * (2.0 * (x + 0.5) / kWallW - 1.0) * aspect, 3.0 * (1.0 - 2.0 * (y + 0.5) / kWallH), -3.0};
}

// glTF's point light on a white wall: E = I cos(theta) / d^2 times the range
// window (1 - (d / r)^4)^2, times the BRDF, per pixel against the value from the geometry.
TEST(GltfLoader, PointLightFallsOffAsTheSpecSays) {
    const glm::dvec3 light(0.5, -0.25, -1.0);
    for (const double range : {0.0, 4.0}) {
        const std::string lights = R"([{"type": "point", "intensity": 3.0, "color": [1, 0.5, 0.25])" +
                                   (range > 0 ? R"(, "range": )" + std::to_string(range) : std::string()) + "}]";
        TempDir dir;
        GltfLoadResult r;
        const Status s = loadGltf(dir.write("point.gltf", litWall(lights, {R"({"translation": [0.5, -0.25, -1.0], "extensions": {"KHR_lights_punctual": {"light": 0}}})"})), {}, &r);
        ASSERT_TRUE(s.ok()) << s.message;
        for (const std::string& w : r.warnings) ADD_FAILURE() << "unexpected warning: " << w;
        ASSERT_EQ(r.scene.lights.size(), 1u);
        const std::vector<uint32_t> image = renderWall(r.scene);
        int checked = 0;
        for (int y = 4; y < kWallH; y += 9)
            for (int x = 3; x < kWallW; x += 7) {
                const glm::dvec3 p = wallPoint(x, y), toLight = light - p;
                if (std::fabs(p.x) > 3.9 || std::fabs(p.y) > 3.9) continue;  // off the wall
                const double d = glm::length(toLight), cosTheta = toLight.z / d;
                double window = 1.0;
                if (range > 0) window = std::pow(std::max(0.0, 1.0 - std::pow(d / range, 4.0)), 2.0);
                // The wall's default material: a white rough dielectric.
                const double e = 3.0 * cosTheta / (d * d) * window * brdfTimesPi(1.0, 0.0, 1.0, {0, 0, 1}, toLight / d, glm::normalize(-p));
                const uint32_t got = image[size_t(y) * kWallW + size_t(x)];
                const double want[3] = {e, 0.5 * e, 0.25 * e};
                for (int c = 0; c < 3; ++c)
                    EXPECT_NEAR(double((got >> (8 * c)) & 0xFF), double(srgbCode(want[c])), 1.0)
                        << "pixel " << x << "," << y << " channel " << c << " range " << range;
                ++checked;
            }
        EXPECT_GT(checked, 50);
    }
}

// COLOR_0 (unsigned bytes, normalized) on an unlit wall: each pixel is the
// base colour factor times the vertex colours' barycentric blend at its
// centre (the wall faces the camera, so screen and world barycentrics agree).
TEST(GltfLoader, VertexColoursBlendAcrossEachTriangle) {
    std::vector<uint8_t> buf;
    append<float>(buf, {-4, -4, -3, 4, -4, -3, 4, 4, -3, -4, 4, -3});
    append<uint8_t>(buf, {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255});
    append<uint16_t>(buf, {0, 1, 2, 0, 2, 3});
    const std::string json = R"({"asset": {"version": "2.0"}, "extensionsUsed": ["KHR_materials_unlit"],
      "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "COLOR_0": 1}, "indices": 2, "material": 0}]}],
      "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [1, 0.5, 1, 1]}, "extensions": {"KHR_materials_unlit": {}}}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-4,-4,-3], "max": [4,4,-3]},
                    {"bufferView": 0, "byteOffset": 48, "componentType": 5121, "normalized": true, "count": 4, "type": "VEC4"},
                    {"bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR"}],
      "bufferViews": [{"buffer": 0, "byteLength": 64}, {"buffer": 0, "byteOffset": 64, "byteLength": 12}],
      "buffers": [)" + embeddedBuffer(buf) + "]}";
    TempDir dir;
    GltfLoadResult r;
    const Status s = loadGltf(dir.write("coloured.gltf", json), {}, &r);
    ASSERT_TRUE(s.ok()) << s.message;
    for (const std::string& w : r.warnings) ADD_FAILURE() << "unexpected warning: " << w;
    ASSERT_EQ(r.scene.meshes.size(), 1u);
    ASSERT_EQ(r.scene.meshes[0].colors.size(), 16u);
    const std::vector<uint32_t> image = renderWall(r.scene);
    const glm::dvec2 corner[4] = {{-4, -4}, {4, -4}, {4, 4}, {-4, 4}};
    const glm::dvec3 colour[4] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
    int checked = 0;
    for (int y = 0; y < kWallH; ++y)
        for (int x = 0; x < kWallW; ++x) {
            const glm::dvec3 p = wallPoint(x, y);
            if (std::fabs(p.x) > 3.95 || std::fabs(p.y) > 3.95) continue;  // off the wall or at its rim
            // Triangle (0, 1, 2) holds the points below the diagonal from corner 0 to 2.
            const int k[3] = {0, p.x >= p.y ? 1 : 2, p.x >= p.y ? 2 : 3};
            const glm::dvec2 a = corner[k[0]], b = corner[k[1]], c = corner[k[2]], q(p.x, p.y);
            const double area = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
            const double wb = ((q.x - a.x) * (c.y - a.y) - (c.x - a.x) * (q.y - a.y)) / area;
            const double wc = ((b.x - a.x) * (q.y - a.y) - (q.x - a.x) * (b.y - a.y)) / area;
            const glm::dvec3 want = (colour[k[0]] * (1 - wb - wc) + colour[k[1]] * wb + colour[k[2]] * wc) * glm::dvec3(1, 0.5, 1);
            const uint32_t got = image[size_t(y) * kWallW + size_t(x)];
            for (int ch = 0; ch < 3; ++ch)
                EXPECT_NEAR(double((got >> (8 * ch)) & 0xFF), double(srgbCode(want[ch])), 1.0) << "pixel " << x << "," << y << " channel " << ch;
            ++checked;
        }
    EXPECT_GT(checked, 3000);
    EXPECT_EQ(renderWall(r.scene, SimdTarget::kScalar), image);
    // Without the colours the wall is the plain factor.
    r.scene.meshes[0].colors.clear();
    EXPECT_EQ(renderWall(r.scene)[size_t(kWallH / 2) * kWallW + kWallW / 2], rgba(1, 0.5, 1));
}

// An orthographic camera from the file: two equal quads, 3 and 8 units away,
// cover exactly the pixels whose centres their edges enclose (the same count
// at either distance), at their exact depths.
TEST(GltfLoader, OrthographicCameraCoversTheExactPixelExtent) {
    std::vector<uint8_t> buf;
    // Quad A: x in [-3.61, -0.23], y in [-0.97, 0.98] at z = -3; quad B the same shifted by +3.9 in x, at z = -8.
    for (const auto& [dx, z] : {std::pair{0.0f, -3.0f}, std::pair{3.9f, -8.0f}})
        append<float>(buf, {-3.61f + dx, -0.97f, z, -0.23f + dx, -0.97f, z, -0.23f + dx, 0.98f, z, -3.61f + dx, 0.98f, z});
    append<uint16_t>(buf, {0, 1, 2, 0, 2, 3});
    const std::string json = R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0, 1]}],
      "nodes": [{"mesh": 0}, {"camera": 0, "translation": [0, 0, 0]}],
      "cameras": [{"type": "orthographic", "orthographic": {"xmag": 4, "ymag": 2, "znear": 0.5, "zfar": 20}}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 2}, {"attributes": {"POSITION": 1}, "indices": 2}]}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-3.61,-0.97,-3], "max": [-0.23,0.98,-3]},
                    {"bufferView": 0, "byteOffset": 48, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0.29,-0.97,-8], "max": [3.67,0.98,-8]},
                    {"bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR"}],
      "bufferViews": [{"buffer": 0, "byteLength": 96}, {"buffer": 0, "byteOffset": 96, "byteLength": 12}],
      "buffers": [)" + embeddedBuffer(buf) + "]}";
    TempDir dir;
    GltfLoadResult r;
    const Status s = loadGltf(dir.write("ortho.gltf", json), {}, &r);
    ASSERT_TRUE(s.ok()) << s.message;
    for (const std::string& w : r.warnings) ADD_FAILURE() << "unexpected warning: " << w;
    ASSERT_EQ(r.cameras.size(), 1u);
    const Camera cam = r.cameras[0].camera;
    ASSERT_TRUE(cam.orthographic);
    EXPECT_EQ(cam.orthoHalfHeight, 2.0f);
    // 64 x 32 pixels over 8 x 4 units: a pixel is 1/8 unit, centre i at x = -4 + (i + 1/2) / 8.
    FrameSettings settings;
    settings.width = 64;
    settings.height = 32;
    for (const bool aa : {false, true}) {
        settings.antialias = aa;
        FrameRenderer renderer(settings);
        ASSERT_TRUE(renderer.setScene(r.scene).ok());
        test::ThreadPool pool(2);
        ASSERT_TRUE(renderer.render(cam, pool).ok());
        const GBufferConstView g = renderer.gbuffer().view();
        auto inside = [](double lo, double hi, double centre) { return centre > lo && centre < hi; };
        int covered[2] = {0, 0};
        for (int y = 0; y < 32; ++y)
            for (int x = 0; x < 64; ++x) {
                const double cx = -4.0 + (x + 0.5) / 8.0, cy = 2.0 - (y + 0.5) / 8.0;
                const bool inRows = inside(-0.97, 0.98, cy);
                const bool inA = inRows && inside(-3.61, -0.23, cx), inB = inRows && inside(-3.61 + 3.9, -0.23 + 3.9, cx);
                const size_t i = size_t(y) * size_t(g.stride) + size_t(x);
                const float want = inA ? 3.0f : inB ? 8.0f : 0.0f;
                EXPECT_NEAR(g.depth[i], want, 1e-5f * want) << "pixel " << x << "," << y << " aa " << aa;
                EXPECT_EQ(g.primId[i] == kNoPrimitive, !inA && !inB) << "pixel " << x << "," << y;
                covered[0] += inA && g.primId[i] != kNoPrimitive;
                covered[1] += inB && g.primId[i] != kNoPrimitive;
            }
        // Columns 3..29 and 34..60 (27 each), rows 8..23 (16): 432 pixels, near and far alike.
        EXPECT_EQ(covered[0], 432);
        EXPECT_EQ(covered[1], 432);
        // A flat quad facing the view occludes nothing: AO stays 1 on it, away from the rim.
        const PlaneView ao = renderer.ao().ao();
        EXPECT_NEAR(ao.data[size_t(16) * size_t(ao.stride) + 16], 1.0f, 1e-3f);
    }
}

// The point light's falloff under an orthographic camera (half height 3):
// each pixel's wall point from parallel rays, the view vector +z everywhere,
// and a glossy wall so that the view vector shows.
TEST(GltfLoader, OrthographicViewLitAsTheSpecSays) {
    const glm::dvec3 light(0.5, -0.25, -1.0);
    const std::string lights = R"([{"type": "point", "intensity": 3.0}])";
    TempDir dir;
    GltfLoadResult r;
    const Status s = loadGltf(dir.write("point.gltf", litWall(lights, {R"({"translation": [0.5, -0.25, -1.0], "extensions": {"KHR_lights_punctual": {"light": 0}}})"},
                                                            R"({"pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 1], "metallicFactor": 0, "roughnessFactor": 0.5}})")),
                              {}, &r);
    ASSERT_TRUE(s.ok()) << s.message;
    FrameSettings settings;
    settings.width = kWallW;
    settings.height = kWallH;
    settings.ao.enabled = false;
    settings.antialias = false;
    settings.composite.ambientColor = settings.composite.groundAmbientColor = glm::vec3(0.0f);
    FrameRenderer renderer(settings);
    ASSERT_TRUE(renderer.setScene(r.scene).ok());
    Camera cam;
    cam.eye = glm::vec3(0.0f);
    cam.target = glm::vec3(0, 0, -1);
    cam.orthographic = true;
    cam.orthoHalfHeight = 3.0f;
    test::ThreadPool pool(2);
    ASSERT_TRUE(renderer.render(cam, pool).ok());
    const std::vector<uint32_t>& image = renderer.image();
    const double halfW = 3.0 * kWallW / kWallH;
    int checked = 0;
    for (int y = 4; y < kWallH; y += 9)
        for (int x = 3; x < kWallW; x += 7) {
            const glm::dvec3 p(halfW * (2.0 * (x + 0.5) / kWallW - 1.0), 3.0 * (1.0 - 2.0 * (y + 0.5) / kWallH), -3.0);
            if (std::fabs(p.x) > 3.9 || std::fabs(p.y) > 3.9) continue;
            const glm::dvec3 toLight = light - p;
            const double d = glm::length(toLight);
            const double e = 3.0 * (toLight.z / d) / (d * d) * brdfTimesPi(1.0, 0.0, 0.5, {0, 0, 1}, toLight / d, {0, 0, 1});
            const uint32_t got = image[size_t(y) * kWallW + size_t(x)];
            EXPECT_NEAR(double(got & 0xFF), double(srgbCode(e)), 1.0) << "pixel " << x << "," << y;
            ++checked;
        }
    EXPECT_GT(checked, 50);
}

// The wall at z = -3 (x and y in [-4, 4], facing +z) with normals, uv (u along
// +x, v down the wall) and, with `tangents`, TANGENT (+x, w = 1); its one
// material `material` uses the image file `image` as texture 0. lightIntensity
// > 0: a directional light of that intensity, rotated by `lightRotation`.
std::string texturedWall(const std::string& material, const std::string& image, bool tangents, double lightIntensity = 0,
                         const std::string& lightRotation = "") {
    std::vector<uint8_t> buf;
    append<float>(buf, {-4, -4, -3, 4, -4, -3, 4, 4, -3, -4, 4, -3});
    append<float>(buf, {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1});
    append<float>(buf, {0, 1, 1, 1, 1, 0, 0, 0});
    append<float>(buf, {1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1});
    append<uint16_t>(buf, {0, 1, 2, 0, 2, 3});
    const bool lit = lightIntensity > 0;
    return R"({"asset": {"version": "2.0"}, "extensionsUsed": ["KHR_lights_punctual"],
      "extensions": {"KHR_lights_punctual": {"lights": [{"type": "directional", "intensity": )" + std::to_string(lightIntensity) + R"(}]}},
      "scenes": [{"nodes": [0)" + (lit ? ", 1" : "") + R"(]}],
      "nodes": [{"mesh": 0}, {"rotation": [)" + (lit ? lightRotation : "0, 0, 0, 1") + R"(], "extensions": {"KHR_lights_punctual": {"light": 0}}}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2)" + (tangents ? R"(, "TANGENT": 3)" : "") +
           R"(}, "indices": 4, "material": 0}]}],
      "materials": [)" + material + R"(],
      "textures": [{"source": 0}], "images": [{"uri": ")" + image + R"("}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-4,-4,-3], "max": [4,4,-3]},
                    {"bufferView": 0, "byteOffset": 48, "componentType": 5126, "count": 4, "type": "VEC3"},
                    {"bufferView": 0, "byteOffset": 96, "componentType": 5126, "count": 4, "type": "VEC2"},
                    {"bufferView": 0, "byteOffset": 128, "componentType": 5126, "count": 4, "type": "VEC4"},
                    {"bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR"}],
      "bufferViews": [{"buffer": 0, "byteLength": 192}, {"buffer": 0, "byteOffset": 192, "byteLength": 12}],
      "buffers": [)" + embeddedBuffer(buf) + "]}";
}

// A normal-mapped wall facing the camera (u along +x, v down the wall, as an
// image), one texel tilting the normal about 30 degrees towards +x and 15 up, under a
// directional light from the right and above: each
// pixel is the BRDF of the mapped normal (green is up the image, glTF's
// convention). With the tangents from the file, the same pixels; with a
// scale of 0 (x and y zeroed), the unmapped wall.
TEST(GltfLoader, NormalMappedWallShadesWithTheMappedNormal) {
    TempDir dir;
    const uint32_t texel = 191u | 160u << 8 | 230u << 16 | 0xFF000000u;
    const std::vector<uint32_t> image(16, texel);
    ASSERT_TRUE(writeRgba8(dir.path("normal.png"), 4, 4, image.data(), 4).ok());
    const glm::dvec3 mapped = glm::normalize(glm::dvec3(2.0 * 191 / 255 - 1, 2.0 * 160 / 255 - 1, 2.0 * 230 / 255 - 1));
    const glm::dvec3 light = glm::normalize(glm::dvec3(0.5, 0.35, 0.8));  // towards the light
    for (const int variant : {0, 1, 2}) {  // generated tangents, tangents from the file, scale 0
        const std::string scale = variant == 2 ? R"(, "scale": 0)" : "";
        const std::string json = texturedWall(R"({"pbrMetallicRoughness": {"metallicFactor": 0}, "normalTexture": {"index": 0)" + scale + "}}",
                                              "normal.png", variant == 1, 0.9, "-0.18357676, 0.26225251, 0, 0.94737701");
        GltfLoadResult r;
        const Status s = loadGltf(dir.write("mapped.gltf", json), {}, &r);
        ASSERT_TRUE(s.ok()) << s.message;
        for (const std::string& w : r.warnings) ADD_FAILURE() << "unexpected warning: " << w;
        ASSERT_EQ(r.scene.meshes.size(), 1u);
        ASSERT_EQ(r.scene.meshes[0].tangents.size(), 16u);
        if (variant == 0) {  // u along +x, green (-v) up: T = +x, w = +1
            for (int v = 0; v < 4; ++v) {
                EXPECT_NEAR(r.scene.meshes[0].tangents[4 * v], 1.0f, 1e-6f);
                EXPECT_EQ(r.scene.meshes[0].tangents[4 * v + 3], 1.0f);
            }
        }
        const glm::dvec3 n = variant == 2 ? glm::dvec3(0, 0, 1) : mapped;
        const std::vector<uint32_t> picture = renderWall(r.scene);
        for (const SimdTarget t : kAllSimdTargets) {
            if (simdTargetSupported(t)) {
                EXPECT_EQ(renderWall(r.scene, t), picture) << simdTargetName(t);
            }
        }
        int checked = 0;
        for (int y = 4; y < kWallH; y += 9)
            for (int x = 3; x < kWallW; x += 7) {
                const glm::dvec3 p = wallPoint(x, y);
                if (std::fabs(p.x) > 3.9 || std::fabs(p.y) > 3.9) continue;
                const double e = 0.9 * std::max(glm::dot(n, light), 0.0) * brdfTimesPi(1.0, 0.0, 1.0, n, light, glm::normalize(-p));
                const uint32_t got = picture[size_t(y) * kWallW + size_t(x)];
                EXPECT_NEAR(double(got & 0xFF), double(srgbCode(e)), 1.0) << "pixel " << x << "," << y << " variant " << variant;
                ++checked;
            }
        EXPECT_GT(checked, 50);
    }
}

// An occlusion texture (R 128, strength 0.75) on a wall lit by the ambient
// alone, SSAO off: the pixels are the ambient times 1 + 0.75 (128 / 255 - 1),
// which the G-buffer's alpha holds; a wall without the texture gets the full
// ambient and alpha 255.
TEST(GltfLoader, OcclusionTextureDarkensTheAmbient) {
    TempDir dir;
    const uint32_t texel = 128u | 0xFF000000u;
    ASSERT_TRUE(writeRgba8(dir.path("ao.png"), 1, 1, &texel, 1).ok());
    const std::string json =
        texturedWall(R"({"pbrMetallicRoughness": {"metallicFactor": 0}, "occlusionTexture": {"index": 0, "strength": 0.75}})", "ao.png", false);
    GltfLoadResult r;
    const Status s = loadGltf(dir.write("occluded.gltf", json), {}, &r);
    ASSERT_TRUE(s.ok()) << s.message;
    for (const std::string& w : r.warnings) ADD_FAILURE() << "unexpected warning: " << w;
    ASSERT_EQ(r.scene.materials.size(), 1u);
    EXPECT_EQ(r.scene.materials[0].occlusionStrength, 0.75f);
    const double occlusion = 1.0 + 0.75 * (128.0 / 255.0 - 1.0);
    for (const bool textured : {true, false}) {
        if (!textured) r.scene.materials[0].occlusionTexture = -1;
        FrameSettings settings;
        settings.width = kWallW;
        settings.height = kWallH;
        settings.antialias = false;
        settings.ao.enabled = false;
        settings.composite.lightColor = glm::vec3(0.0f);
        settings.composite.ambientColor = settings.composite.groundAmbientColor = glm::vec3(0.5f);
        FrameRenderer renderer(settings);
        ASSERT_TRUE(renderer.setScene(r.scene).ok());
        Camera cam;
        cam.eye = glm::vec3(0.0f);
        cam.target = glm::vec3(0, 0, -1);
        cam.fovYDegrees = 90.0f;
        test::ThreadPool pool(2);
        ASSERT_TRUE(renderer.render(cam, pool).ok());
        const size_t centre = size_t(kWallH / 2) * kWallW + kWallW / 2;
        // The metallic-roughness ambient: the diffuse colour (white, metallic 0) plus F0 (0.04).
        const double want = 0.5 * 1.04 * (textured ? occlusion : 1.0);
        EXPECT_EQ(renderer.image()[centre], rgba(want, want, want)) << "textured " << textured;
        EXPECT_EQ(renderer.gbuffer().view().albedo[centre] >> 24, textured ? uint32_t(std::lround(occlusion * 255.0)) : 255u);
    }
}

// Texel lookups take a vector path for plain textured triangles and the
// scalar one with vertex colours: with white vertex colours (a factor of
// exactly 1) the two must give the same bits, for every wrap mode and filter
// of a 7 x 5 texture (not a power of two) over coordinates from -1.3 to 2.7.
TEST(GltfLoader, TexelLookupsAgreeWithTheScalarPath) {
    TempDir dir;
    std::vector<uint32_t> texels(35);
    for (size_t i = 0; i < texels.size(); ++i) texels[i] = uint32_t(i * 2654435761u) | 0xFF000000u;
    ASSERT_TRUE(writeRgba8(dir.path("odd.png"), 7, 5, texels.data(), 7).ok());
    for (const int wrap : {10497, 33071, 33648})
        for (const int filter : {9728, 9729}) {
            std::vector<uint32_t> plain;  // the scalar target's image without vertex colours
            for (const bool coloured : {false, true}) {
                SCOPED_TRACE("wrap " + std::to_string(wrap) + " filter " + std::to_string(filter));
                std::vector<uint8_t> buf;
                append<float>(buf, {-4, -4, -3, 4, -4, -3, 4, 4, -3, -4, 4, -3});
                append<float>(buf, {-1.3f, 2.7f, 2.7f, 2.7f, 2.7f, -1.3f, -1.3f, -1.3f});
                append<float>(buf, {1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1});
                append<uint16_t>(buf, {0, 1, 2, 0, 2, 3});
                const std::string json = R"({"asset": {"version": "2.0"}, "extensionsUsed": ["KHR_materials_unlit"],
                  "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
                  "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1)" + std::string(coloured ? R"(, "COLOR_0": 2)" : "") +
                                         R"(}, "indices": 3, "material": 0}]}],
                  "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.8, 0.7, 1], "baseColorTexture": {"index": 0}},
                                 "extensions": {"KHR_materials_unlit": {}}}],
                  "samplers": [{"magFilter": )" + std::to_string(filter) + R"(, "minFilter": )" + std::to_string(filter) +
                                         R"(, "wrapS": )" + std::to_string(wrap) + R"(, "wrapT": )" + std::to_string(wrap) + R"(}],
                  "textures": [{"source": 0, "sampler": 0}], "images": [{"uri": "odd.png"}],
                  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-4,-4,-3], "max": [4,4,-3]},
                                {"bufferView": 0, "byteOffset": 48, "componentType": 5126, "count": 4, "type": "VEC2"},
                                {"bufferView": 0, "byteOffset": 80, "componentType": 5126, "count": 4, "type": "VEC4"},
                                {"bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR"}],
                  "bufferViews": [{"buffer": 0, "byteLength": 144}, {"buffer": 0, "byteOffset": 144, "byteLength": 12}],
                  "buffers": [)" + embeddedBuffer(buf) + "]}";
                GltfLoadResult r;
                const Status st = loadGltf(dir.write("odd.gltf", json), {}, &r);
                ASSERT_TRUE(st.ok()) << st.message;
                for (const std::string& w : r.warnings) ADD_FAILURE() << "unexpected warning: " << w;
                for (const SimdTarget t : kAllSimdTargets) {
                    if (!simdTargetSupported(t)) continue;
                    const std::vector<uint32_t> image = renderWall(r.scene, t);
                    if (!coloured && t == SimdTarget::kScalar) plain = image;
                    EXPECT_EQ(image, plain) << simdTargetName(t) << (coloured ? " (scalar lookups)" : "");
                }
            }
        }
}

// A spot straight at the wall: full inside the inner cone, dark outside the
// outer one, the spec's t^2 between.
TEST(GltfLoader, SpotLightConeAsTheSpecSays) {
    const std::string lights = R"([{"type": "spot", "intensity": 2.0, "spot": {"innerConeAngle": 0.3, "outerConeAngle": 0.6}}])";
    TempDir dir;
    GltfLoadResult r;
    ASSERT_TRUE(loadGltf(dir.write("spot.gltf", litWall(lights, {R"({"translation": [0, 0, 1.0], "extensions": {"KHR_lights_punctual": {"light": 0}}})"})), {}, &r).ok());
    ASSERT_EQ(r.scene.lights.size(), 1u);
    const std::vector<uint32_t> image = renderWall(r.scene);
    // The spot at z = 1 points down -Z, at the wall's centre.
    for (int y = 0; y < kWallH; y += 5)
        for (int x = 0; x < kWallW; x += 5) {
            const glm::dvec3 p = wallPoint(x, y), toLight = glm::dvec3(0, 0, 1.0) - p;
            if (std::fabs(p.x) > 3.9 || std::fabs(p.y) > 3.9) continue;  // off the wall
            const double d = glm::length(toLight), cosAxis = toLight.z / d;
            const double t = std::clamp((cosAxis - std::cos(0.6)) / (std::cos(0.3) - std::cos(0.6)), 0.0, 1.0);
            const double e = 2.0 * cosAxis / (d * d) * t * t * brdfTimesPi(1.0, 0.0, 1.0, {0, 0, 1}, toLight / d, glm::normalize(-p));
            EXPECT_NEAR(double(image[size_t(y) * kWallW + size_t(x)] & 0xFF), double(srgbCode(e)), 1.0) << x << "," << y;
        }
}

// Lights, a hemisphere ambient and an exposure take composite's general path:
// the same bits on every SIMD target.
TEST(GltfLoader, LitWallIsTheSameOnEveryTarget) {
    const std::string lights = R"([{"type": "point", "intensity": 3.0}, {"type": "spot", "intensity": 2.0, "spot": {}}, {"type": "directional", "intensity": 0.2}])";
    std::vector<std::string> nodes;
    for (int i = 0; i < 3; ++i)
        nodes.push_back(R"({"translation": [)" + std::to_string(0.3 * i) + R"(, 0.2, 0.5], "extensions": {"KHR_lights_punctual": {"light": )" +
                        std::to_string(i) + "}}}");
    TempDir dir;
    GltfLoadResult r;
    const Status s = loadGltf(dir.write("lights.gltf", litWall(lights, nodes)), {}, &r);
    ASSERT_TRUE(s.ok()) << s.message;
    ASSERT_EQ(r.scene.lights.size(), 3u);
    const std::vector<uint32_t> reference = renderWall(r.scene, SimdTarget::kScalar);
    for (const SimdTarget t : kAllSimdTargets) {
        if (simdTargetSupported(t)) {
            EXPECT_EQ(renderWall(r.scene, t), reference) << simdTargetName(t);
        }
    }
}

// The rotation (x, y, z, w) that turns a light node's -Z into -toLight: a
// directional light from the direction toLight.
glm::dvec4 rotationTowards(const glm::dvec3& toLight) {
    const glm::dvec3 axis = glm::normalize(glm::cross(glm::dvec3(0, 0, -1), -toLight));
    const double angle = std::acos(glm::dot(glm::dvec3(0, 0, -1), -toLight));
    return {axis * std::sin(angle / 2.0), std::cos(angle / 2.0)};
}

// The wall (base colour 0.8, 0.6, 0.2 as the G-buffer stores it, facing +z)
// under a directional light of 1.5 from toLight, no ambient: every sampled
// pixel against the spec's BRDF at its own view direction, within one code.
void expectWallShadedAsTheBrdf(const std::vector<uint32_t>& image, const glm::dvec3& toLight, double metallic, double roughness) {
    const double base[3] = {srgbToLinear(float(srgbCode(0.8)) / 255.0f), srgbToLinear(float(srgbCode(0.6)) / 255.0f),
                            srgbToLinear(float(srgbCode(0.2)) / 255.0f)};
    int checked = 0;
    for (int y = 2; y < kWallH; y += 6)
        for (int x = 2; x < kWallW; x += 6) {
            const glm::dvec3 p = wallPoint(x, y);
            if (std::fabs(p.x) > 3.9 || std::fabs(p.y) > 3.9) continue;
            const glm::dvec3 v = glm::normalize(-p);
            for (int ch = 0; ch < 3; ++ch) {
                const double want = 1.5 * std::max(toLight.z, 0.0) * brdfTimesPi(base[ch], metallic, roughness, {0, 0, 1}, toLight, v);
                EXPECT_NEAR(double((image[size_t(y) * kWallW + size_t(x)] >> (8 * ch)) & 0xFF), double(srgbCode(want)), 1.0)
                    << "metallic " << metallic << " roughness " << roughness << " pixel " << x << "," << y << " channel " << ch;
            }
            ++checked;
        }
    EXPECT_GT(checked, 100);
}

// A metal and a dielectric wall under a directional light at a known angle,
// against the BRDF evaluated here (no ambient): each pixel's own view direction.
TEST(GltfLoader, MetallicRoughnessMatchesTheSpecsBrdf) {
    const glm::dvec3 toLight = glm::normalize(glm::dvec3(0.3, 0.4, 1.0));
    const glm::dvec4 q = rotationTowards(toLight);
    char node[256];
    std::snprintf(node, sizeof node, R"({"rotation": [%.17g, %.17g, %.17g, %.17g], "extensions": {"KHR_lights_punctual": {"light": 0}}})", q.x, q.y,
                  q.z, q.w);
    struct Case {
        double metallic, roughness;
    };
    for (const Case c : {Case{1.0, 0.5}, Case{0.0, 0.3}, Case{0.6, 0.8}}) {
        char material[256];
        std::snprintf(material, sizeof material,
                      R"({"pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.6, 0.2, 1], "metallicFactor": %g, "roughnessFactor": %g}})",
                      c.metallic, c.roughness);
        TempDir dir;
        GltfLoadResult r;
        const Status s = loadGltf(dir.write("pbr.gltf", litWall(R"([{"type": "directional", "intensity": 1.5}])", {node}, material)), {}, &r);
        ASSERT_TRUE(s.ok()) << s.message;
        ASSERT_EQ(r.scene.lights.size(), 1u);
        expectWallShadedAsTheBrdf(renderWall(r.scene), toLight, c.metallic, c.roughness);
    }
}

// An emissive texture (one texel) on a black wall, AO and anti-aliasing on:
// each pixel is emissiveFactor x strength x the texel's linear value, the
// lighting adding nothing (black light and ambient: Schlick's Fresnel
// reflects some of any light even at an F0 of 0).
TEST(GltfLoader, EmissiveTextureMultipliesTheEmission) {
    TempDir dir;
    const uint32_t texel = 200u | 100u << 8 | 50u << 16 | 0xFF000000u;
    ASSERT_TRUE(writeRgba8(dir.path("glow.png"), 1, 1, &texel, 1).ok());
    const std::string json = texturedWall(R"({"pbrMetallicRoughness": {"baseColorFactor": [0, 0, 0, 1]}, "emissiveTexture": {"index": 0},
        "emissiveFactor": [1, 0.5, 0.25], "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 1.5}}})",
                                          "glow.png", false);
    GltfLoadResult r;
    const Status s = loadGltf(dir.write("glow.gltf", json), {}, &r);
    ASSERT_TRUE(s.ok()) << s.message;
    for (const std::string& w : r.warnings)
        if (w.find("KHR_materials_emissive_strength") == std::string::npos) ADD_FAILURE() << "unexpected warning: " << w;
    ASSERT_EQ(r.scene.materials.size(), 1u);
    ASSERT_GE(r.scene.materials[0].emissiveTexture, 0);
    FrameSettings settings;
    settings.width = kWallW;
    settings.height = kWallH;
    settings.composite.lightColor = settings.composite.ambientColor = settings.composite.groundAmbientColor = glm::vec3(0.0f);
    const std::vector<uint32_t> image = renderFromOrigin(r.scene, settings, 90.0f);
    const double factor[3] = {1.5, 0.75, 0.375};
    int checked = 0;
    for (int y = 1; y < kWallH; y += 5)
        for (int x = 1; x < kWallW; x += 5) {
            const glm::dvec3 p = wallPoint(x, y);
            if (std::fabs(p.x) > 3.9) continue;
            for (int ch = 0; ch < 3; ++ch) {
                const double want = factor[ch] * srgbToLinear(float((texel >> (8 * ch)) & 0xFF) / 255.0f);
                EXPECT_NEAR(double((image[size_t(y) * kWallW + size_t(x)] >> (8 * ch)) & 0xFF), double(srgbCode(want)), 1.0)
                    << "pixel " << x << "," << y << " channel " << ch;
            }
            ++checked;
        }
    EXPECT_GT(checked, 150);
}

// A metallic-roughness texture (one texel: G roughness 153, B metallic 102)
// under a directional light at a known angle: the factors times the texel's
// channels, against the BRDF evaluated here, on every SIMD target.
TEST(GltfLoader, MetallicRoughnessTextureScalesTheFactors) {
    TempDir dir;
    const uint32_t texel = 0u | 153u << 8 | 102u << 16 | 0xFF000000u;
    ASSERT_TRUE(writeRgba8(dir.path("mr.png"), 1, 1, &texel, 1).ok());
    const glm::dvec3 toLight = glm::normalize(glm::dvec3(0.3, 0.4, 1.0));
    const glm::dvec4 q = rotationTowards(toLight);
    char rotation[128];
    std::snprintf(rotation, sizeof rotation, "%.17g, %.17g, %.17g, %.17g", q.x, q.y, q.z, q.w);
    for (const double metallicFactor : {1.0, 0.5}) {
        char material[256];
        std::snprintf(material, sizeof material,
                      R"({"pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.6, 0.2, 1], "metallicFactor": %g, "roughnessFactor": 1,
                          "metallicRoughnessTexture": {"index": 0}}})",
                      metallicFactor);
        GltfLoadResult r;
        const Status s = loadGltf(dir.write("mr.gltf", texturedWall(material, "mr.png", false, 1.5, rotation)), {}, &r);
        ASSERT_TRUE(s.ok()) << s.message;
        for (const std::string& w : r.warnings) ADD_FAILURE() << "unexpected warning: " << w;
        const std::vector<uint32_t> image = renderWall(r.scene);
        for (const SimdTarget t : kAllSimdTargets) {
            if (!simdTargetSupported(t)) continue;
            EXPECT_EQ(renderWall(r.scene, t), image) << simdTargetName(t);
        }
        expectWallShadedAsTheBrdf(image, toLight, metallicFactor * 102.0 / 255.0, 153.0 / 255.0);
    }
}

// Square quads facing the camera, centred on the view axis: half-size, z, and
// the material (JSON) of each; one mesh, node and material per quad, in order.
struct Quad {
    double half, z;
    std::string material;
};
std::string quadsFile(const std::vector<Quad>& quads) {
    std::vector<uint8_t> buf;
    for (const Quad& q : quads) {
        const float h = float(q.half), z = float(q.z);
        append<float>(buf, {-h, -h, z, h, -h, z, h, h, z, -h, h, z});
    }
    const size_t indexOffset = buf.size();
    append<uint16_t>(buf, {0, 1, 2, 0, 2, 3});
    std::string nodes, meshes, materials, accessors, roots;
    for (size_t i = 0; i < quads.size(); ++i) {
        const std::string n = std::to_string(i), sep = i ? ", " : "";
        char bounds[128];
        std::snprintf(bounds, sizeof bounds, R"("min": [%g, %g, %g], "max": [%g, %g, %g])", -quads[i].half, -quads[i].half, quads[i].z,
                      quads[i].half, quads[i].half, quads[i].z);
        roots += sep + n;
        nodes += sep + R"({"mesh": )" + n + "}";
        meshes += sep + R"({"primitives": [{"attributes": {"POSITION": )" + n + R"(}, "indices": )" + std::to_string(quads.size()) +
                  R"(, "material": )" + n + "}]}";
        materials += sep + quads[i].material;
        accessors += sep + R"({"bufferView": 0, "byteOffset": )" + std::to_string(48 * i) +
                     R"(, "componentType": 5126, "count": 4, "type": "VEC3", )" + bounds + "}";
    }
    accessors += R"(, {"bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR"})";
    return R"({"asset": {"version": "2.0"}, "extensionsUsed": ["KHR_materials_unlit"], "scenes": [{"nodes": [)" + roots +
           R"(]}], "nodes": [)" + nodes + R"(], "meshes": [)" + meshes + R"(], "materials": [)" + materials + R"(],
      "accessors": [)" + accessors + R"(],
      "bufferViews": [{"buffer": 0, "byteLength": )" + std::to_string(indexOffset) + R"(}, {"buffer": 0, "byteOffset": )" +
           std::to_string(indexOffset) + R"(, "byteLength": 12}],
      "buffers": [)" + embeddedBuffer(buf) + "]}";
}

// Alpha BLEND: unlit layers of known colours and alphas over an opaque quad
// and the background, listed nearest first in the file: each pixel is the
// layers blended over what is behind, farthest first, in linear light (each
// step rounded to an sRGB code, as the image stores it); a layer behind the
// opaque quad does not show there.
TEST(GltfLoader, AlphaBlendedLayersComposeFarthestFirst) {
    auto unlit = [](double r, double g, double b, double a) {
        char m[256];
        std::snprintf(m, sizeof m, R"({"pbrMetallicRoughness": {"baseColorFactor": [%g, %g, %g, %g]}, "alphaMode": "%s",
                         "extensions": {"KHR_materials_unlit": {}}})",
                      r, g, b, a, a < 1.0 ? "BLEND" : "OPAQUE");
        return std::string(m);
    };
    const std::string json = quadsFile({{1.0, -2.0, unlit(0.9, 0.1, 0.1, 0.4)},    // nearest
                                        {2.0, -3.0, unlit(0.1, 0.8, 0.2, 0.5)},
                                        {1.0, -4.0, unlit(0.2, 0.3, 0.9, 1.0)},    // opaque
                                        {3.0, -6.0, unlit(0.7, 0.7, 0.1, 0.75)}});  // farthest, mostly behind the opaque one
    TempDir dir;
    GltfLoadResult r;
    const Status s = loadGltf(dir.write("layers.gltf", json), {}, &r);
    ASSERT_TRUE(s.ok()) << s.message;
    for (const std::string& w : r.warnings) ADD_FAILURE() << "unexpected warning: " << w;
    ASSERT_EQ(r.scene.materials.size(), 4u);
    EXPECT_TRUE(r.scene.materials[0].alphaBlend);
    EXPECT_FALSE(r.scene.materials[2].alphaBlend);
    FrameSettings settings;
    settings.width = settings.height = 64;
    const std::vector<uint32_t> image = renderFromOrigin(r.scene, settings, 90.0f);
    // The expected colour: codes decoded, blended in double, encoded per layer.
    auto decode = [](uint32_t code) { return double(srgbToLinear(float(code) / 255.0f)); };
    auto over = [&](uint32_t back, double cr, double cg, double cb, double a) {
        const uint32_t front = rgba(cr, cg, cb);
        const double alpha = double(std::lround(a * 255.0)) / 255.0;
        uint32_t out = 0xFF000000u;
        for (int k = 0; k < 3; ++k)
            out |= srgbCode(decode((front >> (8 * k)) & 0xFF) * alpha + decode((back >> (8 * k)) & 0xFF) * (1.0 - alpha)) << (8 * k);
        return out;
    };
    const uint32_t background = settings.composite.background;
    auto near1 = [](uint32_t want, uint32_t got) {
        for (int k = 0; k < 3; ++k)
            if (std::abs(int((want >> (8 * k)) & 0xFF) - int((got >> (8 * k)) & 0xFF)) > 1) return false;
        return true;
    };
    // Pixel columns at ndc 0 (every quad), 0.375 (all but the opaque one) and 0.6 (the second quad alone), row 32.
    const uint32_t centre = over(over(rgba(0.2, 0.3, 0.9), 0.1, 0.8, 0.2, 0.5), 0.9, 0.1, 0.1, 0.4);
    const uint32_t beside = over(over(over(background, 0.7, 0.7, 0.1, 0.75), 0.1, 0.8, 0.2, 0.5), 0.9, 0.1, 0.1, 0.4);
    const uint32_t outer = over(background, 0.1, 0.8, 0.2, 0.5);
    for (const auto& [x, want] : {std::pair{32, centre}, std::pair{44, beside}, std::pair{51, outer}}) {
        const uint32_t got = image[32 * 64 + size_t(x)];
        EXPECT_TRUE(near1(want, got)) << "x " << x << std::hex << ": want " << want << ", got " << got;
    }
    for (const SimdTarget t : kAllSimdTargets) {
        if (!simdTargetSupported(t)) continue;
        FrameSettings other = settings;
        other.simd = t;
        EXPECT_EQ(renderFromOrigin(r.scene, other, 90.0f), image) << simdTargetName(t);
    }
    // Drawn opaque instead, the nearest quad would hide the rest: the test sees the blend.
    for (Material& m : r.scene.materials) m.alphaBlend = false;
    EXPECT_EQ(renderFromOrigin(r.scene, settings, 90.0f)[32 * 64 + 32], rgba(0.9, 0.1, 0.1));
}

// A blended layer's silhouette is anti-aliased like an opaque one: an unlit
// quad (alpha 0.5) whose right edge runs through the centres of pixel
// column 40 leaves that column half covered: half the blend, half the
// background, in linear light (within a sample of the 16, plus a code).
TEST(GltfLoader, BlendedLayerSilhouetteIsAntiAliased) {
    std::vector<uint8_t> buf;
    const float right = float(2.0 * (40.5 / 32.0 - 1.0));  // pixel 40's centre at z = -2 (90 degrees, 64 px)
    append<float>(buf, {-1, -1, -2, right, -1, -2, right, 1, -2, -1, 1, -2});
    append<uint16_t>(buf, {0, 1, 2, 0, 2, 3});
    const std::string json = R"({"asset": {"version": "2.0"}, "extensionsUsed": ["KHR_materials_unlit"], "scenes": [{"nodes": [0]}],
      "nodes": [{"mesh": 0}], "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}]}],
      "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.8, 0.1, 0.5]}, "alphaMode": "BLEND",
                     "extensions": {"KHR_materials_unlit": {}}}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, -1, -2], "max": [)" +
                             std::to_string(right) + R"(, 1, -2]},
                    {"bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR"}],
      "bufferViews": [{"buffer": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 12}],
      "buffers": [)" + embeddedBuffer(buf) + "]}";
    TempDir dir;
    GltfLoadResult r;
    const Status s = loadGltf(dir.write("edge.gltf", json), {}, &r);
    ASSERT_TRUE(s.ok()) << s.message;
    FrameSettings settings;
    settings.width = settings.height = 64;
    const std::vector<uint32_t> image = renderFromOrigin(r.scene, settings, 90.0f);
    const uint32_t background = settings.composite.background, front = rgba(0.9, 0.8, 0.1);
    auto decode = [](uint32_t c, int k) { return double(srgbToLinear(float((c >> (8 * k)) & 0xFF) / 255.0f)); };
    const double alpha = 128.0 / 255.0;
    for (int k = 0; k < 3; ++k) {
        const double inside = decode(front, k) * alpha + decode(background, k) * (1.0 - alpha), outside = decode(background, k);
        EXPECT_NEAR(double((image[32 * 64 + 38] >> (8 * k)) & 0xFF), double(srgbCode(inside)), 1.0) << "inside, channel " << k;
        EXPECT_EQ((image[32 * 64 + 43] >> (8 * k)) & 0xFF, srgbCode(outside)) << "outside, channel " << k;
        // Half the samples, give or take one of 16: the colour between those bounds.
        const double lo = srgbCode(outside + (inside - outside) * 7.0 / 16.0), hi = srgbCode(outside + (inside - outside) * 9.0 / 16.0);
        const double edge = double((image[32 * 64 + 40] >> (8 * k)) & 0xFF);
        EXPECT_GE(edge, std::min(lo, hi) - 1.0) << "edge, channel " << k;
        EXPECT_LE(edge, std::max(lo, hi) + 1.0) << "edge, channel " << k;
    }
}

// A blended layer wholly behind an opaque quad changes no pixel, its edge
// coverage included (anti-aliasing on): the image equals the one without it.
// Its edges lie within a pixel of the quad's, where the quad's own edge
// coverage has mixed colours that a second resolve would mix again.
TEST(GltfLoader, HiddenBlendedLayerLeavesTheImageAlone) {
    const std::string opaque = R"({"pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.3, 0.9, 1], "metallicFactor": 0}})";
    const std::string glass = R"({"pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.8, 0.1, 0.5]}, "alphaMode": "BLEND"})";
    TempDir dir;
    GltfLoadResult with, without;
    ASSERT_TRUE(loadGltf(dir.write("hidden.gltf", quadsFile({{1.5, -3.0, opaque}, {2.47, -5.0, glass}})), {}, &with).ok());
    ASSERT_TRUE(loadGltf(dir.write("alone.gltf", quadsFile({{1.5, -3.0, opaque}})), {}, &without).ok());
    FrameSettings settings;
    settings.width = settings.height = 64;
    EXPECT_EQ(renderFromOrigin(with.scene, settings, 90.0f), renderFromOrigin(without.scene, settings, 90.0f));
    // Moved in front, the same layer shows.
    with.scene.instances[1].world = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, 3));
    EXPECT_NE(renderFromOrigin(with.scene, settings, 90.0f), renderFromOrigin(without.scene, settings, 90.0f));
}

TEST(GltfLoader, MalformedLightsAreWarnedAndSkipped) {
    const std::string lights = R"([{"type": "area"}, {"type": "point", "intensity": -1}, {"type": "spot", "spot": {"innerConeAngle": 0.9, "outerConeAngle": 0.5}}])";
    std::vector<std::string> nodes;
    for (const int light : {0, 1, 2, 7}) nodes.push_back(R"({"extensions": {"KHR_lights_punctual": {"light": )" + std::to_string(light) + "}}}");
    TempDir dir;
    GltfLoadResult r;
    ASSERT_TRUE(loadGltf(dir.write("badlights.gltf", litWall(lights, nodes)), {}, &r).ok());
    EXPECT_TRUE(r.scene.lights.empty());
    std::string all;
    for (const std::string& w : r.warnings) all += w + "\n";
    for (const char* expected : {"lights[0].type: 'area' is not directional, point or spot; no light",
                                 "lights[1]: color, intensity and range must be finite and >= 0; no light",
                                 "lights[2].spot: needs 0 <= innerConeAngle < outerConeAngle <= pi/2; no light",
                                 "nodes[4].extensions.KHR_lights_punctual.light: not an index of the file's lights; no light"})
        EXPECT_NE(all.find(expected), std::string::npos) << "missing: " << expected << "\nin:\n" << all;
}

TEST(GltfLoader, FuzzRegressionFilesFailCleanly) {
    const std::filesystem::path dir = OBSCURA_FUZZ_REGRESSIONS;
    size_t files = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        GltfLoadResult r;
        const Status s = loadGltf(entry.path().string(), {}, &r);
        ++files;
        if (s.ok()) {
            // What loads must also render (or fail) cleanly: the fuzzers' whole-frame target found those too.
            FrameSettings fs;
            fs.width = 64;
            fs.height = 48;
            FrameRenderer renderer(fs);
            test::ThreadPool pool(2);
            if (renderer.setScene(r.scene).ok())
                (void)renderer.render(r.scene.defaultCamera ? *r.scene.defaultCamera : frameSphere(r.scene.bounds()), pool);
        }
        if (entry.path().filename() == "glb-chunk-longer-than-the-file.glb") {
            // A 25-byte file declaring a 486 MB JSON chunk: refused without allocating it.
            EXPECT_FALSE(s.ok());
        }
        if (entry.path().filename() == "bufferview-past-its-buffer.glb") {
            // tinygltf would hand the view's bytes, past the buffer's end, to the image decoder.
            EXPECT_EQ(s.code, StatusCode::kBadInput);
            EXPECT_NE(s.message.find("bufferViews[3]: byteOffset + byteLength (3273) exceeds buffers[0].byteLength (1636)"),
                      std::string::npos) << s.message;
        }
    }
    EXPECT_GE(files, 1u);
}

TEST(GltfLoader, WrongTypesFilesNameTheirField) {
    const std::string dir = "/usr/share/assimp/models/glTF2/wrongTypes/";
    ASSERT_TRUE(fs::exists(dir)) << "assimp-testmodels is not installed (tools/scripts/install-deps.sh installs it)";
    const std::pair<const char*, const char*> cases[] = {
        {"badArray.gltf", "meshes[0].primitives: expected an array, got an object"},
        {"badExtension.gltf", "baseColorTexture.extensions.KHR_texture_transform: expected an object, got a string"},
        {"badNumber.gltf", "materials[0].normalTexture.scale: expected a number, got a string"},
        {"badObject.gltf", "materials[0].pbrMetallicRoughness: expected an object, got an array"},
        {"badString.gltf", "scenes[0].name: expected a string, got a number"},
        {"badUint.gltf", "baseColorTexture.index: expected an index (an integer >= 0), got -1"},
    };
    for (const auto& [file, warning] : cases) {
        GltfLoadResult r;
        const Status s = loadGltf(dir + file, {}, &r);
        EXPECT_TRUE(s.ok()) << file << ": " << s.message;
        bool found = false;
        for (const std::string& w : r.warnings) found = found || w.find(warning) != std::string::npos;
        EXPECT_TRUE(found) << file << " should warn: " << warning;
    }
}

TEST(GltfLoader, AssimpTestModelsFolder) {
    const fs::path root = "/usr/share/assimp/models/glTF2";
    if (!fs::is_directory(root)) GTEST_SKIP() << "assimp-testmodels is not installed";
    const std::map<std::string, Outcome> table = {
        {"2CylinderEngine-glTF-Binary/2CylinderEngine.glb", Outcome::kRenders},
        {"BoxBadNormals-glTF-Binary/BoxBadNormals.glb", Outcome::kRenders},
        {"BoxTexcoords-glTF/boxTexcoords.gltf", Outcome::kRenders},
        {"BoxTextured-glTF-Binary/BoxTextured.glb", Outcome::kRenders},
        {"BoxTextured-glTF-Embedded/BoxTextured.gltf", Outcome::kRenders},
        {"BoxTextured-glTF-pbrSpecularGlossiness/BoxTextured.gltf", Outcome::kRenders},
        {"BoxTextured-glTF-techniqueWebGL/BoxTextured.gltf", Outcome::kUnsupported},
        {"BoxTextured-glTF/BoxTextured.gltf", Outcome::kRenders},
        {"BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", Outcome::kRefused},
        {"ClearCoat-glTF/ClearCoatTest.gltf", Outcome::kRenders},
        {"IncorrectVertexArrays/Cube.gltf", Outcome::kRenders},
        {"IndexOutOfRange/AllIndicesOutOfRange.gltf", Outcome::kRefused},
        {"IndexOutOfRange/IndexOutOfRange.gltf", Outcome::kRenders},
        {"MissingBin/BoxTextured.gltf", Outcome::kRefused},
        {"RecursiveNodes/RecursiveNodes.gltf", Outcome::kRefused},
        {"SchemaFailures/sceneWrongType.gltf", Outcome::kRefused},
        {"TestNoRootNode/NoScene.gltf", Outcome::kRendersNothing},
        {"TestNoRootNode/SceneWithoutNodes.gltf", Outcome::kRendersNothing},
        {"cameras/Cameras.gltf", Outcome::kRenders},
        {"draco/2CylinderEngine.gltf", Outcome::kUnsupported},
        {"glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf", Outcome::kRenders},
        {"issue_3269/texcoord_crash.gltf", Outcome::kRenders},
        {"simple_skin/simple_skin.gltf", Outcome::kRenders},
        {"textureTransform/TextureTransformTest.gltf", Outcome::kRenders},
        {"wrongTypes/badArray.gltf", Outcome::kRendersNothing},  // "primitives" is an object
        {"wrongTypes/badExtension.gltf", Outcome::kRenders},
        {"wrongTypes/badNumber.gltf", Outcome::kRenders},
        {"wrongTypes/badObject.gltf", Outcome::kRenders},
        {"wrongTypes/badString.gltf", Outcome::kRenders},
        {"wrongTypes/badUint.gltf", Outcome::kRenders},
    };
    size_t seen = 0;
    for (const auto& entry : fs::recursive_directory_iterator(root)) {
        const std::string ext = entry.path().extension().string();
        if (ext != ".gltf" && ext != ".glb") continue;
        const std::string rel = fs::relative(entry.path(), root).string();
        Outcome expected;
        if (rel.rfind("glTF-Asset-Generator/Mesh_PrimitiveMode/", 0) == 0) {
            const int n = std::stoi(rel.substr(rel.size() - 7, 2));  // Mesh_PrimitiveMode_NN.gltf
            expected = (n <= 3 || (n >= 7 && n <= 10)) ? Outcome::kRendersNothing : Outcome::kRenders;
        } else {
            auto it = table.find(rel);
            ASSERT_NE(it, table.end()) << rel << " is not in the table: add its expected outcome";
            expected = it->second;
        }
        ++seen;
        GltfLoadResult r;
        // The log callback hears every warning and the failure's reason.
        std::vector<std::string> logged;
        GltfLoadOptions options;
        options.log = {[](void* out, LogLevel, const char* m) { static_cast<std::vector<std::string>*>(out)->push_back(m); },
                       &logged};
        const Status s = loadGltf(entry.path().string(), options, &r);
        EXPECT_EQ(logged.size(), r.warnings.size() + (s.ok() ? 0 : 1)) << rel;
        switch (expected) {
            case Outcome::kRefused:
                EXPECT_EQ(s.code, StatusCode::kBadInput) << rel << ": " << s.message;
                EXPECT_NE(s.message.find(entry.path().string()), std::string::npos) << "names the file";
                break;
            case Outcome::kUnsupported: EXPECT_EQ(s.code, StatusCode::kUnsupported) << rel << ": " << s.message; break;
            case Outcome::kRendersNothing:
                EXPECT_TRUE(s.ok()) << rel << ": " << s.message;
                EXPECT_TRUE(r.scene.instances.empty()) << rel;
                EXPECT_FALSE(r.warnings.empty()) << rel << " must warn that nothing is drawn";
                break;
            case Outcome::kRenders: {
                ASSERT_TRUE(s.ok()) << rel << ": " << s.message;
                EXPECT_FALSE(r.scene.instances.empty()) << rel;
                FrameSettings fs;
                fs.width = 48;
                fs.height = 32;
                FrameRenderer renderer(fs);
                ASSERT_TRUE(renderer.setScene(r.scene).ok());
                SerialScheduler sched;
                ASSERT_TRUE(renderer.render(frameSphere(r.scene.bounds()), sched).ok()) << rel;
                int covered = 0;
                const auto v = renderer.gbuffer().view();
                for (int i = 0; i < 48 * 32; ++i) covered += v.primId[i] != kNoPrimitive;
                EXPECT_GT(covered, 20) << rel << " renders something in the default view";
                break;
            }
        }
    }
    EXPECT_GE(seen, 46u);
}

TEST(GltfLoader, Gltf1FolderIsRefusedAsUnsupported) {
    const fs::path root = "/usr/share/assimp/models/glTF";
    if (!fs::is_directory(root)) GTEST_SKIP() << "assimp-testmodels is not installed";
    int n = 0;
    for (const auto& entry : fs::recursive_directory_iterator(root)) {
        const std::string ext = entry.path().extension().string();
        if (ext != ".gltf" && ext != ".glb") continue;
        GltfLoadResult r;
        const Status s = loadGltf(entry.path().string(), {}, &r);
        EXPECT_EQ(s.code, StatusCode::kUnsupported) << entry.path() << ": " << s.message;
        EXPECT_NE(s.message.find("glTF 1.0"), std::string::npos) << s.message;
        ++n;
    }
    EXPECT_GE(n, 7);
}

}  // namespace
}  // namespace obscura
