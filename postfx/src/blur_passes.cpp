// The bilateral blur passes of the SSAO pipeline (ao_passes.h), written once
// with Highway like the other passes: the same operations in the same order
// on every target, so the blurred AO is bit-identical across SIMD widths.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "blur_passes.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>
#include <cstddef>

#include "ao_passes.h"

HWY_BEFORE_NAMESPACE();
namespace obscura::detail {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using DF = hn::ScalableTag<float>;
using DI = hn::RebindToSigned<DF>;

// Weight of a tap: Gaussian (from the tap table) x depth similarity to the
// local plane (the centre's depth plus its slope times the offset) x normal
// similarity. Bilateral: 1 / (1 + t^2) with t the relative plane distance over
// sigma, cut to 0 past t = 3, and dot^(2^n). Discard: 1 when t < 1 and dot > 0.9.
template <class V>
HWY_INLINE V tapWeight(const AoFrame& f, V gauss, V d0, V invSpread, V slope, V offset, V dTap, V n0x, V n0y, V n0z, V nx, V ny,
                       V nz) {
    const DF df;
    const auto zero = hn::Zero(df), one = hn::Set(df, 1.0f);
    const auto predicted = hn::Add(d0, hn::Mul(slope, offset));
    const auto t = hn::Mul(hn::Abs(hn::Sub(dTap, predicted)), invSpread);
    auto dotn = hn::Add(hn::Add(hn::Mul(n0x, nx), hn::Mul(n0y, ny)), hn::Mul(n0z, nz));
    V w;
    if (f.blurMode == AoBlurMode::kDiscard) {
        const auto keep = hn::And(t < one, dotn > hn::Set(df, 0.9f));
        w = hn::IfThenElseZero(keep, gauss);
    } else {
        dotn = hn::Max(dotn, zero);
        // Unrolled (n <= 4, power 1 to 16): a counted loop here costs more than the multiplies.
        const int n = f.normalSquarings;
        if (n > 0) dotn = hn::Mul(dotn, dotn);
        if (n > 1) dotn = hn::Mul(dotn, dotn);
        if (n > 2) dotn = hn::Mul(dotn, dotn);
        if (n > 3) dotn = hn::Mul(dotn, dotn);
        const auto wd = hn::IfThenElseZero(t < hn::Set(df, 3.0f), hn::Div(one, hn::Add(one, hn::Mul(t, t))));
        w = hn::Mul(hn::Mul(gauss, wd), dotn);
    }
    return hn::IfThenElseZero(dTap > zero, w);  // background taps never count
}

// Per-pixel phase of the tap comb when jittering: a hash of the pixel position,
// in [0, stride), so neighbouring pixels sample interleaved sets.
HWY_INLINE int jitterPhase(int x, int y, int stride) {
    uint32_t h = uint32_t(x) * 0x8DA6B343u ^ uint32_t(y) * 0xD8163841u;
    h ^= h >> 15;
    h *= 0x2C1B3C6Du;
    h ^= h >> 12;
    return int(h % uint32_t(stride)) - stride / 2;
}

// The taps of one output row that fall inside the image, with their row
// pointers resolved, so the pixel loop reads no frame fields and tests no bounds.
struct TapRows {
    int count = 0;
    const float *depth[kMaxTaps], *nx[kMaxTaps], *ny[kMaxTaps], *nz[kMaxTaps], *ao[kMaxTaps];
    float offset[kMaxTaps], weight[kMaxTaps];

    // shiftX: horizontal taps (pointers offset along the row); otherwise vertical.
    void build(const AoFrame& f, const float* aoPlane, int y, bool shiftX) {
        count = 0;
        for (int k = 0; k < f.numTaps; ++k) {
            const int o = f.tapOffset[k];
            const int ty = shiftX ? y : y + o;
            if (ty < 0 || ty >= f.h) continue;
            const ptrdiff_t dx = shiftX ? o : 0;
            const size_t r = size_t(ty) * size_t(f.stride);
            depth[count] = f.depth + r + dx;
            nx[count] = f.nx + r + dx;
            ny[count] = f.ny + r + dx;
            nz[count] = f.nz + r + dx;
            ao[count] = aoPlane + r + dx;
            offset[count] = float(o);
            weight[count] = f.tapWeight[k];
            ++count;
        }
    }
};

// Weighted sum (relative to the centre) and weight sum of a row's taps at x.
HWY_INLINE void accumulateTaps(const AoFrame& f, const TapRows& taps, int x, hn::Vec<DF> d0, hn::Vec<DF> invSpread, hn::Vec<DF> slope, hn::Vec<DF> n0x,
                               hn::Vec<DF> n0y, hn::Vec<DF> n0z, hn::Vec<DF> centre, hn::Vec<DF>* sum, hn::Vec<DF>* wsum) {
    const DF df;
    for (int k = 0; k < taps.count; ++k) {
        const auto w = tapWeight(f, hn::Set(df, taps.weight[k]), d0, invSpread, slope, hn::Set(df, taps.offset[k]), hn::LoadU(df, taps.depth[k] + x),
                                 n0x, n0y, n0z, hn::LoadU(df, taps.nx[k] + x), hn::LoadU(df, taps.ny[k] + x),
                                 hn::LoadU(df, taps.nz[k] + x));
        *sum = hn::Add(*sum, hn::Mul(w, hn::Sub(hn::LoadU(df, taps.ao[k] + x), centre)));
        *wsum = hn::Add(*wsum, w);
    }
}

// Exact shortcut for a vector whose taps all equal its centre: every term
// w * (tap - centre) is then +0 (weights are finite and >= 0, values finite),
// so the blur returns centre + 0, clamped as below. Open areas (AO exactly 1)
// skip the weights.
HWY_INLINE bool allTapsEqualCentre(const TapRows& taps, int x, hn::Vec<DF> centre) {
    const DF df;
    auto same = hn::Eq(hn::LoadU(df, taps.ao[0] + x), centre);
    for (int k = 1; k < taps.count; ++k) same = hn::And(same, hn::Eq(hn::LoadU(df, taps.ao[k] + x), centre));
    return hn::AllTrue(df, same);
}

// The tap's plane distance is relative to depthSigma * d0: its reciprocal, once per pixel.
HWY_INLINE hn::Vec<DF> inverseSpread(const AoFrame& f, hn::Vec<DF> d0) {
    const DF df;
    return hn::Div(hn::Set(df, 1.0f), hn::Max(hn::Mul(hn::Set(df, f.depthSigma), d0), hn::Set(df, 1e-12f)));
}

// Clamped: the centre-relative sum can round a hair outside [0, 1].
HWY_INLINE hn::Vec<DF> blurred(hn::Vec<DF> centre, hn::Vec<DF> sum, hn::Vec<DF> wsum) {
    const DF df;
    const auto zero = hn::Zero(df), one = hn::Set(df, 1.0f);
    return hn::Min(hn::Max(hn::Add(centre, hn::Div(sum, hn::IfThenElse(wsum > zero, wsum, one))), zero), one);
}

// A vector of background centres (depth 0) blurs to its centres as well: the
// downsample stores their normals as exactly 0, so every tap's normal term,
// max(dot, 0)^(2^n) or the discard test, makes its weight +0.
HWY_INLINE bool backgroundOnly(hn::Vec<DF> d0) {
    const DF df;
    return hn::AllFalse(df, d0 > hn::Zero(df));
}

HWY_INLINE hn::Vec<DF> clampedCentre(hn::Vec<DF> centre) {
    const DF df;
    const auto zero = hn::Zero(df);
    return hn::Min(hn::Max(hn::Add(centre, zero), zero), hn::Set(df, 1.0f));
}

void BlurH(const AoFrame& f, int y0, int y1) {
    const DF df;
    const DI di;
    const size_t N = hn::Lanes(df);
    const auto zero = hn::Zero(df);
    for (int y = y0; y < y1; ++y) {
        const float* d = row(f.depth, f.stride, y);
        const float* nxr = row(f.nx, f.stride, y);
        const float* nyr = row(f.ny, f.stride, y);
        const float* nzr = row(f.nz, f.stride, y);
        const float* in = row(f.aoRaw, f.stride, y);
        float* out = row(f.aoTmp, f.stride, y);
        if (f.blurMode == AoBlurMode::kOff) {
            std::copy(in, in + f.w, out);
            continue;
        }
        TapRows taps;
        taps.build(f, f.aoRaw, y, /*shiftX=*/true);
        for (int x = 0; x < f.w; x += int(N)) {
            const auto centre = hn::Load(df, in + x);
            const auto d0 = hn::Load(df, d + x);
            if (backgroundOnly(d0) || (!f.blurJitter && taps.count > 0 && allTapsEqualCentre(taps, x, centre))) {
                hn::Store(clampedCentre(centre), df, out + x);
                continue;
            }
            const auto dl = hn::Sub(d0, hn::LoadU(df, d + x - 1)), dr = hn::Sub(hn::LoadU(df, d + x + 1), d0);
            const auto slope = hn::IfThenElse(hn::Abs(dl) < hn::Abs(dr), dl, dr);
            const auto invSpread = inverseSpread(f, d0);
            const auto n0x = hn::Load(df, nxr + x), n0y = hn::Load(df, nyr + x), n0z = hn::Load(df, nzr + x);
            // Accumulated relative to the centre, so a constant image stays exactly constant.
            auto sum = zero, wsum = zero;
            if (!f.blurJitter) {
                accumulateTaps(f, taps, x, d0, invSpread, slope, n0x, n0y, n0z, centre, &sum, &wsum);
            } else {
                alignas(64) int32_t phase[64];
                for (size_t l = 0; l < N; ++l) phase[l] = jitterPhase(x + int(l), y, f.blurStride);
                // The AO taps first: when they all equal the centre, the shortcut
                // above applies and the other four gathers per tap are skipped.
                hn::Vec<DF> aoT[kMaxTaps];
                hn::Vec<DI> idxT[kMaxTaps];
                auto same = hn::Eq(centre, centre);
                for (int k = 0; k < f.numTaps; ++k) {
                    const int o = f.tapOffset[k];
                    if (o != 0) {
                        idxT[k] = hn::Add(hn::Add(hn::Set(di, x + o), hn::Iota(di, 0)), hn::Load(di, phase));
                        aoT[k] = hn::GatherIndex(df, in, idxT[k]);
                    } else {
                        aoT[k] = hn::LoadU(df, in + x);
                    }
                    same = hn::And(same, hn::Eq(aoT[k], centre));
                }
                if (hn::AllTrue(df, same)) {
                    hn::Store(clampedCentre(centre), df, out + x);
                    continue;
                }
                for (int k = 0; k < f.numTaps; ++k) {
                    const int o = f.tapOffset[k];
                    hn::Vec<DF> dT, nxT, nyT, nzT, off;
                    if (o != 0) {
                        const auto idx = idxT[k];
                        dT = hn::GatherIndex(df, d, idx);
                        nxT = hn::GatherIndex(df, nxr, idx);
                        nyT = hn::GatherIndex(df, nyr, idx);
                        nzT = hn::GatherIndex(df, nzr, idx);
                        off = hn::ConvertTo(df, hn::Add(hn::Set(di, o), hn::Load(di, phase)));
                    } else {
                        dT = hn::LoadU(df, d + x + o);
                        nxT = hn::LoadU(df, nxr + x + o);
                        nyT = hn::LoadU(df, nyr + x + o);
                        nzT = hn::LoadU(df, nzr + x + o);
                        off = hn::Set(df, float(o));
                    }
                    const auto w = tapWeight(f, hn::Set(df, f.tapWeight[k]), d0, invSpread, slope, off, dT, n0x, n0y, n0z, nxT, nyT, nzT);
                    sum = hn::Add(sum, hn::Mul(w, hn::Sub(aoT[k], centre)));
                    wsum = hn::Add(wsum, w);
                }
            }
            hn::Store(blurred(centre, sum, wsum), df, out + x);
        }
    }
}

void BlurV(const AoFrame& f, int y0, int y1) {
    const DF df;
    const DI di;
    const size_t N = hn::Lanes(df);
    const auto zero = hn::Zero(df);
    for (int y = y0; y < y1; ++y) {
        float* out = row(f.aoBlur, f.stride, y);
        const float* in0 = row(f.aoTmp, f.stride, y);
        if (f.blurMode == AoBlurMode::kOff) {
            std::copy(in0, in0 + f.w, out);
            continue;
        }
        const float* d = row(f.depth, f.stride, y);
        const float* dUp = row(f.depth, f.stride, std::max(y - 1, 0));
        const float* dDown = row(f.depth, f.stride, std::min(y + 1, f.h - 1));
        const float* nxr = row(f.nx, f.stride, y);
        const float* nyr = row(f.ny, f.stride, y);
        const float* nzr = row(f.nz, f.stride, y);
        TapRows taps;
        taps.build(f, f.aoTmp, y, /*shiftX=*/false);
        for (int x = 0; x < f.w; x += int(N)) {
            const auto centre = hn::Load(df, in0 + x);
            const auto d0 = hn::Load(df, d + x);
            if (backgroundOnly(d0) || (!f.blurJitter && taps.count > 0 && allTapsEqualCentre(taps, x, centre))) {
                hn::Store(clampedCentre(centre), df, out + x);
                continue;
            }
            auto du = hn::Sub(d0, hn::Load(df, dUp + x)), dd = hn::Sub(hn::Load(df, dDown + x), d0);
            if (y == 0) du = dd;
            if (y == f.h - 1) dd = du;
            const auto slope = hn::IfThenElse(hn::Abs(du) < hn::Abs(dd), du, dd);
            const auto invSpread = inverseSpread(f, d0);
            const auto n0x = hn::Load(df, nxr + x), n0y = hn::Load(df, nyr + x), n0z = hn::Load(df, nzr + x);
            auto sum = zero, wsum = zero;
            if (!f.blurJitter) {
                accumulateTaps(f, taps, x, d0, invSpread, slope, n0x, n0y, n0z, centre, &sum, &wsum);
            } else {
                alignas(64) int32_t phase[64];
                for (size_t l = 0; l < N; ++l) phase[l] = jitterPhase(y, x + int(l) + 7919, f.blurStride);
                // The AO taps first (as in BlurH). Lanes whose tap leaves the image
                // get weight +0 below, so they need not match.
                hn::Vec<DF> aoT[kMaxTaps];
                hn::Vec<DI> idxT[kMaxTaps], tyT[kMaxTaps];
                auto same = hn::Eq(centre, centre);
                for (int k = 0; k < f.numTaps; ++k) {
                    const int o = f.tapOffset[k];
                    if (o != 0) {
                        // Per-lane rows: gather, and drop taps that leave the image.
                        tyT[k] = hn::Add(hn::Set(di, y + o), hn::Load(di, phase));
                        const auto inside = hn::And(tyT[k] > hn::Set(di, -1), tyT[k] < hn::Set(di, f.h));
                        const auto tyc = hn::Min(hn::Max(tyT[k], hn::Zero(di)), hn::Set(di, f.h - 1));
                        idxT[k] = hn::Add(hn::Mul(tyc, hn::Set(di, f.stride)), hn::Add(hn::Set(di, x), hn::Iota(di, 0)));
                        aoT[k] = hn::GatherIndex(df, f.aoTmp, idxT[k]);
                        same = hn::And(same, hn::Or(hn::Eq(aoT[k], centre), hn::Not(hn::RebindMask(df, inside))));
                    } else if (y + o >= 0 && y + o < f.h) {
                        aoT[k] = hn::Load(df, row(f.aoTmp, f.stride, y + o) + x);
                        same = hn::And(same, hn::Eq(aoT[k], centre));
                    }
                }
                if (hn::AllTrue(df, same)) {
                    hn::Store(clampedCentre(centre), df, out + x);
                    continue;
                }
                for (int k = 0; k < f.numTaps; ++k) {
                    const int o = f.tapOffset[k];
                    if (o != 0) {
                        const auto ty = tyT[k];
                        const auto inside = hn::And(ty > hn::Set(di, -1), ty < hn::Set(di, f.h));
                        const auto idx = idxT[k];
                        const auto dT = hn::GatherIndex(df, f.depth, idx);
                        auto w = tapWeight(f, hn::Set(df, f.tapWeight[k]), d0, invSpread, slope, hn::ConvertTo(df, hn::Sub(ty, hn::Set(di, y))), dT,
                                           n0x, n0y, n0z, hn::GatherIndex(df, f.nx, idx), hn::GatherIndex(df, f.ny, idx),
                                           hn::GatherIndex(df, f.nz, idx));
                        w = hn::IfThenElseZero(hn::RebindMask(df, inside), w);
                        sum = hn::Add(sum, hn::Mul(w, hn::Sub(aoT[k], centre)));
                        wsum = hn::Add(wsum, w);
                        continue;
                    }
                    const int ty = y + o;
                    if (ty < 0 || ty >= f.h) continue;
                    const auto dT = hn::Load(df, row(f.depth, f.stride, ty) + x);
                    const auto w = tapWeight(f, hn::Set(df, f.tapWeight[k]), d0, invSpread, slope, hn::Set(df, float(o)), dT, n0x, n0y, n0z,
                                             hn::Load(df, row(f.nx, f.stride, ty) + x), hn::Load(df, row(f.ny, f.stride, ty) + x),
                                             hn::Load(df, row(f.nz, f.stride, ty) + x));
                    sum = hn::Add(sum, hn::Mul(w, hn::Sub(aoT[k], centre)));
                    wsum = hn::Add(wsum, w);
                }
            }
            hn::Store(blurred(centre, sum, wsum), df, out + x);
        }
    }
}

}  // namespace HWY_NAMESPACE
}  // namespace obscura::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "obscura/detail/simd_dispatch.h"

namespace obscura::detail {
HWY_EXPORT(BlurH);
HWY_EXPORT(BlurV);

AoRowsFn blurHKernel(SimdTarget t) { return pickKernel(HWY_DISPATCH_TABLE(BlurH), t); }
AoRowsFn blurVKernel(SimdTarget t) { return pickKernel(HWY_DISPATCH_TABLE(BlurV), t); }

}  // namespace obscura::detail
#endif
