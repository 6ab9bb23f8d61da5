// Vertex processing, written once with Highway: 16 vertices per AVX-512 vector.
// The clip test uses the planes of setup.cpp's planeDistance, and the projection
// is its project(), operation for operation, so a clipped triangle's kept
// vertices (projected there) land on the same snapped positions as its unclipped
// neighbours' (projected here).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "vertex_kernel.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>
#include <cstddef>
#include <cstring>

#include "vertex_kernel.h"

HWY_BEFORE_NAMESPACE();
namespace obscura::detail {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using DF = hn::CappedTag<float, 16>;
using DI = hn::RebindToSigned<DF>;
using DU = hn::RebindToUnsigned<DF>;

// PostVertex as 8 consecutive 32-bit fields, in declaration order.
constexpr size_t kFields = sizeof(PostVertex) / 4;
static_assert(sizeof(PostVertex) == 8 * 4, "PostVertex must be 8 packed 32-bit fields");
static_assert(offsetof(PostVertex, invW) == 8 && offsetof(PostVertex, outcode) == 6 * 4,
              "PostVertex field order changed: update the field indices below");

// One vector of vertices from pos/nrm/uvs; the first `lanes` are real (the
// rest of a short tail is padding that is computed and not written).
HWY_INLINE void transformGroup(const VertexBatch& b, const ViewportParams& vp, const float* pos, const float* nrm,
                               const float* uvs, size_t lanes, PostVertex* out, float* uvOut) {
    const DF df;
    const DI di;
    const DU du;
    using VF = hn::Vec<DF>;
    VF px, py, pz;
    hn::LoadInterleaved3(df, pos, px, py, pz);
    const float* m = b.clipFromObject;
    // glm's mat4 * vec4 with w = 1: (m0 x + m1 y) + (m2 z + m3), m3 * 1 being exact.
    auto row4 = [&](int r) {
        const auto a = hn::Add(hn::Mul(hn::Set(df, m[0 + r]), px), hn::Mul(hn::Set(df, m[4 + r]), py));
        return hn::Add(a, hn::Add(hn::Mul(hn::Set(df, m[8 + r]), pz), hn::Set(df, m[12 + r])));
    };
    const VF cx = row4(0), cy = row4(1), cz = row4(2), cw = row4(3);
    const auto zero = hn::Zero(df);
    VF nx = zero, ny = zero, nz = zero;
    if (nrm) {
        VF ix, iy, iz;
        hn::LoadInterleaved3(df, nrm, ix, iy, iz);
        const float* n = b.viewNormalFromObject;
        // glm's mat3 * vec3: left to right.
        auto row3 = [&](int r) {
            return hn::Add(hn::Add(hn::Mul(hn::Set(df, n[0 + r]), ix), hn::Mul(hn::Set(df, n[3 + r]), iy)),
                           hn::Mul(hn::Set(df, n[6 + r]), iz));
        };
        nx = row3(0);
        ny = row3(1);
        nz = row3(2);
    }
    VF u = zero, v = zero;
    if (uvs) hn::LoadInterleaved2(df, uvs, u, v);

    // Outcode against the real frustum (trivial reject), and the clip test against
    // setup.cpp's clip planes (w, near, far, guard band).
    const auto minW = hn::Set(df, 1e-6f);
    auto bit = [&](hn::Mask<DF> mask, uint32_t value) { return hn::IfThenElseZero(hn::RebindMask(du, mask), hn::Set(du, value)); };
    const auto negW = hn::Neg(cw);
    const auto outcode = hn::Or(hn::Or(hn::Or(bit(cx > cw, 1u), bit(cx < negW, 2u)), hn::Or(bit(cy > cw, 4u), bit(cy < negW, 8u))),
                                hn::Or(hn::Or(bit(cz < negW, 16u), bit(cz > cw, 32u)), bit(cw < minW, 64u)));
    const auto gx = hn::Mul(hn::Set(df, vp.guardX), cw), gy = hn::Mul(hn::Set(df, vp.guardY), cw);
    // NaN compares false, so it needs clipping (and is then dropped by the clipper).
    const auto inside = hn::And(hn::And(hn::And(hn::Sub(cw, minW) >= zero, hn::Add(cz, cw) >= zero), hn::And(hn::Sub(cw, cz) >= zero, hn::Sub(gx, cx) >= zero)),
                                hn::And(hn::And(hn::Add(gx, cx) >= zero, hn::Sub(gy, cy) >= zero), hn::Add(gy, cy) >= zero));
    const auto needsClip = hn::IfThenZeroElse(hn::RebindMask(du, inside), hn::Set(du, 1u));

    // Projection and snapping (meaningful where no clipping is needed; the
    // others' screen fields are never read). Round is nearbyint's ties-to-even.
    const auto invW = hn::Div(hn::Set(df, 1.0f), cw);
    const auto half = hn::Set(df, 0.5f), sub = hn::Set(df, 256.0f);
    const auto sx = hn::Mul(hn::Add(hn::Mul(hn::Mul(cx, invW), half), half), hn::Set(df, float(vp.width)));
    const auto sy = hn::Mul(hn::Sub(half, hn::Mul(hn::Mul(cy, invW), half)), hn::Set(df, float(vp.height)));
    // Clamped first, and NaN (w = 0 lanes) zeroed, so that the values of lanes
    // that need clipping convert without overflow on every target.
    const auto limit = hn::Set(df, 1e9f);
    auto snap = [&](VF s) {
        const auto scaled = hn::Mul(s, sub);
        const auto finite = hn::IfThenElseZero(hn::Eq(scaled, scaled), hn::Min(hn::Max(scaled, hn::Neg(limit)), limit));
        return hn::ConvertTo(di, hn::Round(finite));
    };

    alignas(64) uint32_t field[kFields][16];
    auto put = [&](size_t f, VF x) { hn::Store(hn::BitCast(du, x), du, field[f]); };
    hn::Store(hn::BitCast(du, snap(sx)), du, field[0]);
    hn::Store(hn::BitCast(du, snap(sy)), du, field[1]);
    // Orthographic: the depth key of setup.h's ViewportParams (w = 1, so cz is z_ndc).
    put(2, vp.orthographic ? hn::Sub(hn::Set(df, 1.5f), hn::Mul(hn::Set(df, 0.5f), cz)) : invW);
    put(3, hn::Mul(nx, invW)); put(4, hn::Mul(ny, invW)); put(5, hn::Mul(nz, invW));
    hn::Store(outcode, du, field[6]);
    hn::Store(needsClip, du, field[7]);
    // Transposed into the array of structures set-up reads.
    for (size_t l = 0; l < lanes; ++l) {
        uint32_t vertex[kFields];
        for (size_t f = 0; f < kFields; ++f) vertex[f] = field[f][l];
        std::memcpy(static_cast<void*>(out + l), vertex, sizeof(vertex));
    }
    if (uvOut) {
        alignas(64) float uv[2 * 16];
        hn::StoreInterleaved2(hn::Mul(u, invW), hn::Mul(v, invW), df, uv);
        std::copy(uv, uv + 2 * lanes, uvOut);
    }
}

void TransformVertices(const VertexBatch& b, const ViewportParams& vp, PostVertex* out) {
    const DF df;
    const size_t N = hn::Lanes(df);
    uint32_t i = 0;
    for (; i + N <= b.count; i += uint32_t(N))
        transformGroup(b, vp, b.positions + 3 * size_t(i), b.normals ? b.normals + 3 * size_t(i) : nullptr,
                       b.texcoords ? b.texcoords + 2 * size_t(i) : nullptr, N, out + i, b.uvOut ? b.uvOut + 2 * size_t(i) : nullptr);
    if (i == b.count) return;
    // The tail through zero-padded copies: the same operations on the same values.
    const size_t rest = b.count - i;
    alignas(64) float pos[3 * 16] = {}, nrm[3 * 16] = {}, uvs[2 * 16] = {};
    std::copy(b.positions + 3 * size_t(i), b.positions + 3 * size_t(b.count), pos);
    if (b.normals) std::copy(b.normals + 3 * size_t(i), b.normals + 3 * size_t(b.count), nrm);
    if (b.texcoords) std::copy(b.texcoords + 2 * size_t(i), b.texcoords + 2 * size_t(b.count), uvs);
    transformGroup(b, vp, pos, b.normals ? nrm : nullptr, b.texcoords ? uvs : nullptr, rest, out + i, b.uvOut ? b.uvOut + 2 * size_t(i) : nullptr);
}

}  // namespace HWY_NAMESPACE
}  // namespace obscura::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "core/simd_dispatch.h"

namespace obscura::detail {
HWY_EXPORT(TransformVertices);

TransformVerticesFn vertexKernel(SimdTarget target) { return pickKernel(HWY_DISPATCH_TABLE(TransformVertices), target); }

}  // namespace obscura::detail
#endif
