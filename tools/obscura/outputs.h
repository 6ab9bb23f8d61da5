#pragma once
// Image files of a rendered frame, as copies that outlive the renderer's buffers
// (so that `batch` can write one view while it renders the next).
#include <cstdint>
#include <string>
#include <vector>

#include "obscura/frame_renderer.h"

namespace obscura::cli {

struct OutputFile {
    std::string path;
    int width = 0, height = 0, channels = 0;
    std::vector<uint32_t> rgba;  // RGBA8 images (the frame, albedo)
    std::vector<float> values;   // float passes, `channels` per pixel
    std::string text;            // a text file (when there are no pixels)
};

//! The final image.
OutputFile imageOutput(const std::string& path, const FrameRenderer& renderer);
//! One AOV (kAovNames, options.h); `referenceAo` replaces the SSAO for "ao".
OutputFile aovOutput(const std::string& aov, const std::string& path, const FrameRenderer& renderer,
                     const PlaneView* referenceAo = nullptr);
//! The path an AOV goes to beside `imagePath`: NAME.P.exr, or NAME.albedo.png.
std::string aovPath(const std::string& imagePath, const std::string& aov);
//! The camera as data (size, intrinsics K in pixels, world-to-camera in OpenGL and
//! OpenCV axes, near, far), JSON, as the Python package's Frame.camera_info gives it.
OutputFile cameraOutput(const std::string& path, const Camera& camera, int width, int height);
Status writeOutput(const OutputFile& file);

}  // namespace obscura::cli
