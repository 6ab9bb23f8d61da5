#include "obscura/image_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include <openssl/evp.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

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

Status writeRgba8(const std::string& path, int width, int height, const uint32_t* pixels, int stride) {
    const std::string ext = extensionOf(path);
    if (ext == ".exr") {
        // EXR holds linear float: decode the sRGB codes (alpha is already linear).
        std::vector<float> linear(size_t(width) * size_t(height) * 4);
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) {
                const uint32_t p = pixels[size_t(y) * size_t(stride) + size_t(x)];
                float* o = &linear[(size_t(y) * size_t(width) + size_t(x)) * 4];
                for (int c = 0; c < 3; ++c) {
                    const float e = float((p >> (8 * c)) & 0xFF) / 255.0f;
                    o[c] = e <= 0.04045f ? e / 12.92f : std::pow((e + 0.055f) / 1.055f, 2.4f);
                }
                o[3] = float(p >> 24) / 255.0f;
            }
        return writeFloat(path, width, height, 4, linear.data());
    }
    const bool dropAlpha = ext == ".jpg" || ext == ".jpeg";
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
    return writeAtomically(path, spec, OIIO::TypeDesc::UINT8, data, yStride);
}

Status writeFloat(const std::string& path, int width, int height, int channels, const float* pixels) {
    const std::string ext = extensionOf(path);
    const bool isFloatFormat = ext == ".exr" || ext == ".tif" || ext == ".tiff";
    OIIO::ImageSpec spec(width, height, channels, isFloatFormat ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:ColorSpace", "Linear");
    return writeAtomically(path, spec, OIIO::TypeDesc::FLOAT, pixels, OIIO::stride_t(width) * channels * 4);
}

Status writeContactSheet(const std::string& path, const std::vector<SheetImage>& images, int columns) {
    if (images.empty() || columns < 1) return Status::error(StatusCode::kInvalidArgument, path + ": no images");
    int tileW = 0, tileH = 0;
    for (const SheetImage& im : images) {
        tileW = std::max(tileW, im.width);
        tileH = std::max(tileH, im.height);
    }
    const int labelH = 28, pad = 8;
    const int rows = (int(images.size()) + columns - 1) / columns;
    const int sheetW = columns * (tileW + pad) + pad, sheetH = rows * (tileH + labelH + pad) + pad;
    OIIO::ImageBuf sheet(OIIO::ImageSpec(sheetW, sheetH, 4, OIIO::TypeDesc::UINT8));
    const float background[4] = {0.12f, 0.12f, 0.13f, 1.0f};
    OIIO::ImageBufAlgo::fill(sheet, background);
    const char* font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
    std::error_code ec;
    const bool haveFont = fs::exists(font, ec);
    const float white[4] = {1, 1, 1, 1};
    for (size_t i = 0; i < images.size(); ++i) {
        const SheetImage& im = images[i];
        const int x = pad + int(i % size_t(columns)) * (tileW + pad);
        const int y = pad + int(i / size_t(columns)) * (tileH + labelH + pad);
        OIIO::ImageBuf tile(OIIO::ImageSpec(im.width, im.height, 4, OIIO::TypeDesc::UINT8), const_cast<uint32_t*>(im.pixels));
        OIIO::ImageBufAlgo::paste(sheet, x, y, 0, 0, tile);
        if (haveFont) OIIO::ImageBufAlgo::render_text(sheet, x, y + im.height + 20, im.label, 16, font, white);
    }
    std::vector<uint32_t> pixels(size_t(sheetW) * size_t(sheetH));
    sheet.get_pixels(OIIO::ROI(0, sheetW, 0, sheetH, 0, 1, 0, 4), OIIO::TypeDesc::UINT8, pixels.data());
    return writeRgba8(path, sheetW, sheetH, pixels.data(), sheetW);
}

std::string pixelHash(int width, int height, const std::string& format, const void* data, size_t rowBytes,
                      size_t strideBytes) {
    EVP_MD_CTX* ctx = EVP_MD_CTX_new();
    EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr);
    const std::string header = std::to_string(width) + "x" + std::to_string(height) + " " + format + "\n";
    EVP_DigestUpdate(ctx, header.data(), header.size());
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (int y = 0; y < height; ++y) EVP_DigestUpdate(ctx, bytes + size_t(y) * strideBytes, rowBytes);
    unsigned char digest[EVP_MAX_MD_SIZE];
    unsigned int len = 0;
    EVP_DigestFinal_ex(ctx, digest, &len);
    EVP_MD_CTX_free(ctx);
    static const char* hex = "0123456789abcdef";
    std::string out;
    for (unsigned int i = 0; i < len; ++i) {
        out += hex[digest[i] >> 4];
        out += hex[digest[i] & 15];
    }
    return out;
}

Status diffImages(const std::string& a, const std::string& b, const std::string& heatmapPath, ImageDiff* out) {
    OIIO::ImageBuf A(a), B(b);
    if (!A.read(0, 0, true, OIIO::TypeDesc::FLOAT)) return Status::error(StatusCode::kBadInput, a + ": " + A.geterror());
    if (!B.read(0, 0, true, OIIO::TypeDesc::FLOAT)) return Status::error(StatusCode::kBadInput, b + ": " + B.geterror());
    const OIIO::ImageSpec &sa = A.spec(), &sb = B.spec();
    if (sa.width != sb.width || sa.height != sb.height || sa.nchannels != sb.nchannels)
        return Status::error(StatusCode::kBadInput, a + " is " + std::to_string(sa.width) + "x" + std::to_string(sa.height) + "x" +
                                                        std::to_string(sa.nchannels) + ", " + b + " is " +
                                                        std::to_string(sb.width) + "x" + std::to_string(sb.height) + "x" +
                                                        std::to_string(sb.nchannels));
    const auto r = OIIO::ImageBufAlgo::compare(A, B, 0.0f, 0.0f);
    out->width = sa.width;
    out->height = sa.height;
    out->channels = sa.nchannels;
    out->maxError = r.maxerror;
    out->meanError = r.meanerror;
    out->psnr = r.PSNR;
    out->differingPixels = uint64_t(r.nfail + r.nwarn);
    if (!heatmapPath.empty()) {
        OIIO::ImageBuf diff = OIIO::ImageBufAlgo::absdiff(A, B);
        OIIO::ImageBuf worst = OIIO::ImageBufAlgo::maxchan(diff);
        const float scale = r.maxerror > 0 ? float(1.0 / r.maxerror) : 0.0f;
        worst = OIIO::ImageBufAlgo::mul(worst, scale);
        OIIO::ImageBuf heat = OIIO::ImageBufAlgo::color_map(worst, 0, "inferno");
        std::vector<float> rgb(size_t(sa.width) * size_t(sa.height) * 3);
        heat.get_pixels(OIIO::ROI(0, sa.width, 0, sa.height, 0, 1, 0, 3), OIIO::TypeDesc::FLOAT, rgb.data());
        std::vector<uint32_t> rgba(size_t(sa.width) * size_t(sa.height));
        for (size_t i = 0; i < rgba.size(); ++i) {
            uint32_t p = 0xFF000000u;
            for (int c = 0; c < 3; ++c) p |= uint32_t(std::lround(std::clamp(rgb[3 * i + size_t(c)], 0.0f, 1.0f) * 255.0f)) << (8 * c);
            rgba[i] = p;
        }
        if (Status s = writeRgba8(heatmapPath, sa.width, sa.height, rgba.data(), sa.width); !s.ok()) return s;
    }
    return Status::success();
}

}  // namespace obscura
