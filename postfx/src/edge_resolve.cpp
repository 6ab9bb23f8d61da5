#include <algorithm>
#include <cstring>

#include "core/parallel.h"
#include "obscura/antialias.h"
#include "obscura/color.h"
#include "obscura/edge_coverage.h"
#include "srgb_encode.h"

namespace obscura {
namespace {

constexpr int kRowsPerBand = 32;

uint32_t blendPixel(const uint32_t* image, size_t stride, int x, int y, int width, int height, uint32_t word, const float* decode,
                    const detail::SrgbEncoder& encode) {
    const uint32_t self = image[size_t(y) * stride + size_t(x)];
    uint32_t colours[kCoverageEntries];
    int weights[kCoverageEntries];
    int selfWeight = kCoverageSamples;
    for (int k = 0; k < kCoverageEntries; ++k) {
        const int d = coverageDir(word, k), n = coverageSamples(word, k);
        // Coverage names only neighbours inside the image; a stray word is the pixel's own colour.
        const int nx = std::clamp(x + kCoverageDx[d & 7], 0, width - 1), ny = std::clamp(y + kCoverageDy[d & 7], 0, height - 1);
        colours[k] = image[size_t(ny) * stride + size_t(nx)];
        weights[k] = std::min(n, selfWeight);
        selfWeight -= weights[k];
    }
    uint32_t out = 0;
    for (int c = 0; c < 3; ++c) {
        float sum = float(selfWeight) * decode[(self >> (8 * c)) & 0xFFu];
        for (int k = 0; k < kCoverageEntries; ++k) sum += float(weights[k]) * decode[(colours[k] >> (8 * c)) & 0xFFu];
        out |= encode(sum * (1.0f / float(kCoverageSamples))) << (8 * c);
    }
    int alpha = selfWeight * int(self >> 24);
    for (int k = 0; k < kCoverageEntries; ++k) alpha += weights[k] * int(colours[k] >> 24);
    return out | (uint32_t((alpha + kCoverageSamples / 2) / kCoverageSamples) << 24);
}

}  // namespace

uint64_t EdgeResolver::resolve(const uint32_t* coverage, int coverageStride, int width, int height, uint32_t* image, int imageStride,
                               Scheduler& scheduler) {
    const uint32_t bands = uint32_t((height + kRowsPerBand - 1) / kRowsPerBand);
    if (mBands.size() < bands) mBands.resize(bands);
    const size_t coverageRow = size_t(coverageStride), imageRow = size_t(imageStride);
    const float* decode = srgbDecodeTable();
    const detail::SrgbEncoder& encode = detail::srgbEncoder();
    // Two passes: the blends read the image as composited, then they are written.
    // The first grows its band's lists, which may throw: rethrown here.
    detail::parallelForRethrow(scheduler, bands, [&](uint32_t band) {
        Band& b = mBands[band];
        b.index.clear();
        b.colour.clear();
        const int y0 = int(band) * kRowsPerBand, y1 = std::min(height, y0 + kRowsPerBand);
        for (int y = y0; y < y1; ++y) {
            const uint32_t* row = coverage + size_t(y) * coverageRow;
            for (int x = 0; x < width; ++x) {
                // Edge pixels are a few percent: skip four clear words at a time.
                if ((x & 3) == 0 && x + 4 <= width) {
                    uint64_t four[2];
                    std::memcpy(four, row + x, sizeof(four));
                    if ((four[0] | four[1]) == 0) {
                        x += 3;
                        continue;
                    }
                }
                if (!row[x]) continue;
                b.index.push_back(size_t(y) * imageRow + size_t(x));
                b.colour.push_back(blendPixel(image, imageRow, x, y, width, height, row[x], decode, encode));
            }
        }
    });
    detail::parallelForRethrow(scheduler, bands, [&](uint32_t band) {
        const Band& b = mBands[band];
        for (size_t i = 0; i < b.index.size(); ++i) image[b.index[i]] = b.colour[i];
    });
    uint64_t changed = 0;
    for (uint32_t i = 0; i < bands; ++i) changed += mBands[i].index.size();
    return changed;
}

}  // namespace obscura
