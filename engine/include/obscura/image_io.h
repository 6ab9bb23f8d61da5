#pragma once
// Image output through OpenImageIO. Files are written to a temporary file in
// the destination folder and renamed into place, so a failed or interrupted
// write never leaves a half-written image and never replaces a good one. A build
// configured with -DOBSCURA_IMAGE_FILES=OFF has no OpenImageIO: every writer fails with kUnsupported.
#include <cstdint>
#include <string>
#include <vector>

#include "obscura/status.h"

namespace obscura {

//! Writes 8-bit RGBA pixels (R in the low byte, row 0 at the top) to `path`;
//! the format follows the extension (.png, .jpg, .tif, .exr). Alpha is dropped
//! for JPEG, and with `opaque` (a rendered image: alpha 255 everywhere) for all
//! but EXR. PNG is written fast rather than small: zlib level 1, no row filter.
Status writeRgba8(const std::string& path, int width, int height, const uint32_t* pixels, int stride, bool opaque = false);

//! Writes `channels` float channels per pixel (interleaved, row 0 at the top).
Status writeFloat(const std::string& path, int width, int height, int channels, const float* pixels);
//! One 32-bit unsigned channel (ids), exactly: .exr or .tif only.
Status writeUint32(const std::string& path, int width, int height, const uint32_t* pixels);

}  // namespace obscura
