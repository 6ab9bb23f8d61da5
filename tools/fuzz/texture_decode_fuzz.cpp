// Fuzz target: the texture decode path with its budgets. The bytes become the
// one image of a textured quad, embedded as a data URI, then loaded and drawn.
#include <string>
#include <vector>

#include "fuzz_util.h"
#include "obscura/frame_renderer.h"
#include "obscura/gltf_loader.h"

namespace {

std::string base64(const uint8_t* data, size_t size) {
    static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < size; i += 3) {
        const uint32_t v = uint32_t(data[i]) << 16 | (i + 1 < size ? uint32_t(data[i + 1]) << 8 : 0u) | (i + 2 < size ? data[i + 2] : 0u);
        out += digits[(v >> 18) & 63];
        out += digits[(v >> 12) & 63];
        out += i + 1 < size ? digits[(v >> 6) & 63] : '=';
        out += i + 2 < size ? digits[v & 63] : '=';
    }
    return out;
}

// A quad (positions, uvs, indices) as base64: 4 x vec3, 4 x vec2, 6 x u16.
const char* kQuadBuffer =
    "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAACAPwAAgD8AAAAAAAAAAAAAgD8AAAAAAAAAAAAAAAAAAIA/AAAAAAAAgD8AAIA/AAAAAAAAgD8AAAEAAgAAAAIAAwA=";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string mime = size >= 2 && data[0] == 0xFF && data[1] == 0xD8 ? "image/jpeg" : "image/png";
    const std::string json = std::string(R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2, "material": 0}]}],
      "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
      "textures": [{"source": 0}], "images": [{"uri": "data:)") + mime + ";base64," + base64(data, size) + R"("}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
                    {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
                    {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}],
      "bufferViews": [{"buffer": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 32},
                      {"buffer": 0, "byteOffset": 80, "byteLength": 12}],
      "buffers": [{"byteLength": 92, "uri": "data:application/octet-stream;base64,)" + kQuadBuffer + R"("}]})";
    obscura::GltfLoadResult result;
    const std::string path = obscura::fuzz::writeInput(reinterpret_cast<const uint8_t*>(json.data()), json.size());
    if (!obscura::loadGltf(path, {}, &result).ok()) return 0;
    obscura::FrameSettings settings;
    settings.width = 16;
    settings.height = 16;
    obscura::FrameRenderer renderer(settings);
    if (!renderer.setScene(result.scene).ok()) return 0;
    obscura::Camera camera;
    camera.eye = {0.5f, 0.5f, 2.0f};
    camera.target = {0.5f, 0.5f, 0.0f};
    obscura::SerialScheduler serial;
    (void)renderer.render(camera, serial);
    return 0;
}
