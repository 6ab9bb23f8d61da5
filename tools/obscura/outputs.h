#pragma once
// Image files of a rendered frame, as copies that outlive the renderer's buffers
// (so that `batch` can write one view while it renders the next).
#include <cstdint>
#include <string>
#include <vector>

#include "obscura/frame_renderer.h"
#include "obscura/gltf_loader.h"

namespace obscura::cli {

struct OutputFile {
    std::string path;
    int width = 0, height = 0, channels = 0;
    std::vector<uint32_t> rgba;  // RGBA8 images (the frame, albedo)
    std::vector<float> values;   // float passes, `channels` per pixel
    std::vector<uint32_t> ids;   // an id pass, one per pixel
    std::string text;            // a text file (when there are no pixels)
    bool opaque = false;         // rgba: a rendered image, written without alpha (writeRgba8)
};

//! The final image.
OutputFile imageOutput(const std::string& path, const FrameRenderer& renderer);
//! Where the id passes look up a pixel's instance: the rendered scene and,
//! for a glTF file, its instances' nodes and classes (null or empty: none).
struct IdSource {
    const Scene* scene = nullptr;
    const std::vector<GltfInstanceInfo>* instances = nullptr;
};
//! Background (and unknown) value of every id pass.
inline constexpr uint32_t kNoId = 0xFFFFFFFFu;
//! instance, semantic, mesh, material, node, primitive: 32-bit unsigned passes.
bool isIdAov(const std::string& aov);
//! One AOV (kAovNames, options.h); `referenceAo` replaces the SSAO for "ao";
//! the id passes need `ids`.
OutputFile aovOutput(const std::string& aov, const std::string& path, const FrameRenderer& renderer,
                     const PlaneView* referenceAo = nullptr, const IdSource* ids = nullptr);
//! The id passes' key: per instance its mesh, material, node (index and name)
//! and semantic class, and the background value (JSON).
OutputFile idsOutput(const std::string& path, const IdSource& ids);
//! The path an AOV goes to beside `imagePath`: NAME.P.exr, or NAME.albedo.png.
std::string aovPath(const std::string& imagePath, const std::string& aov);
//! The camera as data (size, intrinsics K in pixels, world-to-camera in OpenGL and
//! OpenCV axes, near, far), JSON, as the Python package's Frame.camera_info gives it.
OutputFile cameraOutput(const std::string& path, const Camera& camera, int width, int height);
Status writeOutput(const OutputFile& file);

}  // namespace obscura::cli
