// Pass 2 of the SSAO pipeline, the AO itself: written once with Highway, compiled for every target; the same operations
// in the same order on every target keep the AO bit-identical across SIMD widths
// (no MulAdd, no approximate reciprocals).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "ao_pass.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "ao_passes.h"
#include "core/portable_math.h"
#include "pass_vectors-inl.h"

HWY_BEFORE_NAMESPACE();
namespace obscura::detail {
namespace HWY_NAMESPACE {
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
// One function on purpose: the frame's constants and each pixel vector's
// values stay in registers across the sample loop, which is compiled in three
// modes; split, they would travel as some twenty vector parameters (scalable
// vectors cannot be struct members).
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
    const float originU = f.centreX - 0.5f, originV = f.centreY - 0.5f;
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
        const auto [d, nxr, nyr, nzr, out] = aoRow(f, y);
        const auto rowY = hn::Set(df, float(y));
        const float cy = f.centreY - (float(y) + 0.5f);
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
                const auto cx = hn::Sub(hn::Add(hn::ConvertTo(df, xi), hn::Set(df, 0.5f)), hn::Set(df, f.centreX));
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
            for (int x = 0; x < f.w; ++x) out[x] = portable::pow(out[x], f.power);
    }
}

void Ao(const AoFrame& f, int y0, int y1) {
    const bool tiled = f.noise == AoNoise::kTile4;
    if (tiled && f.flip) AoT<true, true>(f, y0, y1);
    else if (tiled) AoT<true, false>(f, y0, y1);
    else if (f.flip) AoT<false, true>(f, y0, y1);
    else AoT<false, false>(f, y0, y1);
}

}  // namespace HWY_NAMESPACE
}  // namespace obscura::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "core/simd_dispatch.h"

namespace obscura::detail {

// The operations of AoT's per-sample constants, in its order (same bits).
void buildAoLaneTables(const AoFrame& f, AoLaneTables* out) {
    const float originU = f.centreX - 0.5f, originV = f.centreY - 0.5f;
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


HWY_EXPORT(Ao);

AoRowsFn aoKernel(SimdTarget t) { return pickKernel(HWY_DISPATCH_TABLE(Ao), t); }

}  // namespace obscura::detail
#endif
