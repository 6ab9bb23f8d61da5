#include "obscura/image_io.h"


#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imageio.h>

#include "obscura/color.h"

namespace obscura {
namespace {

namespace fs = std::filesystem;

std::string extensionOf(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

// Writes through a temporary name beside `path`, renamed only after a
// successful close; the temporary keeps the real extension so that
// OpenImageIO picks the right format.
Status writeAtomically(const std::string& path, OIIO::ImageSpec spec, OIIO::TypeDesc format,
                       const void* data, OIIO::stride_t yStride) {
    // A fixed date: OpenImageIO stamps files with the time of writing where the
    // spec has none (an EXR's capDate), so two runs' files differed in bytes.
    spec.attribute("DateTime", "1970:01:01 00:00:00");
    const fs::path target(path);
    const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        return Status::error(StatusCode::kIoError, path + ": folder " + dir.string() + " does not exist");
    // Built with append: GCC 12's -Wrestrict misfires on chained operator+ (GCC bug 105329).
    std::string tempName = ".";
    tempName.append(target.stem().string()).append(".tmp").append(std::to_string(::getpid()));
    tempName.append(target.extension().string());
    const fs::path temp = dir / tempName;
    auto out = OIIO::ImageOutput::create(temp.string());
    if (!out) return Status::error(StatusCode::kIoError, path + ": no image writer for this extension");
    bool ok = out->open(temp.string(), spec);
    ok = ok && out->write_image(format, data, OIIO::AutoStride, yStride);
    ok = out->close() && ok;
    if (!ok) {
        const std::string err = out->geterror();
        fs::remove(temp, ec);
        return Status::error(StatusCode::kIoError, path + ": " + (err.empty() ? "write failed" : err));
    }
    fs::rename(temp, target, ec);
    if (ec) {
        fs::remove(temp, ec);
        return Status::error(StatusCode::kIoError, path + ": cannot rename the finished file into place");
    }
    return Status::success();
}

}  // namespace

Status writeRgba8(const std::string& path, int width, int height, const uint32_t* pixels, int stride, bool opaque) {
    const std::string ext = extensionOf(path);
    if (ext == ".exr") {
        // EXR holds linear float: decode the sRGB codes (alpha is already linear).
        std::vector<float> linear(size_t(width) * size_t(height) * 4);
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) {
                const uint32_t p = pixels[size_t(y) * size_t(stride) + size_t(x)];
                float* o = &linear[(size_t(y) * size_t(width) + size_t(x)) * 4];
                for (int c = 0; c < 3; ++c) {
                    o[c] = srgbToLinear(float((p >> (8 * c)) & 0xFF) / 255.0f);
                }
                o[3] = float(p >> 24) / 255.0f;
            }
        return writeFloat(path, width, height, 4, linear.data());
    }
    const bool dropAlpha = ext == ".jpg" || ext == ".jpeg" || opaque;
    const int channels = dropAlpha ? 3 : 4;
    std::vector<uint8_t> packed;
    const void* data = pixels;
    OIIO::stride_t yStride = OIIO::stride_t(stride) * 4;
    if (dropAlpha) {
        packed.resize(size_t(width) * height * 3);
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x)
                for (int c = 0; c < 3; ++c)
                    packed[(size_t(y) * width + x) * 3 + c] = uint8_t(pixels[size_t(y) * stride + x] >> (8 * c));
        data = packed.data();
        yStride = OIIO::stride_t(width) * 3;
    }
    OIIO::ImageSpec spec(width, height, channels, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:ColorSpace", "sRGB");
    // Batches of small renders were bound by the PNG encoder at zlib's default
    // level and adaptive filtering; these cost 3% in size (docs/performance.md).
    spec.attribute("png:compressionLevel", 1);
    spec.attribute("png:filter", 8);  // PNG_FILTER_NONE
    return writeAtomically(path, spec, OIIO::TypeDesc::UINT8, data, yStride);
}

Status writeFloat(const std::string& path, int width, int height, int channels, const float* pixels) {
    const std::string ext = extensionOf(path);
    const bool isFloatFormat = ext == ".exr" || ext == ".tif" || ext == ".tiff";
    OIIO::ImageSpec spec(width, height, channels, isFloatFormat ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:ColorSpace", "Linear");
    return writeAtomically(path, spec, OIIO::TypeDesc::FLOAT, pixels, OIIO::stride_t(width) * channels * 4);
}

Status writeUint32(const std::string& path, int width, int height, const uint32_t* pixels) {
    const std::string ext = extensionOf(path);
    if (ext != ".exr" && ext != ".tif" && ext != ".tiff")
        return Status::error(StatusCode::kInvalidArgument, path + ": 32-bit ids need .exr or .tif");
    OIIO::ImageSpec spec(width, height, 1, OIIO::TypeDesc::UINT32);
    return writeAtomically(path, spec, OIIO::TypeDesc::UINT32, pixels, OIIO::stride_t(width) * 4);
}

}  // namespace obscura
