#pragma once
// Comparing and presenting images: pixel hashes (goldens), file diffs with a
// heat map, and labelled contact sheets. Evaluation code: the tools and tests
// use it, the engine does not. Without image files (-DOBSCURA_IMAGE_FILES=OFF) only
// the hashes work; the rest fails with kUnsupported.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "obscura/status.h"

namespace obscura {

//! One labelled tile of a contact sheet (RGBA8, R in the low byte, tightly packed).
struct SheetImage {
    const uint32_t* pixels;
    int width, height;
    std::string label;
};

//! Lays `images` out in a grid of `columns`, each with its label under it
//! (DejaVu Sans through OpenImageIO's text rendering; unlabeled if the font is
//! missing), and writes the sheet like writeRgba8.
Status writeContactSheet(const std::string& path, const std::vector<SheetImage>& images, int columns);

//! SHA-256 (hex) of pixel data, not of a file: the digest covers "WxH FORMAT\n"
//! then each row's `rowBytes` bytes, so padding and file encoders never matter.
std::string pixelHash(int width, int height, const std::string& format, const void* data, size_t rowBytes,
                      size_t strideBytes);

struct ImageDiff {
    int width = 0, height = 0, channels = 0;
    double maxError = 0, meanError = 0, psnr = 0;
    uint64_t differingPixels = 0;
};

//! Compares two image files of the same size (any format OpenImageIO reads),
//! values normalized to [0, 1]; optionally writes a heat map of the per-pixel
//! maximum channel difference (inferno colour map, scaled to the largest error).
Status diffImages(const std::string& a, const std::string& b, const std::string& heatmapPath, ImageDiff* out);

//! Channel 0 of an image file as floats (any format OpenImageIO reads).
Status readChannel0(const std::string& path, std::vector<float>* out, int* width, int* height);

}  // namespace obscura
