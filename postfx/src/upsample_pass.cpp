// Pass 4 of the SSAO pipeline (after the blur, blur_passes.cpp), the joint bilateral
// upsample to the G-buffer's resolution: written once with Highway, compiled for every target; the same operations
// in the same order on every target keep the AO bit-identical across SIMD widths
// (no MulAdd, no approximate reciprocals).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "upsample_pass.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "ao_passes.h"
#include "pass_vectors-inl.h"

HWY_BEFORE_NAMESPACE();
namespace obscura::detail {
namespace HWY_NAMESPACE {
// The weighting of the four low-resolution samples for one vector of
// full-resolution pixels; fetch(k, plane) returns sample k (0: (xA, yA),
// 1: (xB, yA), 2: (xA, yB), 3: (xB, yB)) of a low-resolution plane, whether
// gathered or loaded contiguously, so every path computes the same bits.
template <class Fetch>
HWY_INLINE hn::Vec<DF> upsampleWeighted(const AoFrame& f, const Fetch& fetch, hn::Vec<DF> fx, float fy, hn::Vec<DF> dFull,
                                        hn::Vec<DI> nFullPacked) {
    const DF df;
    const auto zero = hn::Zero(df), one = hn::Set(df, 1.0f);
    hn::Vec<DF> as[4];
    for (int k = 0; k < 4; ++k) as[k] = fetch(k, f.aoBlur);
    // Exact shortcut: when the four samples agree, every weighting gives
    // that value (the sum is taken relative to one of them). Open areas
    // (AO exactly 1) skip the depth and normal fetches.
    const auto agree = hn::And(hn::And(hn::Eq(as[0], as[1]), hn::Eq(as[0], as[2])), hn::Eq(as[0], as[3]));
    if (hn::AllTrue(df, agree)) return as[0];
    hn::Vec<DF> nx, ny, nz;
    decodeNormals(nFullPacked, &nx, &ny, &nz);
    const auto wy0 = hn::Set(df, 1.0f - fy), wy1 = hn::Set(df, fy);
    const hn::Vec<DF> bw[4] = {hn::Mul(hn::Sub(one, fx), wy0), hn::Mul(fx, wy0), hn::Mul(hn::Sub(one, fx), wy1), hn::Mul(fx, wy1)};
    // Reference: the covered sample nearest in depth (also the fallback);
    // weights accumulate differences to it, so constants stay exact.
    hn::Vec<DF> dls[4];
    auto bestGap = hn::Set(df, 3.0e38f), bestAo = one;
    for (int k = 0; k < 4; ++k) {
        dls[k] = fetch(k, f.depth);
        const auto gap = hn::Abs(hn::Sub(dls[k], dFull));
        const auto closer = hn::And(dls[k] > zero, gap < bestGap);
        bestGap = hn::IfThenElse(closer, gap, bestGap);
        bestAo = hn::IfThenElse(closer, as[k], bestAo);
    }
    auto sum = zero, wsum = zero;
    for (int k = 0; k < 4; ++k) {
        const auto dl = dls[k];
        const auto lowCovered = dl > zero;
        auto w = hn::IfThenElseZero(lowCovered, bw[k]);
        if (f.upsample == AoUpsample::kJoint) {
            const auto gap = hn::Abs(hn::Sub(dl, dFull));
            const auto t = hn::Div(gap, hn::Max(hn::Mul(hn::Set(df, 0.02f), dFull), hn::Set(df, 1e-12f)));
            const auto wd = hn::IfThenElseZero(t < hn::Set(df, 3.0f), hn::Div(one, hn::Add(one, hn::Mul(t, t))));
            auto dotn = hn::Add(hn::Add(hn::Mul(nx, fetch(k, f.nx)), hn::Mul(ny, fetch(k, f.ny))), hn::Mul(nz, fetch(k, f.nz)));
            dotn = hn::Max(dotn, zero);
            dotn = hn::Mul(dotn, dotn);
            dotn = hn::Mul(dotn, dotn);
            dotn = hn::Mul(dotn, dotn);
            // A floor under the normal term: AO runs on across a concave crease, and a
            // sample on the other face keeps a fifth of its weight there.
            dotn = hn::Add(hn::Set(df, 0.2f), hn::Mul(hn::Set(df, 0.8f), dotn));
            w = hn::Mul(hn::Mul(w, wd), dotn);
        }
        sum = hn::Add(sum, hn::Mul(w, hn::Sub(as[k], bestAo)));
        wsum = hn::Add(wsum, w);
    }
    const auto enough = wsum > hn::Set(df, 1e-4f);
    const auto result = hn::IfThenElse(enough, hn::Add(bestAo, hn::Div(sum, hn::IfThenElse(enough, wsum, one))), bestAo);
    return hn::Min(hn::Max(result, zero), one);
}

// Joint bilateral upsampling (Kopf et al. 2007): the four nearest AO samples,
// bilinear weights x depth similarity to the full-resolution pixel x normal
// similarity (0.2 + 0.8 dot^8); when every weight vanishes, the sample nearest in depth
// (the usual cause of upsampling halos is averaging across a silhouette).
void Upsample(const AoFrame& f, int y0, int y1) {
    const DF df;
    const DI di;
    const hn::RebindToUnsigned<DF> du;
    const size_t N = hn::Lanes(df);
    const auto zero = hn::Zero(df), one = hn::Set(df, 1.0f), half = hn::Set(df, 0.5f);
    const auto inv = hn::Set(df, 1.0f / float(f.factor));
    const auto wMax = hn::Set(di, f.w - 1);
    for (int y = y0; y < y1; ++y) {
        float* out = f.aoFull + size_t(y) * size_t(f.fullW);
        const float* dRow = f.fullDepth + size_t(y) * size_t(f.fullStride);
        const uint32_t* nRow = f.fullNormal + size_t(y) * size_t(f.fullStride);
        if (f.factor == 1) {
            const float* a = row(f.aoBlur, f.stride, y);
            for (int x = 0; x < f.fullW; ++x) out[x] = dRow[x] > 0.0f ? a[x] : 1.0f;
            continue;
        }
        const float v = (float(y) + 0.5f) / float(f.factor) - 0.5f;
        const int yA = std::clamp(int(std::floor(v)), 0, f.h - 1), yB = std::min(yA + 1, f.h - 1);
        const float fy = std::clamp(v - float(yA), 0.0f, 1.0f);
        // One vector body for every pixel: the last, partial vector runs on
        // zero-padded copies (depth 0 reads as background), so no pixel's result
        // depends on the vector width.
        auto shade = [&](int x, const float* dSrc, const uint32_t* nSrc, float* dst) {
            const auto dFull = hn::LoadU(df, dSrc);
            const auto covered = dFull > zero;
            if (hn::AllFalse(df, covered)) {  // background only: the value the end of this body gives it
                hn::StoreU(one, df, dst);
                return;
            }
            const auto px = hn::Add(hn::Set(di, x), hn::Iota(di, 0));
            hn::Vec<DF> result;
            if (f.upsample == AoUpsample::kNearest) {
                const auto lx = hn::Min(hn::ShiftRightSame(px, f.factor == 4 ? 2 : 1), wMax);  // factor is 2 or 4 here
                const auto ly = std::min(y / f.factor, f.h - 1);
                result = hn::GatherIndex(df, f.aoBlur, hn::Add(hn::Set(di, ly * f.stride), lx));
            } else {
                const auto u = hn::Sub(hn::Mul(hn::Add(hn::ConvertTo(df, px), half), inv), half);
                const auto uf = hn::Floor(u);
                const auto xA = hn::Min(hn::Max(hn::ConvertTo(di, uf), hn::Zero(di)), wMax);
                const auto xB = hn::Min(hn::Add(xA, hn::Set(di, 1)), wMax);
                const auto fx = hn::Min(hn::Max(hn::Sub(u, hn::ConvertTo(df, xA)), zero), one);
                const hn::Vec<DI> idx[4] = {hn::Add(hn::Set(di, yA * f.stride), xA), hn::Add(hn::Set(di, yA * f.stride), xB),
                                            hn::Add(hn::Set(di, yB * f.stride), xA), hn::Add(hn::Set(di, yB * f.stride), xB)};
                const auto gather = [&](int k, const float* plane) { return hn::GatherIndex(df, plane, idx[k]); };
                result = upsampleWeighted(f, gather, fx, fy, dFull, hn::BitCast(di, hn::LoadU(du, nSrc)));
            }
            hn::StoreU(hn::IfThenElse(covered, result, one), df, dst);
        };
        int x = 0;
        if (f.factor == 2 && f.upsample != AoUpsample::kNearest) {
            // Factor 2 without gathers: even pixels 2i sit between low-resolution
            // columns i-1 and i (fx = 0.75), odd pixels 2i+1 between i and i+1
            // (fx = 0.25), exactly as the general path computes them. Split the
            // row into even and odd lanes and load the low-resolution rows
            // contiguously; the clamped borders take the general path.
            const size_t rowA = size_t(yA) * size_t(f.stride), rowB = size_t(yB) * size_t(f.stride);
            for (; x < 2 && x + int(N) <= f.fullW; x += int(N)) shade(x, dRow + x, nRow + x, out + x);
            for (; x % 2 == 0 && x / 2 + int(N) + 1 <= f.w && x + 2 * int(N) <= f.fullW; x += 2 * int(N)) {
                const int i = x / 2;
                hn::Vec<DF> dEven, dOdd;
                hn::Vec<decltype(du)> nEven, nOdd;
                hn::LoadInterleaved2(df, dRow + x, dEven, dOdd);
                hn::LoadInterleaved2(du, nRow + x, nEven, nOdd);
                auto pair = [&](int left, hn::Vec<DF> fx, hn::Vec<DF> dFull, hn::Vec<decltype(du)> nFull) {
                    if (hn::AllFalse(df, dFull > zero)) return one;  // background only
                    const auto load = [&](int k, const float* plane) {
                        return hn::LoadU(df, plane + (k < 2 ? rowA : rowB) + size_t(left + (k & 1)));
                    };
                    return hn::IfThenElse(dFull > zero, upsampleWeighted(f, load, fx, fy, dFull, hn::BitCast(di, nFull)), one);
                };
                const auto even = pair(i - 1, hn::Set(df, 0.75f), dEven, nEven);
                const auto odd = pair(i, hn::Set(df, 0.25f), dOdd, nOdd);
                // Plain stores: the composite reads these planes next, from L3.
                hn::StoreInterleaved2(even, odd, df, out + x);
            }
        }
        for (; x + int(N) <= f.fullW; x += int(N)) shade(x, dRow + x, nRow + x, out + x);
        if (x < f.fullW) {
            alignas(64) float dPad[64] = {}, oPad[64];
            alignas(64) uint32_t nPad[64] = {};
            const int rest = f.fullW - x;
            std::copy(dRow + x, dRow + x + rest, dPad);
            std::copy(nRow + x, nRow + x + rest, nPad);
            shade(x, dPad, nPad, oPad);
            std::copy(oPad, oPad + rest, out + x);
        }
    }
}

}  // namespace HWY_NAMESPACE
}  // namespace obscura::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "core/simd_dispatch.h"

namespace obscura::detail {

HWY_EXPORT(Upsample);

AoRowsFn upsampleKernel(SimdTarget t) { return pickKernel(HWY_DISPATCH_TABLE(Upsample), t); }

}  // namespace obscura::detail
#endif
