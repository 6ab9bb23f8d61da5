// Tile rasterization kernels: written once, compiled for every Highway target.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "tile_kernel.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>

#include "tile_kernel.h"

HWY_BEFORE_NAMESPACE();
namespace obscura::detail {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Eight-lane rows: one 8x8 block row per vector on AVX2/AVX-512, two vectors
// on 128-bit targets. A tile row is 64 floats, so rows of a block are strided.
using DI = hn::CappedTag<int32_t, 8>;
using DF = hn::CappedTag<float, 8>;
using DU = hn::CappedTag<uint32_t, 8>;

struct EdgeRows {
    int32_t rowStart[3];  // edge value at (window x, current row)
    int32_t stepY[3];
    int numEdges;         // edges that cross the window; accepted edges are dropped
    int edgeIndex[3];
};

// Depth test + write of one window of 8 x rows pixels at tile-local (lx, ly).
// kTestEdges = false: the window is inside the triangle (trivially accepted block).
template <bool kTestEdges>
HWY_INLINE void shadeWindow(const SetupTri& t, uint32_t id, int tileX, int tileY, int lx, int ly, int rows,
                            EdgeRows edges, TileBuffer tile) {
    const DI di;
    const DF df;
    const DU du;
    constexpr size_t kMaxLanes = 8;
    const size_t N = hn::Lanes(di);
    const auto zeroI = hn::Zero(di);
    const auto idV = hn::Set(du, id);
    const auto aV = hn::Set(df, t.invW.a), bV = hn::Set(df, t.invW.b), cV = hn::Set(df, t.invW.c);
    const auto halfV = hn::Set(df, 0.5f);
    const auto x0V = hn::Set(df, t.x0);
    const auto iotaI = hn::Iota(di, 0);

    for (int r = 0; r < rows; ++r) {
        const int py = tileY + ly + r;
        const float dy = (float(py) + 0.5f) - t.y0;
        const auto bdy = hn::Mul(bV, hn::Set(df, dy));
        const size_t rowOffset = size_t(ly + r) * kTile + size_t(lx);
        for (size_t c = 0; c < kMaxLanes; c += N) {
            const auto px = hn::Add(hn::Set(di, tileX + lx + int32_t(c)), iotaI);
            const auto dx = hn::Sub(hn::Add(hn::ConvertTo(df, px), halfV), x0V);
            const auto z = hn::Add(hn::Add(cV, hn::Mul(aV, dx)), bdy);
            float* depthPtr = tile.invW + rowOffset + c;
            uint32_t* idPtr = tile.ids + rowOffset + c;
            const auto oldZ = hn::LoadU(df, depthPtr);
            auto pass = z > oldZ;
            if constexpr (kTestEdges) {
                auto any = zeroI;
                for (int k = 0; k < edges.numEdges; ++k) {
                    const int e = edges.edgeIndex[k];
                    const auto ev = hn::Add(hn::Set(di, edges.rowStart[k] + t.edgeA[e] * int32_t(c)),
                                            hn::Mul(hn::Set(di, t.edgeA[e]), iotaI));
                    any = hn::Or(any, ev);
                }
                const auto inside = hn::Not(any < zeroI);
                pass = hn::And(pass, hn::RebindMask(df, inside));
            }
            if (hn::AllFalse(df, pass)) continue;
            hn::StoreU(hn::IfThenElse(pass, z, oldZ), df, depthPtr);
            const auto oldId = hn::LoadU(du, idPtr);
            hn::StoreU(hn::IfThenElse(hn::RebindMask(du, pass), idV, oldId), du, idPtr);
        }
        if constexpr (kTestEdges) {
            for (int k = 0; k < edges.numEdges; ++k) edges.rowStart[k] += edges.stepY[k];
        }
    }
}

// Edge values are int64 at the window origin; for edges crossing the window
// they are < 2^29 in magnitude (fixed_point.h), so the narrowing is exact.
inline void prepareEdges(const SetupTri& t, const int64_t* originValue, const bool* test, EdgeRows* out) {
    out->numEdges = 0;
    for (int e = 0; e < 3; ++e) {
        if (!test[e]) continue;
        const int k = out->numEdges++;
        out->edgeIndex[k] = e;
        out->rowStart[k] = int32_t(originValue[e]);
        out->stepY[k] = t.edgeB[e];
    }
}

void RasterTris(const SetupTri* tris, const uint32_t* list, uint32_t count, uint32_t idBase, int tileX,
                int tileY, TileBuffer tile) {
    for (uint32_t i = 0; i < count; ++i) {
        const SetupTri& t = tris[list[i]];
        const uint32_t id = idBase | list[i];
        const int x0 = std::max(t.minX, tileX), x1 = std::min(t.maxX, tileX + kTile - 1);
        const int y0 = std::max(t.minY, tileY), y1 = std::min(t.maxY, tileY + kTile - 1);
        if (x0 > x1 || y0 > y1) continue;

        if (t.small && x1 - x0 < kBlock) {
            // Small-triangle path: one 8-wide window over the bounding box, no
            // block classification. The window is kept inside the tile row.
            const int wx = std::min(x0, tileX + kTile - kBlock);
            int64_t v[3];
            const bool all[3] = {true, true, true};
            for (int e = 0; e < 3; ++e) v[e] = t.edgeQ[e] + int64_t(t.edgeA[e]) * wx + int64_t(t.edgeB[e]) * y0;
            EdgeRows edges;
            prepareEdges(t, v, all, &edges);
            shadeWindow<true>(t, id, tileX, tileY, wx - tileX, y0 - tileY, y1 - y0 + 1, edges, tile);
            continue;
        }

        // Hierarchical descent: classify each 8x8 block of the bounding box.
        int64_t tileValue[3];
        for (int e = 0; e < 3; ++e)
            tileValue[e] = t.edgeQ[e] + int64_t(t.edgeA[e]) * tileX + int64_t(t.edgeB[e]) * tileY;
        const int bx0 = (x0 - tileX) / kBlock, bx1 = (x1 - tileX) / kBlock;
        const int by0 = (y0 - tileY) / kBlock, by1 = (y1 - tileY) / kBlock;
        for (int by = by0; by <= by1; ++by) {
            const int rowFirst = std::max(by * kBlock, y0 - tileY);
            const int rowLast = std::min(by * kBlock + kBlock - 1, y1 - tileY);
            for (int bx = bx0; bx <= bx1; ++bx) {
                int64_t v[3];
                bool crosses[3];
                bool rejected = false, partial = false;
                for (int e = 0; e < 3; ++e) {
                    const int64_t A = t.edgeA[e], B = t.edgeB[e];
                    v[e] = tileValue[e] + A * (bx * kBlock) + B * rowFirst;
                    const int64_t span = kBlock - 1;
                    const int64_t rowsSpan = rowLast - rowFirst;
                    const int64_t lo = v[e] + std::min<int64_t>(A, 0) * span + std::min<int64_t>(B, 0) * rowsSpan;
                    const int64_t hi = v[e] + std::max<int64_t>(A, 0) * span + std::max<int64_t>(B, 0) * rowsSpan;
                    if (hi < 0) rejected = true;
                    crosses[e] = lo < 0;
                    partial = partial || crosses[e];
                }
                if (rejected) continue;
                EdgeRows edges;
                const int lx = bx * kBlock, rows = rowLast - rowFirst + 1;
                if (partial) {
                    prepareEdges(t, v, crosses, &edges);
                    shadeWindow<true>(t, id, tileX, tileY, lx, rowFirst, rows, edges, tile);
                } else {
                    edges.numEdges = 0;
                    shadeWindow<false>(t, id, tileX, tileY, lx, rowFirst, rows, edges, tile);
                }
            }
        }
    }
}

}  // namespace HWY_NAMESPACE
}  // namespace obscura::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "dispatch.h"

namespace obscura::detail {
HWY_EXPORT(RasterTris);

RasterTrisFn rasterTrisKernel(SimdTarget target) { return pickKernel(HWY_DISPATCH_TABLE(RasterTris), target); }

}  // namespace obscura::detail
#endif
