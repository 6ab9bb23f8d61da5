#include "obscura/image_compare.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include "obscura/image_io.h"

namespace obscura {

namespace fs = std::filesystem;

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

Status diffImages(const std::string& a, const std::string& b, const std::string& heatmapPath, ImageDiff* out) {
    OIIO::ImageBuf A(a), B(b);
    if (!A.read(0, 0, true, OIIO::TypeDesc::FLOAT)) return Status::error(StatusCode::kBadInput, a + ": " + A.geterror());
    if (!B.read(0, 0, true, OIIO::TypeDesc::FLOAT)) return Status::error(StatusCode::kBadInput, b + ": " + B.geterror());
    // An RGB image against an RGBA one: the RGB one is opaque (rendered images
    // are written without their alpha of 1).
    auto withAlpha = [](OIIO::ImageBuf& img) {
        const int order[4] = {0, 1, 2, -1};
        const float fill[4] = {0.0f, 0.0f, 0.0f, 1.0f};
        img = OIIO::ImageBufAlgo::channels(img, 4, order, fill);
    };
    if (A.spec().nchannels == 3 && B.spec().nchannels == 4) withAlpha(A);
    if (A.spec().nchannels == 4 && B.spec().nchannels == 3) withAlpha(B);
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
    out->differingPixels = uint64_t(r.nfail);  // with both thresholds 0, a differing pixel is in nwarn too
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

Status readChannel0(const std::string& path, std::vector<float>* out, int* width, int* height) {
    OIIO::ImageBuf buf(path);
    if (!buf.read(0, 0, true, OIIO::TypeDesc::FLOAT)) return Status::error(StatusCode::kBadInput, path + ": " + buf.geterror());
    const OIIO::ImageSpec& s = buf.spec();
    *width = s.width;
    *height = s.height;
    out->resize(size_t(s.width) * size_t(s.height));
    buf.get_pixels(OIIO::ROI(0, s.width, 0, s.height, 0, 1, 0, 1), OIIO::TypeDesc::FLOAT, out->data());
    return Status::success();
}

}  // namespace obscura
