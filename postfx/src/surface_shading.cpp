#include <algorithm>

#include "core/parallel.h"
#include "obscura/color.h"
#include "obscura/composite.h"
#include "srgb_encode.h"

namespace obscura {
namespace {

constexpr int kRowsPerTask = 32;

}  // namespace

void applySurfaceShading(const GBufferConstView& g, const SurfaceShading* surfaces, uint32_t numSurfaces, uint32_t* out, int outStride,
                         Scheduler& scheduler) {
    if (numSurfaces == 0) return;
    const float* decode = srgbDecodeTable();
    const detail::SrgbEncoder& encode = detail::srgbEncoder();
    const uint32_t tasks = uint32_t((g.height + kRowsPerTask - 1) / kRowsPerTask);
    detail::parallelForRethrow(scheduler, tasks, [&](uint32_t task) {
        const int y0 = int(task) * kRowsPerTask, y1 = std::min(g.height, y0 + kRowsPerTask);
        const SurfaceShading* end = surfaces + numSurfaces;
        const SurfaceShading* last = surfaces;  // the surface of the previous pixel: runs of one are the rule
        for (int y = y0; y < y1; ++y) {
            const uint32_t* prims = g.primId + size_t(y) * size_t(g.stride);
            const uint32_t* albedo = g.albedo + size_t(y) * size_t(g.stride);
            uint32_t* row = out + size_t(y) * size_t(outStride);
            for (int x = 0; x < g.width; ++x) {
                const uint32_t p = prims[x];
                if (p == kNoPrimitive) continue;
                if (!(p >= last->firstPrim && p < last->endPrim)) {
                    const SurfaceShading* s = std::upper_bound(surfaces, end, p, [](uint32_t v, const SurfaceShading& r) { return v < r.firstPrim; });
                    if (s == surfaces || p >= (s - 1)->endPrim) continue;
                    last = s - 1;
                }
                if (last->unlit) {
                    row[x] = (albedo[x] & 0x00FFFFFFu) | 0xFF000000u;
                    continue;
                }
                const uint32_t texel = last->emissiveTextured && g.emissive ? g.emissive[size_t(y) * size_t(g.stride) + size_t(x)] : 0xFFFFFFFFu;
                uint32_t c = 0xFF000000u;
                for (int k = 0; k < 3; ++k) {
                    const float emission = last->emissive[k] * decode[(texel >> (8 * k)) & 0xFFu];
                    c |= encode(decode[(row[x] >> (8 * k)) & 0xFFu] + emission) << (8 * k);
                }
                row[x] = c;
            }
        }
    });
}

void blendLayer(const GBufferConstView& layer, const uint32_t* layerColour, const float* opaqueDepth, uint32_t* image, int imageStride,
                Scheduler& scheduler, uint32_t* layerCoverage) {
    const float* decode = srgbDecodeTable();
    const detail::SrgbEncoder& encode = detail::srgbEncoder();
    // A layer pixel in front of the opaque surface there (or of the background).
    auto visible = [&](size_t i) {
        const float depth = layer.depth[i], behind = opaqueDepth[i];
        return depth > 0.0f && (!(behind > 0.0f) || depth < behind);
    };
    auto visibleNear = [&](int x, int y) {
        for (int ny = std::max(0, y - 1); ny <= std::min(layer.height - 1, y + 1); ++ny)
            for (int nx = std::max(0, x - 1); nx <= std::min(layer.width - 1, x + 1); ++nx)
                if (visible(size_t(ny) * size_t(layer.stride) + size_t(nx))) return true;
        return false;
    };
    const uint32_t tasks = uint32_t((layer.height + kRowsPerTask - 1) / kRowsPerTask);
    detail::parallelForRethrow(scheduler, tasks, [&](uint32_t task) {
        const int y0 = int(task) * kRowsPerTask, y1 = std::min(layer.height, y0 + kRowsPerTask);
        for (int y = y0; y < y1; ++y) {
            const size_t row = size_t(y) * size_t(layer.stride);
            uint32_t* out = image + size_t(y) * size_t(imageStride);
            for (int x = 0; x < layer.width; ++x) {
                if (layerCoverage && layerCoverage[row + size_t(x)] && !visibleNear(x, y)) layerCoverage[row + size_t(x)] = 0;
                if (!visible(row + size_t(x))) continue;
                const float a = float(layer.albedo[row + size_t(x)] >> 24) * (1.0f / 255.0f);
                const uint32_t front = layerColour[row + size_t(x)], back = out[x];
                uint32_t c = 0xFF000000u;
                for (int k = 0; k < 3; ++k) {
                    const float f = decode[(front >> (8 * k)) & 0xFFu], b = decode[(back >> (8 * k)) & 0xFFu];
                    c |= encode(f * a + b * (1.0f - a)) << (8 * k);
                }
                out[x] = c;
            }
        }
    });
}

}  // namespace obscura
