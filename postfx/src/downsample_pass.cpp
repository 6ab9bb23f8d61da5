// Pass 1 of the SSAO pipeline, the downsample to the AO resolution: written once with Highway, compiled for every target; the same operations
// in the same order on every target keep the AO bit-identical across SIMD widths
// (no MulAdd, no approximate reciprocals).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "downsample_pass.cpp"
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
// Checkerboard min/max (depth-aware representative): on even (x + y) the
// nearest covered full-resolution sample of the f x f block is kept, on odd the
// farthest, so both sides of a silhouette survive in the low-resolution buffer.
// Its normal comes with it. f = 1 copies.
void Downsample(const AoFrame& f, int y0, int y1) {
    const DF df;
    const DI di;
    const size_t N = hn::Lanes(df);
    const auto zero = hn::Zero(df);
    const auto fullWMax = hn::Set(di, f.fullW - 1);
    const auto infinity = hn::Set(df, std::numeric_limits<float>::infinity());
    for (int y = y0; y < y1; ++y) {
        for (int x = 0; x < f.w; x += int(N)) {
            const auto lx = hn::Add(hn::Set(di, x), hn::Iota(di, 0));
            const auto parity = hn::And(hn::Add(lx, hn::Set(di, y)), hn::Set(di, 1));
            // factor 1: a single candidate, the choice does not matter. Lanes that keep
            // the farthest compare negated depths (exact), so "better" is one compare
            // for both choices: flipped is -best there, best elsewhere.
            const auto flipSign = hn::BitCast(df, hn::ShiftLeft<31>(parity));
            auto flipped = zero;
            hn::Vec<DI> packed;
            // The same choice, in the same candidate order, as the loop below.
            auto consider = [&](hn::Vec<DF> v) {
                const auto vFlipped = hn::Xor(v, flipSign);
                const auto take = hn::And(v > zero, hn::Or(flipped == zero, vFlipped < flipped));
                flipped = hn::IfThenElse(take, vFlipped, flipped);
                return take;
            };
            if (f.factor == 2 && 2 * (x + int(N)) <= f.fullW) {
                // Factor 2 without gathers: the even and odd columns of each full row.
                packed = hn::Zero(di);
                for (int j = 0; j < 2; ++j) {
                    const size_t rowStart = size_t(std::min(y * 2 + j, f.fullH - 1)) * size_t(f.fullStride) + size_t(2 * x);
                    hn::Vec<DF> even, odd;
                    hn::Vec<DI> nEven, nOdd;
                    hn::LoadInterleaved2(df, f.fullDepth + rowStart, even, odd);
                    hn::LoadInterleaved2(di, reinterpret_cast<const int32_t*>(f.fullNormal) + rowStart, nEven, nOdd);
                    packed = hn::IfThenElse(hn::RebindMask(di, consider(even)), nEven, packed);
                    packed = hn::IfThenElse(hn::RebindMask(di, consider(odd)), nOdd, packed);
                }
            } else {
                auto bestIndex = hn::Zero(di);
                for (int j = 0; j < f.factor; ++j) {
                    const int fy = std::min(y * f.factor + j, f.fullH - 1);
                    for (int i = 0; i < f.factor; ++i) {
                        const auto fx = hn::Min(hn::Add(hn::Mul(lx, hn::Set(di, f.factor)), hn::Set(di, i)), fullWMax);
                        const auto idx = hn::Add(hn::Set(di, fy * f.fullStride), fx);
                        const auto take = consider(hn::GatherIndex(df, f.fullDepth, idx));
                        bestIndex = hn::IfThenElse(hn::RebindMask(di, take), idx, bestIndex);
                    }
                }
                packed = hn::GatherIndex(di, reinterpret_cast<const int32_t*>(f.fullNormal), bestIndex);
            }
            // Lanes past the row end stay background: the blur reads them as taps.
            // |flipped| is the depth taken (> 0), or +0 where none was.
            const auto best = hn::IfThenElseZero(hn::RebindMask(df, lx < hn::Set(di, f.w)), hn::Abs(flipped));
            hn::Store(best, df, row(f.depth, f.stride, y) + x);
            const auto covered = best > zero;
            hn::Store(hn::IfThenElse(covered, best, infinity), df, row(f.occluders, f.stride, y) + x);
            if (hn::AllFalse(df, covered)) {  // background only: zero normals, without decoding
                for (float* plane : {f.nx, f.ny, f.nz}) hn::Store(zero, df, row(plane, f.stride, y) + x);
                continue;
            }
            hn::Vec<DF> nx, ny, nz;
            decodeNormals(packed, &nx, &ny, &nz);
            hn::Store(hn::IfThenElseZero(covered, nx), df, row(f.nx, f.stride, y) + x);
            hn::Store(hn::IfThenElseZero(covered, ny), df, row(f.ny, f.stride, y) + x);
            hn::Store(hn::IfThenElseZero(covered, nz), df, row(f.nz, f.stride, y) + x);
        }
    }
}

}  // namespace HWY_NAMESPACE
}  // namespace obscura::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "core/simd_dispatch.h"

namespace obscura::detail {

HWY_EXPORT(Downsample);

AoRowsFn downsampleKernel(SimdTarget t) { return pickKernel(HWY_DISPATCH_TABLE(Downsample), t); }

}  // namespace obscura::detail
#endif
