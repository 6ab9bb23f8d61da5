// The edge test of edge_coverage.h, written once with Highway: the same
// operations in the same order as isEdgePixel, so every target finds the same
// pixels. Runs over every pixel of a frame with anti-aliasing on; only the few
// it finds go on to the coverage samples.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "edge_kernel.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "edge_coverage.h"

#ifndef OBSCURA_EDGE_KERNEL_SHARED
#define OBSCURA_EDGE_KERNEL_SHARED
namespace obscura::detail {
namespace {

bool depthEdge(float a, float p, float b) {
    const bool ca = a > 0.0f, cp = p > 0.0f, cb = b > 0.0f;
    if (ca != cp || cb != cp) return true;
    if (!cp) return false;
    // 1/a + 1/b - 2/p against kEdgeDepthCurvature / p, both sides times a b p > 0.
    const float n = a * b;
    const float m = p * (a + b);
    return std::fabs(m - (n + n)) > kEdgeDepthCurvature * n;
}

bool normalStep(uint32_t p, uint32_t q) {
    auto lo = [](uint32_t v) { return int(int16_t(uint16_t(v & 0xFFFFu))); };
    auto hi = [](uint32_t v) { return int(int16_t(uint16_t(v >> 16))); };
    return std::abs(lo(p) - lo(q)) > kEdgeNormalStep || std::abs(hi(p) - hi(q)) > kEdgeNormalStep;
}

}  // namespace

bool isEdgePixel(const float* up, const float* row, const float* down, const uint32_t* nUp, const uint32_t* nRow,
                 const uint32_t* nDown, int x, int width) {
    const int l = x > 0 ? x - 1 : x, r = x + 1 < width ? x + 1 : x;
    return depthEdge(row[l], row[x], row[r]) || depthEdge(up[x], row[x], down[x]) || normalStep(nRow[x], nRow[l]) ||
           normalStep(nRow[x], nRow[r]) || normalStep(nRow[x], nUp[x]) || normalStep(nRow[x], nDown[x]);
}

}  // namespace obscura::detail
#endif

HWY_BEFORE_NAMESPACE();
namespace obscura::detail {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

uint32_t EdgePixels(const float* up, const float* row, const float* down, const uint32_t* nUp, const uint32_t* nRow,
                    const uint32_t* nDown, int x0, int x1, int width, uint32_t* xs) {
    const hn::ScalableTag<float> df;
    const hn::RebindToSigned<decltype(df)> di;
    const hn::RebindToUnsigned<decltype(df)> du;
    const int N = int(hn::Lanes(df));
    const auto zero = hn::Zero(df), curvature = hn::Set(df, kEdgeDepthCurvature);
    const auto step = hn::Set(di, kEdgeNormalStep);
    auto depthEdges = [&](hn::Vec<decltype(df)> a, hn::Vec<decltype(df)> p, hn::Vec<decltype(df)> b) {
        const auto ca = hn::Gt(a, zero), cp = hn::Gt(p, zero), cb = hn::Gt(b, zero);
        const auto n = hn::Mul(a, b);
        const auto m = hn::Mul(p, hn::Add(a, b));
        const auto bent = hn::And(cp, hn::Gt(hn::Abs(hn::Sub(m, hn::Add(n, n))), hn::Mul(curvature, n)));
        return hn::Or(hn::Or(hn::Xor(ca, cp), hn::Xor(cb, cp)), bent);
    };
    auto lo = [&](hn::Vec<decltype(di)> v) { return hn::ShiftRight<16>(hn::ShiftLeft<16>(v)); };
    auto hi = [&](hn::Vec<decltype(di)> v) { return hn::ShiftRight<16>(v); };
    auto normalSteps = [&](hn::Vec<decltype(di)> pLo, hn::Vec<decltype(di)> pHi, const uint32_t* q) {
        const auto v = hn::BitCast(di, hn::LoadU(du, q));
        return hn::Or(hn::Gt(hn::Abs(hn::Sub(pLo, lo(v))), step), hn::Gt(hn::Abs(hn::Sub(pHi, hi(v))), step));
    };
    uint32_t count = 0;
    int x = x0;
    auto scalarUpTo = [&](int end) {
        for (; x < end; ++x)
            if (isEdgePixel(up, row, down, nUp, nRow, nDown, x, width)) xs[count++] = uint32_t(x);
    };
    // Vectors need both horizontal neighbours inside the row.
    scalarUpTo(std::min(x1, std::max(x0, 1)));
    const auto iota = hn::Iota(du, 0);
    for (; x + N <= std::min(x1, width - 1); x += N) {
        const auto p = hn::LoadU(df, row + x);
        auto edge = hn::Or(depthEdges(hn::LoadU(df, row + x - 1), p, hn::LoadU(df, row + x + 1)),
                           depthEdges(hn::LoadU(df, up + x), p, hn::LoadU(df, down + x)));
        const auto n = hn::BitCast(di, hn::LoadU(du, nRow + x));
        const auto nLo = lo(n), nHi = hi(n);
        const auto steps = hn::Or(hn::Or(normalSteps(nLo, nHi, nRow + x - 1), normalSteps(nLo, nHi, nRow + x + 1)),
                                  hn::Or(normalSteps(nLo, nHi, nUp + x), normalSteps(nLo, nHi, nDown + x)));
        const auto mask = hn::Or(hn::RebindMask(du, edge), hn::RebindMask(du, steps));
        if (hn::AllFalse(du, mask)) continue;
        count += uint32_t(hn::CompressBlendedStore(hn::Add(iota, hn::Set(du, uint32_t(x))), mask, du, xs + count));
    }
    scalarUpTo(x1);
    return count;
}

}  // namespace HWY_NAMESPACE
}  // namespace obscura::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "core/simd_dispatch.h"

namespace obscura::detail {
HWY_EXPORT(EdgePixels);

EdgePixelsFn edgePixelsKernel(SimdTarget target) { return pickKernel(HWY_DISPATCH_TABLE(EdgePixels), target); }

}  // namespace obscura::detail
#endif
