// The edge test and the coverage samples of edge_coverage.h, written once with
// Highway: the same operations in the same order on every target (the edge
// test as isEdgePixel), so every target finds the same pixels and samples.
// The edge test runs over every pixel of a frame with anti-aliasing on; only
// the few it finds go on to the coverage samples.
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

bool depthEdge(float a, float p, float b, bool affine) {
    const bool ca = a > 0.0f, cp = p > 0.0f, cb = b > 0.0f;
    if (ca != cp || cb != cp) return true;
    if (!cp) return false;
    // Orthographic: a + b - 2p against kEdgeDepthCurvature p.
    if (affine) return std::fabs((a + b) - (p + p)) > kEdgeDepthCurvature * p;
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
                 const uint32_t* nDown, int x, int width, bool affineDepth) {
    const int l = x > 0 ? x - 1 : x, r = x + 1 < width ? x + 1 : x;
    return depthEdge(row[l], row[x], row[r], affineDepth) || depthEdge(up[x], row[x], down[x], affineDepth) || normalStep(nRow[x], nRow[l]) ||
           normalStep(nRow[x], nRow[r]) || normalStep(nRow[x], nUp[x]) || normalStep(nRow[x], nDown[x]);
}

}  // namespace obscura::detail
#endif

HWY_BEFORE_NAMESPACE();
namespace obscura::detail {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

uint32_t EdgePixels(const float* up, const float* row, const float* down, const uint32_t* nUp, const uint32_t* nRow,
                    const uint32_t* nDown, int x0, int x1, int width, bool affineDepth, uint32_t* xs) {
    const hn::ScalableTag<float> df;
    const hn::RebindToSigned<decltype(df)> di;
    const hn::RebindToUnsigned<decltype(df)> du;
    const int N = int(hn::Lanes(df));
    const auto zero = hn::Zero(df), curvature = hn::Set(df, kEdgeDepthCurvature);
    const auto step = hn::Set(di, kEdgeNormalStep);
    auto depthEdges = [&](hn::Vec<decltype(df)> a, hn::Vec<decltype(df)> p, hn::Vec<decltype(df)> b) {
        const auto ca = hn::Gt(a, zero), cp = hn::Gt(p, zero), cb = hn::Gt(b, zero);
        const auto n = affineDepth ? p : hn::Mul(a, b);
        const auto m = affineDepth ? hn::Add(a, b) : hn::Mul(p, hn::Add(a, b));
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
            if (isEdgePixel(up, row, down, nUp, nRow, nDown, x, width, affineDepth)) xs[count++] = uint32_t(x);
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

// Sample s's offset from the pixel's first sample, 1/256 pixel.
constexpr double kSampleStepX[16] = {0, 64, 128, 192, 0, 64, 128, 192, 0, 64, 128, 192, 0, 64, 128, 192};
constexpr double kSampleStepY[16] = {0, 0, 0, 0, 64, 64, 64, 64, 128, 128, 128, 128, 192, 192, 192, 192};

bool SamplePixel(const SampleTriangle& t, int px, int py, bool testOnly, float* depth, uint32_t* prim) {
    // The edge values in double: integers below 2^50, so exact.
    const hn::CappedTag<double, 8> dd;
    const hn::CappedTag<float, 16> df;
    const hn::RebindToUnsigned<decltype(df)> du;
    constexpr int64_t kFirst = kSubpixelScale / 8;
    const int64_t x = int64_t(px) * kSubpixelScale + kFirst, y = int64_t(py) * kSubpixelScale + kFirst;
    const auto zero = hn::Zero(dd);
    hn::Vec<decltype(dd)> base[3];
    for (int k = 0; k < 3; ++k) base[k] = hn::Set(dd, double(t.A[k] * x + t.B[k] * y + t.C[k]));
    const hn::Vec<decltype(dd)> A[3] = {hn::Set(dd, double(t.A[0])), hn::Set(dd, double(t.A[1])), hn::Set(dd, double(t.A[2]))};
    const hn::Vec<decltype(dd)> B[3] = {hn::Set(dd, double(t.B[0])), hn::Set(dd, double(t.B[1])), hn::Set(dd, double(t.B[2]))};
    uint32_t inside = 0;
    for (size_t s = 0; s < 16; s += hn::Lanes(dd)) {
        const auto ox = hn::LoadU(dd, kSampleStepX + s), oy = hn::LoadU(dd, kSampleStepY + s);
        auto edge = [&](int k) { return hn::Ge(hn::Add(hn::Add(base[k], hn::Mul(A[k], ox)), hn::Mul(B[k], oy)), zero); };
        const auto in = hn::And(hn::And(edge(0), edge(1)), edge(2));
        uint8_t bits[8] = {};
        hn::StoreMaskBits(dd, in, bits);
        inside |= uint32_t(bits[0]) << s;
    }
    if (!inside || testOnly) return inside != 0;
    const auto fx = hn::Set(df, float(px) - t.x0), fy = hn::Set(df, float(py) - t.y0);
    const auto a = hn::Set(df, t.planeA), b = hn::Set(df, t.planeB), c = hn::Set(df, t.planeC);
    for (size_t s = 0; s < 16; s += hn::Lanes(df)) {
        const uint8_t bits[8] = {uint8_t(inside >> s), uint8_t(inside >> (s + 8))};
        // The raster pass's plane evaluation, (c + a dx) + b dy.
        const auto dx = hn::Add(fx, hn::LoadU(df, kSampleX + s)), dy = hn::Add(fy, hn::LoadU(df, kSampleY + s));
        const auto z = hn::Add(hn::Add(c, hn::Mul(a, dx)), hn::Mul(b, dy));
        const auto old = hn::LoadU(df, depth + s);
        const auto nearer = hn::And(hn::LoadMaskBits(df, bits), hn::Gt(z, old));
        hn::StoreU(hn::IfThenElse(nearer, z, old), df, depth + s);
        hn::StoreU(hn::IfThenElse(hn::RebindMask(du, nearer), hn::Set(du, t.primId), hn::LoadU(du, prim + s)), du, prim + s);
    }
    return true;
}

void MatchSamples(const float* depth, const uint32_t* prim, const uint32_t* candidates, uint32_t* masks) {
    const hn::CappedTag<float, 16> df;
    const hn::RebindToUnsigned<decltype(df)> du;
    auto bitsOf = [](auto d, auto m, size_t s) {
        uint8_t bits[8] = {};
        hn::StoreMaskBits(d, m, bits);
        return (uint32_t(bits[0]) | uint32_t(bits[1]) << 8) << s;
    };
    for (int m = 0; m <= kSampleCandidates; ++m) masks[m] = 0;
    for (size_t s = 0; s < 16; s += hn::Lanes(df)) {
        masks[0] |= bitsOf(df, hn::Gt(hn::LoadU(df, depth + s), hn::Zero(df)), s);
        const auto p = hn::LoadU(du, prim + s);
        for (int c = 0; c < kSampleCandidates; ++c) masks[1 + c] |= bitsOf(du, hn::Eq(p, hn::Set(du, candidates[c])), s);
    }
}

}  // namespace HWY_NAMESPACE
}  // namespace obscura::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "core/simd_dispatch.h"

namespace obscura::detail {
HWY_EXPORT(EdgePixels);
HWY_EXPORT(SamplePixel);
HWY_EXPORT(MatchSamples);

EdgePixelsFn edgePixelsKernel(SimdTarget target) { return pickKernel(HWY_DISPATCH_TABLE(EdgePixels), target); }
SamplePixelFn samplePixelKernel(SimdTarget target) { return pickKernel(HWY_DISPATCH_TABLE(SamplePixel), target); }
MatchSamplesFn matchSamplesKernel(SimdTarget target) { return pickKernel(HWY_DISPATCH_TABLE(MatchSamples), target); }

}  // namespace obscura::detail
#endif
