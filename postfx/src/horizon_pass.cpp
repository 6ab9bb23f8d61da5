// Pass 2 of the SSAO pipeline for AoMethod::kHorizon: horizon-based AO (GTAO,
// Jimenez et al. 2016, "Practical Realtime Strategies for Accurate Indirect
// Occlusion"), written once with Highway. Same rules as the hemisphere pass: the
// same operations in the same order on every target (no MulAdd, no approximate
// reciprocals, no libm), so the AO is bit-identical across SIMD widths.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "horizon_pass.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>
#include <cmath>

#include "ao_passes.h"
#include "core/portable_math.h"
#include "pass_vectors-inl.h"

HWY_BEFORE_NAMESPACE();
namespace obscura::detail {
namespace HWY_NAMESPACE {

// acos on [-1, 1] from Abramowitz and Stegun 4.4.45 (|error| <= 7e-5 radians,
// far below the estimator's), mirrored for negative x; exactly rounded operations only.
HWY_INLINE hn::Vec<DF> Acos(DF df, hn::Vec<DF> x) {
    const auto ax = hn::Min(hn::Abs(x), hn::Set(df, 1.0f));
    auto p = hn::Set(df, -0.0187293f);
    for (const float c : {0.0742610f, -0.2121144f, 1.5707288f}) p = hn::Add(hn::Mul(p, ax), hn::Set(df, c));
    const auto r = hn::Mul(hn::Sqrt(hn::Sub(hn::Set(df, 1.0f), ax)), p);
    return hn::IfThenElse(x < hn::Zero(df), hn::Sub(hn::Set(df, 3.14159265f), r), r);
}

// One side's arc of the visibility integral for horizon angle h (cos h = c,
// sin h = sinH) and the projected normal's angle n:
//   (cos n + 2 h sin n - cos(2h - n)) / 4, with cos(2h - n) expanded over
//   cos 2h = 2c^2 - 1 and sin 2h = 2 c sin h.
HWY_INLINE hn::Vec<DF> Arc(DF df, hn::Vec<DF> h, hn::Vec<DF> c, hn::Vec<DF> sinH, hn::Vec<DF> cosN, hn::Vec<DF> sinN) {
    const auto two = hn::Set(df, 2.0f);
    const auto cos2h = hn::Sub(hn::Mul(two, hn::Mul(c, c)), hn::Set(df, 1.0f));
    const auto sin2h = hn::Mul(two, hn::Mul(c, sinH));
    const auto cos2hn = hn::Add(hn::Mul(cos2h, cosN), hn::Mul(sin2h, sinN));
    return hn::Mul(hn::Sub(hn::Add(cosN, hn::Mul(hn::Mul(two, h), sinN)), cos2hn), hn::Set(df, 0.25f));
}

// Per pixel and slice: the slice is the plane through the view vector V and a
// screen direction; the normal projected onto it makes angle n with V. Along
// each side, the highest horizon (largest cosine to V) of the solid within the
// radius bounds the visible arc. The depth buffer is read as a height field
// (everything behind a visible surface is solid, as the hemisphere pass
// assumes), clipped to the ball of the radius: a tap's occluding point is where
// its view ray, from its depth on, first lies inside the ball. That finds what
// hides behind near surfaces (the floor under a sphere), and nothing beyond the
// radius occludes (the reference's rays end there too).
// kOrtho: parallel view rays (an orthographic camera): positions do not scale
// with depth, V is +z everywhere and a tap's ray runs straight down -z.
template <bool kOrtho>
void HorizonT(const AoFrame& f, int y0, int y1) {
    const DF df;
    const DI di;
    const hn::RebindToUnsigned<DF> du;
    const size_t N = hn::Lanes(df);
    const auto zero = hn::Zero(df), one = hn::Set(df, 1.0f), half = hn::Set(df, 0.5f);
    const auto tiny = hn::Set(df, 1e-20f);
    // View x and y per unit depth are (pixel centre - where the view axis meets the image) / scale.
    const float scaleX = f.focalX * 0.5f * float(f.w), scaleY = f.focalY * 0.5f * float(f.h);
    const auto invScaleX = hn::Set(df, 1.0f / scaleX), invScaleY = hn::Set(df, 1.0f / scaleY);
    const auto halfW = hn::Set(df, f.centreX), halfH = hn::Set(df, f.centreY);
    const auto radius2 = hn::Set(df, f.radius * f.radius), invRadius = hn::Set(df, 1.0f / f.radius);
    const auto radiusPixels = hn::Set(df, f.radius * scaleY);  // / depth: the radius's length on screen
    const auto widthU = hn::Set(du, uint32_t(f.w)), heightU = hn::Set(du, uint32_t(f.h));
    const auto maxX = hn::Set(df, float(f.w)), maxY = hn::Set(df, float(f.h)), minusOneF = hn::Set(df, -1.0f);
    const auto strideI = hn::Set(di, f.stride), minusOne = hn::Set(di, -1);
    const auto finiteLimit = hn::Set(df, 1e30f);
    const auto biasWorld = hn::Set(df, f.biasWorld);
    // View units per unit depth of the lift below: 0.75 pixel of the full
    // resolution per pixel of the AO's (the downsample's choice within each block
    // adds to the tap's rounding).
    const auto pixelAngle = hn::Set(df, 0.75f * float(f.factor) * 2.0f / (f.focalY * float(f.h)));
    const int slices = f.horizonSlices, steps = f.horizonSteps;
    const auto invSteps = hn::Set(df, 1.0f / float(steps));
    // The tile rank of each lane for the four row phases, padded like AoLaneTables.
    // Ranks nest the other way round from kBayer4: the blur's taps, 2 pixels
    // apart, see the four pixels of one parity class of the tile, and those hold
    // ranks b, b + 4, b + 8, b + 12: slice directions spread over the half turn.
    // Per row phase and lane, the rank's slice directions and tap jitter, loaded
    // rather than gathered (the pattern's period along a row is 4).
    constexpr int kBayer2[2][2] = {{0, 2}, {3, 1}};
    alignas(64) float laneCos[4][kMaxHorizonSlices][kLaneTable], laneSin[4][kMaxHorizonSlices][kLaneTable];
    alignas(64) float laneJitter[4][kLaneTable];
    for (int p = 0; p < 4; ++p)
        for (int j = 0; j < kLaneTable; ++j) {
            const int rank = 4 * kBayer2[(p >> 1) & 1][(j >> 1) & 1] + kBayer2[p & 1][j & 1];
            laneJitter[p][j] = f.stepJitter[rank];
            for (int k = 0; k < slices; ++k) {
                laneCos[p][k][j] = f.sliceCos[k * 16 + rank];
                laneSin[p][k][j] = f.sliceSin[k * 16 + rank];
            }
        }
    for (int y = y0; y < y1; ++y) {
        const auto [d, nxr, nyr, nzr, out] = aoRow(f, y);
        const auto rowY = hn::Set(df, float(y));
        const auto viewY = hn::Mul(hn::Sub(halfH, hn::Add(rowY, half)), invScaleY);
        for (int x = 0; x < f.w; x += int(N)) {
            const auto depth = hn::Load(df, d + x);
            const auto valid = depth > zero;
            if (hn::AllFalse(df, valid)) {
                hn::Store(one, df, out + x);
                continue;
            }
            const auto z = hn::IfThenElse(valid, depth, one);
            const auto colX = hn::ConvertTo(df, hn::Add(hn::Set(di, x), hn::Iota(di, 0)));
            const auto rayX = hn::Mul(hn::Sub(hn::Add(colX, half), halfW), invScaleX);
            hn::Vec<DF> px, py, vx, vy, vz, reach;
            if constexpr (kOrtho) {
                px = rayX;
                py = viewY;
                vx = vy = zero;
                vz = one;
                reach = radiusPixels;
            } else {
                px = hn::Mul(rayX, z);
                py = hn::Mul(viewY, z);
                // V = -P / |P| (view space looks down -z; depth is -P.z).
                // |P| = z len0 with len0 the length of the pixel's ray at unit depth.
                const auto len0 = hn::Sqrt(hn::Add(hn::Add(hn::Mul(rayX, rayX), hn::Mul(viewY, viewY)), one));
                const auto invLen = hn::Div(one, hn::Mul(z, len0));
                vx = hn::Neg(hn::Mul(px, invLen)), vy = hn::Neg(hn::Mul(py, invLen)), vz = hn::Mul(z, invLen);
                reach = hn::Mul(hn::Mul(radiusPixels, len0), invLen);  // radiusPixels / z
            }
            const auto nx = hn::Load(df, nxr + x), ny = hn::Load(df, nyr + x), nz = hn::Load(df, nzr + x);
            const auto nDotV = hn::Add(hn::Add(hn::Mul(nx, vx), hn::Mul(ny, vy)), hn::Mul(nz, vz));
            const int phase = y & 3, lane = x & 3;
            const auto jitter = hn::LoadU(df, laneJitter[phase] + lane);
            // Normal offset: the downsample keeps the nearest or the farthest of each
            // block and a tap reads its nearest pixel, so a tap on an inclined surface
            // lies off it by up to sin(tilt) x that many pixels along the normal. The
            // horizons are measured from E, that far above the surface (as a depth
            // bias it would be the slope times larger on grazing floors, and skip
            // whole walls).
            const auto tilt = hn::Sqrt(hn::Add(hn::Mul(nx, nx), hn::Mul(ny, ny)));
            const auto lift = hn::Add(biasWorld, hn::Mul(kOrtho ? tilt : hn::Mul(tilt, z), pixelAngle));
            const auto ex = hn::Add(px, hn::Mul(nx, lift)), ey = hn::Add(py, hn::Mul(ny, lift));
            const auto ez = hn::Sub(z, hn::Mul(nz, lift));  // a depth: the normal's z points at the camera
            const auto ballC = hn::Sub(hn::Add(hn::Add(hn::Mul(ex, ex), hn::Mul(ey, ey)), hn::Mul(ez, ez)), radius2);
            auto occlusion = zero, open = zero;
            auto raised = hn::FirstN(df, 0);  // any horizon above the lowest one
            for (int j = 0; j < slices; ++j) {
                const auto dirX = hn::LoadU(df, laneCos[phase][j] + lane), dirY = hn::LoadU(df, laneSin[phase][j] + lane);
                // The slice's direction made orthogonal to V (|o|^2 = 1 - (d.V)^2 for a
                // unit d), its axis o x V (as long), and the normal projected onto the
                // slice plane; pn.V = N.V and o.pn = o.N since the axis is orthogonal to both.
                const auto dv = hn::Add(hn::Mul(dirX, vx), hn::Mul(dirY, vy));
                const auto invOrtho2 = hn::Div(one, hn::Max(hn::Sub(one, hn::Mul(dv, dv)), hn::Set(df, 1e-6f)));
                const auto ox = hn::Sub(dirX, hn::Mul(dv, vx)), oy = hn::Sub(dirY, hn::Mul(dv, vy)), oz = hn::Neg(hn::Mul(dv, vz));
                const auto ax = hn::Sub(hn::Mul(oy, vz), hn::Mul(oz, vy));
                const auto ay = hn::Sub(hn::Mul(oz, vx), hn::Mul(ox, vz));
                const auto az = hn::Sub(hn::Mul(ox, vy), hn::Mul(oy, vx));
                const auto along = hn::Mul(hn::Add(hn::Add(hn::Mul(nx, ax), hn::Mul(ny, ay)), hn::Mul(nz, az)), invOrtho2);
                const auto pnx = hn::Sub(nx, hn::Mul(ax, along)), pny = hn::Sub(ny, hn::Mul(ay, along)),
                           pnz = hn::Sub(nz, hn::Mul(az, along));
                const auto pLen = hn::Sqrt(hn::Add(hn::Add(hn::Mul(pnx, pnx), hn::Mul(pny, pny)), hn::Mul(pnz, pnz)));
                const auto cosN = hn::Min(hn::Max(hn::Div(nDotV, hn::Max(pLen, tiny)), zero), one);
                const auto towardDir = hn::Add(hn::Add(hn::Mul(ox, nx), hn::Mul(oy, ny)), hn::Mul(oz, nz)) < zero;
                const auto sinNAbs = hn::Sqrt(hn::Sub(one, hn::Mul(cosN, cosN)));
                const auto sinN = hn::IfThenElse(towardDir, hn::Neg(sinNAbs), sinNAbs);
                // Lowest horizons the hemisphere allows: cos(n + pi/2) along +dir, cos(n - pi/2) along -dir.
                const auto lowPos = hn::Neg(sinN), lowNeg = sinN;
                auto horizonPos = lowPos, horizonNeg = lowNeg;
                for (int i = 0; i < steps; ++i) {
                    // Taps evenly spread over the radius (the horizon within a sharp radius
                    // is often set near its end), at least a pixel out.
                    const auto offset = hn::Add(hn::Mul(hn::Mul(hn::Add(hn::Set(df, float(i)), jitter), invSteps), reach), one);
                    // Screen y grows downwards, view y upwards.
                    const auto stepX = hn::Mul(dirX, offset), stepY = hn::Neg(hn::Mul(dirY, offset));
                    for (int side = 0; side < 2; ++side) {
                        const auto sx = side == 0 ? hn::Add(colX, stepX) : hn::Sub(colX, stepX);
                        const auto sy = side == 0 ? hn::Add(rowY, stepY) : hn::Sub(rowY, stepY);
                        // Nearest pixel, clamped first so the conversion stays in range;
                        // -1 and the size itself fail the unsigned bounds test.
                        const auto fx = hn::Round(hn::Min(hn::Max(sx, minusOneF), maxX));
                        const auto fy = hn::Round(hn::Min(hn::Max(sy, minusOneF), maxY));
                        const auto ix = hn::ConvertTo(di, fx), iy = hn::ConvertTo(di, fy);
                        const auto onScreen = hn::And(hn::BitCast(du, ix) < widthU, hn::BitCast(du, iy) < heightU);
                        const auto index = hn::IfThenElse(hn::RebindMask(di, onScreen), hn::Add(hn::Mul(iy, strideI), ix), minusOne);
                        // Background and off-screen taps read +inf: no occluder there.
                        const auto tapDepth = hn::GatherIndex(df, f.occluders, index);
                        const auto covered = tapDepth < finiteLimit;
                        const auto zs = hn::IfThenElse(covered, tapDepth, z);
                        // The tap's view ray at its exact position on the slice's line, points
                        // t (rx, ry, -1) (at the pixel's centre it would leave the slice plane,
                        // and near taps would raise a plane's horizon above the plane), against
                        // the ball |p - E| = radius: a t^2 - 2 b t + c = 0. Everything below is
                        // scaled by a > 0 (ta = t a), which changes neither the cosine nor a sign:
                        // no division for t.
                        const auto rx = hn::Mul(hn::Sub(hn::Add(sx, half), halfW), invScaleX);
                        const auto ry = hn::Mul(hn::Sub(halfH, hn::Add(sy, half)), invScaleY);
                        // Orthographic: the ray (rx, ry, -t), a = 1 and b = ez, and the ball's
                        // constant term from the ray's own offset to E.
                        hn::Vec<DF> a, b, c, rayToEx, rayToEy;
                        if constexpr (kOrtho) {
                            a = one;
                            b = ez;
                            rayToEx = hn::Sub(rx, ex), rayToEy = hn::Sub(ry, ey);
                            c = hn::Sub(hn::Add(hn::Add(hn::Mul(rayToEx, rayToEx), hn::Mul(rayToEy, rayToEy)), hn::Mul(ez, ez)), radius2);
                        } else {
                            a = hn::Add(hn::Add(hn::Mul(rx, rx), hn::Mul(ry, ry)), one);
                            b = hn::Add(hn::Add(hn::Mul(rx, ex), hn::Mul(ry, ey)), ez);
                            c = ballC;
                        }
                        const auto disc = hn::Sub(hn::Mul(b, b), hn::Mul(a, c));
                        const auto root = hn::Sqrt(hn::Max(disc, zero));
                        const auto enterA = hn::Sub(b, root), zsA = hn::Mul(zs, a);
                        const auto ta = hn::Max(zsA, enterA);
                        const auto inBall = hn::And(covered, hn::And(disc >= zero, ta <= hn::Add(b, root)));
                        hn::Vec<DF> dx, dy;
                        if constexpr (kOrtho) {
                            dx = rayToEx, dy = rayToEy;
                        } else {
                            dx = hn::Sub(hn::Mul(rx, ta), hn::Mul(ex, a)), dy = hn::Sub(hn::Mul(ry, ta), hn::Mul(ey, a));
                        }
                        const auto dz = hn::Sub(hn::Mul(ez, a), ta);
                        // Only a point above the tangent plane can occlude; one below it would, past
                        // -V, read as a high horizon of the wrong side (grazing floors).
                        const auto above = hn::Add(hn::Add(hn::Mul(dx, nx), hn::Mul(dy, ny)), hn::Mul(dz, nz)) > zero;
                        const auto dist = hn::Sqrt(hn::Max(hn::Add(hn::Add(hn::Mul(dx, dx), hn::Mul(dy, dy)), hn::Mul(dz, dz)), tiny));
                        const auto cosH = hn::Div(hn::Add(hn::Add(hn::Mul(dx, vx), hn::Mul(dy, vy)), hn::Mul(dz, vz)), dist);
                        // Solid assumed behind a surface far in front of the receiver fades
                        // as (radius / gap)^2, the hemisphere pass's range check (no halos
                        // behind near silhouettes); a surface inside the ball counts fully.
                        const auto ramp = hn::Min(hn::Max(hn::Sub(hn::Set(df, 2.0f), hn::Mul(hn::Sub(z, zs), invRadius)), zero), one);
                        const auto weight = hn::IfThenElse(zsA < enterA, ramp, one);
                        const auto low = side == 0 ? lowPos : lowNeg;
                        const auto candidate = hn::Add(low, hn::Mul(hn::Sub(cosH, low), weight));
                        const auto counts = hn::And(hn::And(inBall, above), candidate > low);
                        raised = hn::Or(raised, counts);
                        if (side == 0) horizonPos = hn::IfThenElse(counts, hn::Max(horizonPos, candidate), horizonPos);
                        else horizonNeg = hn::IfThenElse(counts, hn::Max(horizonNeg, candidate), horizonNeg);
                    }
                }
                // h along +dir is acos(horizonPos), along -dir -acos(horizonNeg).
                const auto hPos = Acos(df, horizonPos), hNeg = hn::Neg(Acos(df, horizonNeg));
                const auto sinPos = hn::Sqrt(hn::Max(hn::Sub(one, hn::Mul(horizonPos, horizonPos)), zero));
                const auto sinNeg = hn::Neg(hn::Sqrt(hn::Max(hn::Sub(one, hn::Mul(horizonNeg, horizonNeg)), zero)));
                const auto arcs = hn::Add(Arc(df, hPos, horizonPos, sinPos, cosN, sinN), Arc(df, hNeg, horizonNeg, sinNeg, cosN, sinN));
                // Slice directions are spread evenly on the screen, not around V: off
                // the image centre each slice stands for dpsi/dphi = Vz / (1 - (d.V)^2)
                // of the angle around V.
                const auto sliceWeight = hn::Mul(vz, invOrtho2);
                // The slice's occluded part: the same slice unoccluded, cos n + n sin n
                // (the arcs at n -/+ pi/2), less the arcs.
                const auto n = hn::IfThenElse(towardDir, hn::Neg(Acos(df, cosN)), Acos(df, cosN));
                const auto occluded = hn::Sub(hn::Add(cosN, hn::Mul(n, sinN)), arcs);
                const auto w = hn::Mul(pLen, sliceWeight);
                occlusion = hn::Add(occlusion, hn::Mul(w, occluded));
                open = hn::Add(open, hn::Mul(w, hn::Add(cosN, hn::Mul(n, sinN))));
            }
            // The occluded part relative to the same slices unoccluded: a few slices'
            // visibility alone would be off by up to some 20% on a tilted open plane
            // (their mean over all directions is 1, not each). The ratio is exactly 0
            // where no horizon rose; the one added to the denominator per slice keeps
            // a slice nearly orthogonal to the normal (its weight near 0) from
            // deciding a pixel alone (dark specks beside silhouettes at small sizes).
            const auto occludedFraction = hn::Div(occlusion, hn::Add(open, hn::Set(df, float(slices))));
            const auto visibility = hn::IfThenElse(raised, hn::Sub(one, occludedFraction), one);
            auto ao = hn::Min(hn::Max(hn::Sub(one, hn::Mul(hn::Set(df, f.intensity), hn::Sub(one, visibility))), zero), one);
            if (f.power == 1.5f) ao = hn::Mul(ao, hn::Sqrt(ao));
            ao = hn::IfThenElse(valid, ao, one);
            hn::Store(ao, df, out + x);
        }
        if (f.power != 1.0f && f.power != 1.5f)
            for (int x = 0; x < f.w; ++x) out[x] = portable::pow(out[x], f.power);
    }
}

void Horizon(const AoFrame& f, int y0, int y1) {
    if (f.orthographic) HorizonT<true>(f, y0, y1);
    else HorizonT<false>(f, y0, y1);
}

}  // namespace HWY_NAMESPACE
}  // namespace obscura::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "core/simd_dispatch.h"

namespace obscura::detail {

HWY_EXPORT(Horizon);

AoRowsFn horizonKernel(SimdTarget t) { return pickKernel(HWY_DISPATCH_TABLE(Horizon), t); }

}  // namespace obscura::detail
#endif
