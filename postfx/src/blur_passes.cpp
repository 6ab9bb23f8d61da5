// Pass 3 of the SSAO pipeline, the bilateral blur (horizontal, then vertical),
// written once with Highway like the other passes: the same operations in the same order
// on every target, so the blurred AO is bit-identical across SIMD widths.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "blur_passes.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>
#include <cstddef>
#include <type_traits>

#include "ao_passes.h"
#include "pass_vectors-inl.h"

HWY_BEFORE_NAMESPACE();
namespace obscura::detail {
namespace HWY_NAMESPACE {
// The bilateral normal term, max(dot(n0, n), 0)^(2^n).
template <class V>
HWY_INLINE V normalTerm(const AoFrame& f, V n0x, V n0y, V n0z, V nx, V ny, V nz) {
    const DF df;
    auto dotn = hn::Max(hn::Add(hn::Add(hn::Mul(n0x, nx), hn::Mul(n0y, ny)), hn::Mul(n0z, nz)), hn::Zero(df));
    // Unrolled (n <= 4, power 1 to 16): a counted loop here costs more than the multiplies.
    const int n = f.normalSquarings;
    if (n > 0) dotn = hn::Mul(dotn, dotn);
    if (n > 1) dotn = hn::Mul(dotn, dotn);
    if (n > 2) dotn = hn::Mul(dotn, dotn);
    if (n > 3) dotn = hn::Mul(dotn, dotn);
    return dotn;
}

// The relative distance of a tap from the local plane (the centre's depth plus
// its slope times the offset), over sigma.
template <class V>
HWY_INLINE V planeDistance(V d0, V invSpread, V slope, V offset, V dTap) {
    // Signed: only its square matters to the bilateral weight (the same square
    // as of |t|, multiplication being symmetric in sign), and t < 3 is exactly
    // t^2 < 9 for every float t >= 0 (checked over all of them): no Abs.
    return hn::Mul(hn::Sub(dTap, hn::Add(d0, hn::Mul(slope, offset))), invSpread);
}

// Bilateral weight from the plane distance t and the normal term:
// Gaussian x 1 / (1 + t^2), cut to 0 past t = 3, x the normal term.
template <class V>
HWY_INLINE V bilateralWeight(V gauss, V t, V normal) {
    const DF df;
    const auto one = hn::Set(df, 1.0f);
    const auto t2 = hn::Mul(t, t);
    const auto wd = hn::IfThenElseZero(t2 < hn::Set(df, 9.0f), hn::Div(one, hn::Add(one, t2)));
    return hn::Mul(hn::Mul(gauss, wd), normal);
}

// Weight of a tap: Gaussian (from the tap table) x depth similarity to the
// local plane x normal similarity. Bilateral: bilateralWeight, normalTerm.
// Discard: 1 when t < 1 and dot > 0.9.
template <class V>
HWY_INLINE V tapWeight(const AoFrame& f, V gauss, V d0, V invSpread, V slope, V offset, V dTap, V n0x, V n0y, V n0z, V nx, V ny,
                       V nz) {
    const DF df;
    const auto t = planeDistance(d0, invSpread, slope, offset, dTap);
    // Background taps (depth 0) never count: their normals are exactly 0 (the
    // downsample's, and the margins'), so dotn and with it w is +0 in both modes
    // (wd is in [0, 1]): no test needed.
    if (f.blurMode == AoBlurMode::kDiscard) {
        const auto dotn = hn::Add(hn::Add(hn::Mul(n0x, nx), hn::Mul(n0y, ny)), hn::Mul(n0z, nz));
        const auto keep = hn::And(hn::Abs(t) < hn::Set(df, 1.0f), dotn > hn::Set(df, 0.9f));
        return hn::IfThenElseZero(keep, gauss);
    }
    return bilateralWeight(gauss, t, normalTerm(f, n0x, n0y, n0z, nx, ny, nz));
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
// The horizontal pass on 16-lane targets takes accumulateTapsShared instead.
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

// Targets of 16 fixed lanes share the -o taps' normal terms (below); the
// others compute every term. One switch, since a sizeless vector (SVE) cannot
// be held in the struct the sharing needs.
#undef OBSCURA_BLUR_SHARED_TERMS
#define OBSCURA_BLUR_SHARED_TERMS (HWY_MAX_BYTES == 64 && !HWY_HAVE_SCALABLE)
#if OBSCURA_BLUR_SHARED_TERMS
// The horizontal pass's normal terms are symmetric in the pair of pixels (the
// same products in the same order, multiplication commuting), so the term of a
// tap at -o of pixel i is the term of the tap at +o of pixel i - o: for a
// vector at x, lanes of the +o terms of the vectors at x - 16 and x, shifted by
// o lanes. Same bits as computing them. Only the horizontal pass: the vertical
// one's bands of 8 rows would start cold every 8 rows.
template <int kLanes>
struct RotatedLaneIndices {
    alignas(64) int32_t lane[16] = {};
    constexpr RotatedLaneIndices() {
        for (int i = 0; i < 16; ++i) lane[i] = (i + kLanes) & 15;
    }
};

// Lanes kLanes .. kLanes + 15 of the concatenation lo:hi.
template <int kLanes>
HWY_INLINE hn::Vec<DF> alignLanes(hn::Vec<DF> hi, hn::Vec<DF> lo) {
    static_assert(kLanes >= 0 && kLanes < 16, "lanes x - o .. x - o + 15 for o in [1, 16]");
    if constexpr (kLanes == 0) {
        return lo;
    } else {
        static constexpr RotatedLaneIndices<kLanes> kIndices{};
        const DF df;
        const auto indices = hn::SetTableIndices(df, kIndices.lane);
        return hn::IfThenElse(hn::FirstN(df, 16 - kLanes), hn::TableLookupLanes(lo, indices), hn::TableLookupLanes(hi, indices));
    }
}

// The +o taps' normal terms of the vector 16 pixels to the left, when it was
// weighted (not a shortcut) in this row.
struct NormalTermsBehind {
    hn::Vec<DF> term[9];
    bool valid = false;
};

// The stride when the taps are the default comb of 9 (offsets -4S .. 4S, S in
// 1 .. 4, bilateral, not jittered): what accumulateTapsShared handles, with
// the shifts known at compile time; 0 otherwise.
inline int sharedTapStride(const AoFrame& f) {
    if (f.blurMode != AoBlurMode::kBilateral || f.blurJitter || f.numTaps != 9) return 0;
    const int stride = f.tapOffset[5];
    if (stride < 1 || stride > 4) return 0;
    for (int k = 0; k < 9; ++k)
        if (f.tapOffset[k] != (k - 4) * stride) return 0;
    return stride;
}

// accumulateTaps for the horizontal pass with the comb of sharedTapStride:
// the same weights in the same order, the -o taps' normal terms taken from
// `behind` where it is valid; leaves this vector's +o terms there.
template <int kStride>
HWY_INLINE void accumulateTapsShared(const AoFrame& f, const TapRows& taps, int x, hn::Vec<DF> d0, hn::Vec<DF> invSpread, hn::Vec<DF> slope,
                                     hn::Vec<DF> n0x, hn::Vec<DF> n0y, hn::Vec<DF> n0z, hn::Vec<DF> centre, hn::Vec<DF>* sum, hn::Vec<DF>* wsum,
                                     NormalTermsBehind* behind) {
    const DF df;
    hn::Vec<DF> term[9];
    auto direct = [&](int k) {
        return normalTerm(f, n0x, n0y, n0z, hn::LoadU(df, taps.nx[k] + x), hn::LoadU(df, taps.ny[k] + x), hn::LoadU(df, taps.nz[k] + x));
    };
    for (int k = 4; k < 9; ++k) term[k] = direct(k);
    if (behind->valid) {
        term[0] = alignLanes<16 - 4 * kStride>(term[8], behind->term[8]);
        term[1] = alignLanes<16 - 3 * kStride>(term[7], behind->term[7]);
        term[2] = alignLanes<16 - 2 * kStride>(term[6], behind->term[6]);
        term[3] = alignLanes<16 - kStride>(term[5], behind->term[5]);
    } else {
        for (int k = 0; k < 4; ++k) term[k] = direct(k);
    }
    for (int k = 0; k < 9; ++k) {
        const auto t = planeDistance(d0, invSpread, slope, hn::Set(df, taps.offset[k]), hn::LoadU(df, taps.depth[k] + x));
        const auto w = bilateralWeight(hn::Set(df, taps.weight[k]), t, term[k]);
        *sum = hn::Add(*sum, hn::Mul(w, hn::Sub(hn::LoadU(df, taps.ao[k] + x), centre)));
        *wsum = hn::Add(*wsum, w);
    }
    for (int k = 5; k < 9; ++k) behind->term[k] = term[k];
    behind->valid = true;
}
#else
// Other targets compute every term: sharedTapStride 0 never selects the stub.
struct NormalTermsBehind {
    bool valid = false;
};
inline int sharedTapStride(const AoFrame&) { return 0; }
template <int kStride>
HWY_INLINE void accumulateTapsShared(const AoFrame&, const TapRows&, int, hn::Vec<DF>, hn::Vec<DF>, hn::Vec<DF>, hn::Vec<DF>,
                                     hn::Vec<DF>, hn::Vec<DF>, hn::Vec<DF>, hn::Vec<DF>*, hn::Vec<DF>*, NormalTermsBehind*) {}
#endif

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

// The pixel context the jittered taps need beside the tap table.
struct BlurPixel {
    int x, y;
    hn::Vec<DF> centre, d0, invSpread, slope, n0x, n0y, n0z;
};

// Jittered horizontal taps: each lane's comb is shifted by its phase, so the
// taps are gathered. The AO taps come first: when they all equal the centre,
// the shortcut of BlurPass applies and the other four gathers per tap are
// skipped (returns false; *sum and *wsum untouched).
HWY_INLINE bool jitteredTapsH(const AoFrame& f, const float* in, const BlurPixel& p, hn::Vec<DF>* sum, hn::Vec<DF>* wsum) {
    const DF df;
    const DI di;
    const size_t N = hn::Lanes(df);
    const float* d = row(f.depth, f.stride, p.y);
    const float* nxr = row(f.nx, f.stride, p.y);
    const float* nyr = row(f.ny, f.stride, p.y);
    const float* nzr = row(f.nz, f.stride, p.y);
    alignas(64) int32_t phase[64];
    for (size_t l = 0; l < N; ++l) phase[l] = jitterPhase(p.x + int(l), p.y, f.blurStride);
    hn::Vec<DF> aoT[kMaxTaps];
    hn::Vec<DI> idxT[kMaxTaps];
    auto same = hn::Eq(p.centre, p.centre);
    for (int k = 0; k < f.numTaps; ++k) {
        const int o = f.tapOffset[k];
        if (o != 0) {
            idxT[k] = hn::Add(hn::Add(hn::Set(di, p.x + o), hn::Iota(di, 0)), hn::Load(di, phase));
            aoT[k] = hn::GatherIndex(df, in, idxT[k]);
        } else {
            aoT[k] = hn::LoadU(df, in + p.x);
        }
        same = hn::And(same, hn::Eq(aoT[k], p.centre));
    }
    if (hn::AllTrue(df, same)) return false;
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
            dT = hn::LoadU(df, d + p.x);
            nxT = hn::LoadU(df, nxr + p.x);
            nyT = hn::LoadU(df, nyr + p.x);
            nzT = hn::LoadU(df, nzr + p.x);
            off = hn::Set(df, 0.0f);
        }
        const auto w = tapWeight(f, hn::Set(df, f.tapWeight[k]), p.d0, p.invSpread, p.slope, off, dT, p.n0x, p.n0y, p.n0z, nxT, nyT, nzT);
        *sum = hn::Add(*sum, hn::Mul(w, hn::Sub(aoT[k], p.centre)));
        *wsum = hn::Add(*wsum, w);
    }
    return true;
}

// Jittered vertical taps: per-lane rows, gathered; taps that leave the image
// get weight +0, so for the shortcut their AO need not match.
HWY_INLINE bool jitteredTapsV(const AoFrame& f, const float* in, const BlurPixel& p, hn::Vec<DF>* sum, hn::Vec<DF>* wsum) {
    const DF df;
    const DI di;
    const size_t N = hn::Lanes(df);
    const int x = p.x, y = p.y;
    alignas(64) int32_t phase[64];
    for (size_t l = 0; l < N; ++l) phase[l] = jitterPhase(y, x + int(l) + 7919, f.blurStride);
    hn::Vec<DF> aoT[kMaxTaps];
    hn::Vec<DI> idxT[kMaxTaps], tyT[kMaxTaps];
    auto same = hn::Eq(p.centre, p.centre);
    auto insideOf = [&](hn::Vec<DI> ty) { return hn::And(ty > hn::Set(di, -1), ty < hn::Set(di, f.h)); };
    for (int k = 0; k < f.numTaps; ++k) {
        const int o = f.tapOffset[k];
        if (o != 0) {
            tyT[k] = hn::Add(hn::Set(di, y + o), hn::Load(di, phase));
            const auto tyc = hn::Min(hn::Max(tyT[k], hn::Zero(di)), hn::Set(di, f.h - 1));
            idxT[k] = hn::Add(hn::Mul(tyc, hn::Set(di, f.stride)), hn::Add(hn::Set(di, x), hn::Iota(di, 0)));
            aoT[k] = hn::GatherIndex(df, in, idxT[k]);
            same = hn::And(same, hn::Or(hn::Eq(aoT[k], p.centre), hn::Not(hn::RebindMask(df, insideOf(tyT[k])))));
        } else {
            aoT[k] = hn::Load(df, in + size_t(y) * size_t(f.stride) + x);
            same = hn::And(same, hn::Eq(aoT[k], p.centre));
        }
    }
    if (hn::AllTrue(df, same)) return false;
    for (int k = 0; k < f.numTaps; ++k) {
        const int o = f.tapOffset[k];
        if (o != 0) {
            const auto idx = idxT[k];
            const auto dT = hn::GatherIndex(df, f.depth, idx);
            auto w = tapWeight(f, hn::Set(df, f.tapWeight[k]), p.d0, p.invSpread, p.slope, hn::ConvertTo(df, hn::Sub(tyT[k], hn::Set(di, y))),
                               dT, p.n0x, p.n0y, p.n0z, hn::GatherIndex(df, f.nx, idx), hn::GatherIndex(df, f.ny, idx),
                               hn::GatherIndex(df, f.nz, idx));
            w = hn::IfThenElseZero(hn::RebindMask(df, insideOf(tyT[k])), w);
            *sum = hn::Add(*sum, hn::Mul(w, hn::Sub(aoT[k], p.centre)));
            *wsum = hn::Add(*wsum, w);
            continue;
        }
        const auto dT = hn::Load(df, row(f.depth, f.stride, y) + x);
        const auto w = tapWeight(f, hn::Set(df, f.tapWeight[k]), p.d0, p.invSpread, p.slope, hn::Set(df, 0.0f), dT, p.n0x, p.n0y, p.n0z,
                                 hn::Load(df, row(f.nx, f.stride, y) + x), hn::Load(df, row(f.ny, f.stride, y) + x),
                                 hn::Load(df, row(f.nz, f.stride, y) + x));
        *sum = hn::Add(*sum, hn::Mul(w, hn::Sub(aoT[k], p.centre)));
        *wsum = hn::Add(*wsum, w);
    }
    return true;
}

// One separable half: horizontal (aoRaw -> aoTmp) or vertical (aoTmp -> aoBlur).
// The depth slope along the pass direction is the smaller one-sided difference.
template <bool kHorizontal>
void BlurPass(const AoFrame& f, int y0, int y1) {
    const DF df;
    const size_t N = hn::Lanes(df);
    const auto zero = hn::Zero(df);
    const int sharedStride = kHorizontal ? sharedTapStride(f) : 0;
    float* inPlane = kHorizontal ? f.aoRaw : f.aoTmp;
    float* outPlane = kHorizontal ? f.aoTmp : f.aoBlur;
    for (int y = y0; y < y1; ++y) {
        const float* in = row(inPlane, f.stride, y);
        float* out = row(outPlane, f.stride, y);
        if (f.blurMode == AoBlurMode::kOff) {
            std::copy(in, in + f.w, out);
            continue;
        }
        const float* d = row(f.depth, f.stride, y);
        const float* dUp = row(f.depth, f.stride, std::max(y - 1, 0));
        const float* dDown = row(f.depth, f.stride, std::min(y + 1, f.h - 1));
        const float* nxr = row(f.nx, f.stride, y);
        const float* nyr = row(f.ny, f.stride, y);
        const float* nzr = row(f.nz, f.stride, y);
        TapRows taps;
        taps.build(f, inPlane, y, /*shiftX=*/kHorizontal);
        NormalTermsBehind behind;
        for (int x = 0; x < f.w; x += int(N)) {
            BlurPixel p;
            p.x = x;
            p.y = y;
            p.centre = hn::Load(df, in + x);
            p.d0 = hn::Load(df, d + x);
            if (backgroundOnly(p.d0) || (!f.blurJitter && taps.count > 0 && allTapsEqualCentre(taps, x, p.centre))) {
                hn::Store(clampedCentre(p.centre), df, out + x);
                behind.valid = false;
                continue;
            }
            hn::Vec<DF> before, after;  // one-sided differences
            if constexpr (kHorizontal) {
                before = hn::Sub(p.d0, hn::LoadU(df, d + x - 1));
                after = hn::Sub(hn::LoadU(df, d + x + 1), p.d0);
            } else {
                before = hn::Sub(p.d0, hn::Load(df, dUp + x));
                after = hn::Sub(hn::Load(df, dDown + x), p.d0);
                if (y == 0) before = after;
                if (y == f.h - 1) after = before;
            }
            p.slope = hn::IfThenElse(hn::Abs(before) < hn::Abs(after), before, after);
            p.invSpread = inverseSpread(f, p.d0);
            p.n0x = hn::Load(df, nxr + x);
            p.n0y = hn::Load(df, nyr + x);
            p.n0z = hn::Load(df, nzr + x);
            // Accumulated relative to the centre, so a constant image stays exactly constant.
            auto sum = zero, wsum = zero;
            if (!f.blurJitter) {
                if (sharedStride != 0) {
                    auto shared = [&](auto strideTag) {
                        accumulateTapsShared<decltype(strideTag)::value>(f, taps, x, p.d0, p.invSpread, p.slope, p.n0x, p.n0y, p.n0z,
                                                                         p.centre, &sum, &wsum, &behind);
                    };
                    if (sharedStride == 2) shared(std::integral_constant<int, 2>());
                    else if (sharedStride == 1) shared(std::integral_constant<int, 1>());
                    else if (sharedStride == 3) shared(std::integral_constant<int, 3>());
                    else shared(std::integral_constant<int, 4>());
                } else
                accumulateTaps(f, taps, x, p.d0, p.invSpread, p.slope, p.n0x, p.n0y, p.n0z, p.centre, &sum, &wsum);
            } else if (!(kHorizontal ? jitteredTapsH(f, in, p, &sum, &wsum) : jitteredTapsV(f, inPlane, p, &sum, &wsum))) {
                hn::Store(clampedCentre(p.centre), df, out + x);
                continue;
            }
            hn::Store(blurred(p.centre, sum, wsum), df, out + x);
        }
    }
}

void BlurH(const AoFrame& f, int y0, int y1) { BlurPass<true>(f, y0, y1); }
void BlurV(const AoFrame& f, int y0, int y1) { BlurPass<false>(f, y0, y1); }

}  // namespace HWY_NAMESPACE
}  // namespace obscura::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "core/simd_dispatch.h"

namespace obscura::detail {
HWY_EXPORT(BlurH);
HWY_EXPORT(BlurV);

AoRowsFn blurHKernel(SimdTarget t) { return pickKernel(HWY_DISPATCH_TABLE(BlurH), t); }
AoRowsFn blurVKernel(SimdTarget t) { return pickKernel(HWY_DISPATCH_TABLE(BlurV), t); }

}  // namespace obscura::detail
#endif
