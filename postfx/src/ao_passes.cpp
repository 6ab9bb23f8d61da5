// SSAO passes (the blur's are in blur_passes.cpp): written once with Highway, compiled for every target. The same
// operations in the same order on every target keep the AO bit-identical
// across SIMD widths (no MulAdd, no approximate reciprocals).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "ao_passes.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "ao_passes.h"
#include "core/octahedral-inl.h"

HWY_BEFORE_NAMESPACE();
namespace obscura::detail {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using DF = hn::ScalableTag<float>;
using DI = hn::RebindToSigned<DF>;

HWY_INLINE void decodeNormals(hn::Vec<DI> packed, hn::Vec<DF>* nx, hn::Vec<DF>* ny, hn::Vec<DF>* nz) {
    decodeOctahedralNormals(DF(), packed, nx, ny, nz);
}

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


// Projection without per-sample constants: with pixel units folded into the
// offsets, the sample's pixel coordinates less half a pixel are
//   u - 1/2 = W/2 - 1/2 + (xs + ox') / z',  v - 1/2 = H/2 - 1/2 - (ys + oy') / z',
// with xs = (x + 1/2 - W/2) d, ys = (H/2 - y - 1/2) d, z' = d - oz' and the kernel
// offset o' scaled by radius * focal * W/2 (x) and radius * focal * H/2 (y)
// (the view-space projection of P + radius * offset, rearranged). Over the common
// denominator the centre terms cancel to x d and y d:
//   u - 1/2 = (x d + px') / z',  px = ox - (W/2 - 1/2) oz,
//   v - 1/2 = (y d - py') / z',  py = oy + (H/2 - 1/2) oz,
// and since p is linear in o, flipping o flips p: one addition fewer per axis.
// The flip test uses the normal divided by the same scales, so its sign is
// that of dot(offset, normal).
// The kernel's noise kind and the flip are template arguments: branches on
// them inside the sample loop cost instructions on every sample.
template <bool kTiled, bool kFlip>
void AoT(const AoFrame& f, int y0, int y1) {
    const DF df;
    const DI di;
    const size_t N = hn::Lanes(df);
    const auto zero = hn::Zero(df), one = hn::Set(df, 1.0f);
    const auto radius = hn::Set(df, f.radius), biasWorld = hn::Set(df, f.biasWorld);
    const auto radiusOrTiny = hn::Set(df, std::max(f.radius, 1e-6f));
    const auto pixelAngle = hn::Set(df, 0.75f * 2.0f / (f.focalY * float(f.h)));  // view units per unit depth
    // Pixel coordinates less half a pixel, so that rounding to nearest picks the
    // pixel the sample falls in (exact integers, where the two could differ, pick
    // by round-half-even). Rounding by adding 1.5 * 2^23 and subtracting its bits
    // is exact for |x| < 2^22 and, beyond, monotonic in x, so "0 <= k < w" as an
    // unsigned compare also rejects huge, infinite and NaN coordinates. Cheaper
    // than two checked float-to-int conversions and four float compares.
    const hn::RebindToUnsigned<DF> du;
    const float originU = 0.5f * float(f.w) - 0.5f, originV = 0.5f * float(f.h) - 0.5f;
    const auto magic = hn::Set(df, 12582912.0f);
    const auto magicBits = hn::Set(di, 0x4B400000);
    const auto widthU = hn::Set(du, uint32_t(f.w)), heightU = hn::Set(du, uint32_t(f.h));
    const int numSamples = f.numSamples;
    constexpr bool flip = kFlip;
    const float scaleX = f.radius * f.focalX * 0.5f * float(f.w), scaleY = f.radius * f.focalY * 0.5f * float(f.h);
    const auto invScaleX = hn::Set(df, 1.0f / scaleX), invScaleY = hn::Set(df, 1.0f / scaleY), invRadius = hn::Set(df, 1.0f / f.radius);
    const auto strideI = hn::Set(di, f.stride), minusOne = hn::Set(di, -1);
    const auto magicIndexBias = hn::Set(di, int32_t(uint32_t(0x4B400000) * uint32_t(f.stride + 1)));
    const auto signBit = hn::BitCast(df, hn::Set(di, int32_t(0x80000000u)));
    const auto tiny = hn::Set(df, 1e-6f);
    // Per sample: the scaled depth offset (the 4x4 tile's rotated offsets are
    // in f.laneTables, built per frame by buildAoLaneTables with these values).
    alignas(64) float offZ[kMaxAoSamples], projZX[kMaxAoSamples], projZY[kMaxAoSamples];
    float maxOffZ = 0.0f;
    for (int k = 0; k < f.numSamples; ++k) {
        offZ[k] = f.radius * f.kernel[3 * k + 2];
        projZX[k] = originU * offZ[k];
        projZY[k] = originV * offZ[k];
        maxOffZ = std::max(maxOffZ, std::fabs(offZ[k]));
    }
    // Beyond this depth every sample point, flipped or not, is in front of the
    // camera (depth - |oz| > tiny with a factor-2 margin for the rounding).
    const auto inFrontDepth = hn::Set(df, 2.0f * (maxOffZ + 1e-6f));
    // The largest horizontal and vertical offsets, in the scaled units of xs, ys
    // (a rotation about the view axis keeps |(kx, ky)|).
    float maxKernelXY = 0.0f;
    for (int k = 0; k < f.numSamples; ++k)
        maxKernelXY = std::max(maxKernelXY, std::sqrt(f.kernel[3 * k] * f.kernel[3 * k] + f.kernel[3 * k + 1] * f.kernel[3 * k + 1]));
    const float maxOffX = std::fabs(scaleX) * maxKernelXY * 1.001f, maxOffY = std::fabs(scaleY) * maxKernelXY * 1.001f;
    constexpr bool tiled = kTiled;
    // Row by row over the band: a band's taps fit in L2, and a gather costs
    // the same from L1 and L2 on the CPUs measured.
    for (int y = y0; y < y1; ++y) {
        const float* d = row(f.depth, f.stride, y);
        const float* nxr = row(f.nx, f.stride, y);
        const float* nyr = row(f.ny, f.stride, y);
        const float* nzr = row(f.nz, f.stride, y);
        float* out = row(f.aoRaw, f.stride, y);
        const auto rowY = hn::Set(df, float(y));
        const float cy = 0.5f * float(f.h) - (float(y) + 0.5f);
        const float(*projX)[kLaneTable] = tiled ? f.laneTables->projX[y & 3] : nullptr;
        const float(*projY)[kLaneTable] = tiled ? f.laneTables->projY[y & 3] : nullptr;
        for (int x = 0; x < f.w; x += int(N)) {
            const auto depth = hn::Load(df, d + x);
            const auto valid = depth > zero;
            if (hn::AllFalse(df, valid)) {  // background only (sky): AO 1, as the end of the loop sets it
                hn::Store(one, df, out + x);
                continue;
            }
            const auto xi = hn::Add(hn::Set(di, x), hn::Iota(di, 0));
            const auto xd = hn::Mul(hn::ConvertTo(df, xi), depth), yd = hn::Mul(rowY, depth);
            const auto nx = hn::Load(df, nxr + x), ny = hn::Load(df, nyr + x), nz = hn::Load(df, nzr + x);
            const auto snx = hn::Mul(nx, invScaleX), sny = hn::Mul(ny, invScaleY), snz = hn::Mul(nz, invRadius);
            // The flip's dot product from the projection offsets: with ox = px +
            // originU oz and oy = py - originV oz, dot(o, n') = px n'x + py n'y + oz
            // (originU n'x - originV n'y + n'z), so the tiled kernel loads neither ox
            // nor oy (its gathers already keep the load ports busy). Only the sign
            // is used, and it differs from the direct product's only where the
            // offset is within rounding of the tangent plane.
            const auto snzProj = hn::Add(hn::Sub(hn::Mul(hn::Set(df, originU), snx), hn::Mul(hn::Set(df, originV), sny)), snz);

            // Kernel rotation about the view axis, per pixel, for the noise kinds
            // that are not periodic along the row.
            hn::Vec<DF> cX = zero, sX = zero, cY = zero, sY = zero;
            if constexpr (!tiled) {
                hn::Vec<DI> rot;
                if (f.noise == AoNoise::kIgn) {
                    // Jimenez 2014: fract(52.9829189 * fract(0.06711056 x + 0.00583715 y)).
                    const auto fx = hn::ConvertTo(df, xi);
                    // Jimenez's per-frame variant: offset the pixel position by 5.588238 per frame.
                    const float frameOffset = 5.588238f * float(f.frameIndex & 63u);
                    const auto inner = hn::Add(hn::Mul(hn::Add(fx, hn::Set(df, frameOffset)), hn::Set(df, 0.06711056f)),
                                               hn::Set(df, 0.00583715f * (float(y) + frameOffset)));
                    const auto fr = hn::Sub(inner, hn::Floor(inner));
                    const auto outer = hn::Mul(fr, hn::Set(df, 52.9829189f));
                    const auto ign = hn::Sub(outer, hn::Floor(outer));
                    rot = hn::And(hn::ConvertTo(di, hn::Mul(ign, hn::Set(df, float(kNumRotations)))), hn::Set(di, kNumRotations - 1));
                } else {
                    rot = hn::Zero(di);
                }
                const auto c = hn::GatherIndex(df, f.rotCos, rot), s = hn::GatherIndex(df, f.rotSin, rot);
                cX = hn::Mul(c, hn::Set(df, scaleX));
                sX = hn::Mul(s, hn::Set(df, scaleX));
                cY = hn::Mul(c, hn::Set(df, scaleY));
                sY = hn::Mul(s, hn::Set(df, scaleY));
            }

            // Slope-scaled bias: the depth buffer is read at the nearest pixel, so
            // on a surface inclined to the view a sample can read the surface up to
            // ~0.75 pixel away; the depth change over that distance must not count
            // as occlusion (grazing floors otherwise self-occlude at small radii).
            const auto tangent = hn::Sqrt(hn::Add(hn::Mul(nx, nx), hn::Mul(ny, ny)));
            const auto slope = hn::Min(hn::Div(tangent, hn::Max(nz, hn::Set(df, 0.05f))), hn::Set(df, 20.0f));
            const auto bias = hn::Add(biasWorld, hn::Mul(hn::Mul(slope, depth), pixelAngle));

            // Mode 1: every lane's sample points all lie in front of the camera (and
            // the pixel is covered); mode 2: and they all project inside the image.
            // The tests that cannot fail drop out of the loop (same values).
            auto sampleLoop = [&](auto modeTag, hn::Vec<DF>* occlusionOut, hn::Vec<DF>* countOut) {
                constexpr bool kAllInFront = decltype(modeTag)::value >= 1;
                constexpr bool kAllOnScreen = decltype(modeTag)::value >= 2;
                auto occlusion = zero, count = zero;
                for (int k = 0; k < numSamples; ++k) {
                    hn::Vec<DF> ox, oy, px, py;
                    if constexpr (tiled) {
                        px = hn::LoadU(df, projX[k] + (x & 3));
                        py = hn::LoadU(df, projY[k] + (x & 3));
                    } else {
                        const auto kx = hn::Set(df, f.kernel[3 * k]), ky = hn::Set(df, f.kernel[3 * k + 1]);
                        ox = hn::Sub(hn::Mul(cX, kx), hn::Mul(sX, ky));
                        oy = hn::Add(hn::Mul(sY, kx), hn::Mul(cY, ky));
                        px = hn::Sub(ox, hn::Set(df, projZX[k]));
                        py = hn::Add(oy, hn::Set(df, projZY[k]));
                    }
                    auto oz = hn::Set(df, offZ[k]);
                    if constexpr (flip) {
                        const auto dotn = tiled ? hn::Add(hn::Add(hn::Mul(px, snx), hn::Mul(py, sny)), hn::Mul(oz, snzProj))
                                                : hn::Add(hn::Add(hn::Mul(ox, snx), hn::Mul(oy, sny)), hn::Mul(oz, snz));
                        // Negation by copying the dot product's sign bit onto the offset: the
                        // same values as IfThenElse(dot < 0, Neg(o), o), in fewer operations.
                        const auto flipBits = hn::And(dotn, signBit);  // -0 flips too: harmless
                        px = hn::Xor(px, flipBits);
                        py = hn::Xor(py, flipBits);
                        oz = hn::Xor(oz, flipBits);
                    }
                    // depth - oz is exactly -(-depth + oz): rounding is symmetric in sign.
                    const auto sampleDepth = hn::Sub(depth, oz);
                    hn::Vec<DF> invZ;
                    hn::Mask<DF> inFront;
                    if constexpr (kAllInFront) {
                        invZ = hn::Div(one, sampleDepth);
                    } else {
                        inFront = sampleDepth > tiny;
                        invZ = hn::Div(one, hn::IfThenElse(inFront, sampleDepth, one));
                    }
                    const auto u = hn::Mul(hn::Add(xd, px), invZ);
                    const auto v = hn::Mul(hn::Sub(yd, py), invZ);
                    hn::Vec<DI> index;
                    hn::Mask<DF> inside;
                    if constexpr (kAllOnScreen) {
                        // (iv' - m) stride + (iu' - m) with the bias m of both folded into one
                        // constant: the same index (int32 arithmetic wraps alike).
                        index = hn::Add(hn::Mul(hn::BitCast(di, hn::Add(v, magic)), strideI),
                                        hn::Sub(hn::BitCast(di, hn::Add(u, magic)), magicIndexBias));
                    } else {
                        const auto iu = hn::Sub(hn::BitCast(di, hn::Add(u, magic)), magicBits);
                        const auto iv = hn::Sub(hn::BitCast(di, hn::Add(v, magic)), magicBits);
                        const auto onScreen = hn::And(hn::BitCast(du, iu) < widthU, hn::BitCast(du, iv) < heightU);
                        if constexpr (kAllInFront) {
                            inside = hn::RebindMask(df, onScreen);
                        } else {
                            inside = hn::And(hn::RebindMask(df, onScreen), hn::And(inFront, valid));
                        }
                        // Rejected samples read x = -1 of row 0: the row margin's +inf,
                        // which the test below never counts as an occluder.
                        index = hn::IfThenElse(hn::RebindMask(di, inside), hn::Add(hn::Mul(iv, strideI), iu), minusOne);
                    }
                    // The pass's cost is this gather and the arithmetic around it;
                    // the ways around it that were tried are in docs/performance.md.
                    const auto scene = hn::GatherIndex(df, f.occluders, index);
                    // Occluded: a covered surface lies in front of the sample point (by more than
                    // the bias); background reads +inf, in front of nothing.
                    const auto occluded = scene < hn::Sub(sampleDepth, bias);
                    // Range check (no halos): occluders far in front of the receiver fade
                    // out as (radius / gap)^2, the inverse-square law of the solid angle a
                    // fixed-size occluder subtends, 1 up to the radius.
                    // t = min(radius / max(gap, tiny), 1), written as radius / max(gap,
                    // max(radius, tiny)): the same values (exactly 1 where gap < radius),
                    // one operation fewer. The gap is signed, depth - scene: only occluded
                    // lanes count, and an occluder behind the receiver is one in front of a
                    // sample at most radius behind it (|oz| <= radius, bias >= 0), so there
                    // |gap| < radius (give or take a rounding) and t = 1 either way: no Abs.
                    const auto t = hn::Div(radius, hn::Max(hn::Sub(depth, scene), radiusOrTiny));
                    // t^2 rather than smoothstep(t): cheaper, and closer to the
                    // ray-traced reference (docs/ao-sweep.md).
                    const auto smooth = hn::Mul(t, t);
                    occlusion = hn::IfThenElse(occluded, hn::Add(occlusion, smooth), occlusion);  // a masked add
                    if constexpr (!kAllOnScreen) count = hn::IfThenElse(inside, hn::Add(count, one), count);  // a masked add
                }
                if constexpr (kAllOnScreen) count = hn::Set(df, float(numSamples));
                *occlusionOut = occlusion;
                *countOut = count;
            };
            hn::Vec<DF> occlusion, count;
            if (hn::AllTrue(df, depth > inFrontDepth)) {
                // |u - (x + 1/2)| = |cx oz' + ox'| / z' <= (|cx| m + Ox) / (d - m), with
                // cx = x + 1/2 - W/2, m = max |oz| and Ox = max |ox| (likewise for v):
                // when that reach, padded by 0.1% and a pixel, stays inside the image,
                // every sample does.
                const auto invReach = hn::Div(hn::Set(df, 1.001f), hn::Sub(depth, hn::Set(df, maxOffZ)));
                const auto cx = hn::Sub(hn::Add(hn::ConvertTo(df, xi), hn::Set(df, 0.5f)), hn::Set(df, 0.5f * float(f.w)));
                const auto reachX = hn::Add(hn::Mul(hn::Add(hn::Mul(hn::Abs(cx), hn::Set(df, maxOffZ)), hn::Set(df, maxOffX)), invReach), one);
                const auto reachY = hn::Add(hn::Mul(hn::Add(hn::Set(df, std::fabs(cy) * maxOffZ), hn::Set(df, maxOffY)), invReach), one);
                const auto px0 = hn::Add(hn::ConvertTo(df, xi), hn::Set(df, 0.5f));
                const auto py0 = hn::Set(df, float(y) + 0.5f);
                // Depths beyond 1e30 (or infinite) stay on the checked path: x d must
                // stay finite there, since nothing would catch an overflowed index.
                const auto fits = hn::And(hn::And(hn::And(hn::Sub(px0, reachX) >= one, hn::Add(px0, reachX) <= hn::Set(df, float(f.w) - 1.0f)),
                                                  hn::And(hn::Sub(py0, reachY) >= one, hn::Add(py0, reachY) <= hn::Set(df, float(f.h) - 1.0f))),
                                          depth < hn::Set(df, 1e30f));
                if (hn::AllTrue(df, fits)) {
                    sampleLoop(std::integral_constant<int, 2>(), &occlusion, &count);
                } else {
                    sampleLoop(std::integral_constant<int, 1>(), &occlusion, &count);
                }
            } else {
                sampleLoop(std::integral_constant<int, 0>(), &occlusion, &count);
            }
            const auto frac = hn::Div(occlusion, hn::Max(count, one));
            auto ao = hn::Min(hn::Max(hn::Sub(one, hn::Mul(hn::Set(df, f.intensity), frac)), zero), one);
            // The default contrast exactly, without libm: AO^1.5 as AO * sqrt(AO).
            if (f.power == 1.5f) ao = hn::Mul(ao, hn::Sqrt(ao));
            ao = hn::IfThenElse(valid, ao, one);
            hn::Store(ao, df, out + x);
        }
        if (f.power != 1.0f && f.power != 1.5f)
            for (int x = 0; x < f.w; ++x) out[x] = std::pow(out[x], f.power);
    }
}

void Ao(const AoFrame& f, int y0, int y1) {
    const bool tiled = f.noise == AoNoise::kTile4;
    if (tiled && f.flip) AoT<true, true>(f, y0, y1);
    else if (tiled) AoT<true, false>(f, y0, y1);
    else if (f.flip) AoT<false, true>(f, y0, y1);
    else AoT<false, false>(f, y0, y1);
}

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
// similarity (dot^8); when every weight vanishes, the sample nearest in depth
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

// The operations of AoT's per-sample constants, in its order (same bits).
void buildAoLaneTables(const AoFrame& f, AoLaneTables* out) {
    const float originU = 0.5f * float(f.w) - 0.5f, originV = 0.5f * float(f.h) - 0.5f;
    const float scaleX = f.radius * f.focalX * 0.5f * float(f.w), scaleY = f.radius * f.focalY * 0.5f * float(f.h);
    // Per frame, the tile shifts by an odd step so 16 frames visit all 16 rotations,
    // and the quarter-step offset interleaves a second set of 16 between them.
    const uint32_t shift = f.frameIndex * 7u, sub = (f.frameIndex >> 4) & 3u;
    for (int phase = 0; phase < 4; ++phase) {
        float c[4], sn[4];
        for (int p = 0; p < 4; ++p) {
            const int rot = int(((uint32_t(kBayer4[phase * 4 + p]) + shift) & 15u) * (kNumRotations / 16) + sub);
            c[p] = f.rotCos[rot];
            sn[p] = f.rotSin[rot];
        }
        for (int k = 0; k < f.numSamples; ++k) {
            const float offZ = f.radius * f.kernel[3 * k + 2];
            const float projZX = originU * offZ, projZY = originV * offZ;
            const float kx = f.kernel[3 * k], ky = f.kernel[3 * k + 1];
            for (int j = 0; j < kLaneTable; ++j) {
                const int p = j & 3;
                const float laneX = (c[p] * scaleX) * kx - (sn[p] * scaleX) * ky;
                const float laneY = (sn[p] * scaleY) * kx + (c[p] * scaleY) * ky;
                out->projX[phase][k][j] = laneX - projZX;
                out->projY[phase][k][j] = laneY + projZY;
            }
        }
    }
}

HWY_EXPORT(Downsample);
HWY_EXPORT(Ao);
HWY_EXPORT(Upsample);

AoKernels aoKernels(SimdTarget t) {
    return {pickKernel(HWY_DISPATCH_TABLE(Downsample), t), pickKernel(HWY_DISPATCH_TABLE(Ao), t),
            blurHKernel(t), blurVKernel(t),
            pickKernel(HWY_DISPATCH_TABLE(Upsample), t)};
}

}  // namespace obscura::detail
#endif
