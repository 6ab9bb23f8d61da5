// Fuzz target: a whole load and render of a tiny frame from arbitrary bytes,
// from the file's first camera or a view of its bounds.
#include <algorithm>

#include "fuzz_util.h"
#include "obscura/frame_renderer.h"
#include "obscura/gltf_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    obscura::GltfLoadResult result;
    if (!obscura::loadGltf(obscura::fuzz::writeInput(data, size), {}, &result).ok()) return 0;
    obscura::FrameSettings settings;
    settings.width = 24;
    settings.height = 16;
    obscura::FrameRenderer renderer(settings);
    if (!renderer.setScene(result.scene).ok()) return 0;
    obscura::Camera camera;
    if (!result.cameras.empty()) {
        camera = result.cameras.front().camera;
    } else {
        const auto b = result.scene.bounds();
        camera.target = b.center;
        camera.eye = b.center + glm::vec3(0.0f, 0.0f, 2.5f * std::max(b.radius, 1e-3f));
        camera.nearPlane = std::max(1e-4f, 0.01f * b.radius);
        camera.farPlane = std::max(camera.nearPlane * 2.0f, 10.0f * b.radius);
    }
    obscura::SerialScheduler serial;
    (void)renderer.render(camera, serial);
    return 0;
}
