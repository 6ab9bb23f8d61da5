// Final shading, written once with Highway: albedo x (ambient x AO + direct
// diffuse); sRGB in through a table, out through a polynomial per octave
// (within 0.004 of the transfer function's code value, see srgbCodes).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "composite.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/geometric.hpp>

#include "obscura/color.h"
#include "obscura/composite.h"
#include "core/octahedral-inl.h"

#ifndef OBSCURA_COMPOSITE_SHARED
#define OBSCURA_COMPOSITE_SHARED
namespace obscura::detail {

struct CompositeJob {
    const GBufferConstView* gb;
    const float* ao;
    int aoStride;
    const CompositeSettings* s;
    glm::vec3 light;
    uint32_t* out;
    int outStride;
    int rowsPerTask;
    const float* decode;   // 256 entries: sRGB code -> linear
};

// Scale of each octave of srgbCodes' power segment, 255 * 1.055 * 2^((e - 127) / 2.4)
// for lin in [2^(e-127), 2^(e-126)), by the low 4 bits of the float exponent e:
// 118 (lin >= 2^-9) to 127 (lin = 1) at 6 to 15; the linear segment takes the rest.
alignas(64) inline constexpr float kSrgbOctaveScale[16] = {0.0f,        0.0f,        0.0f,        0.0f,        0.0f,
                                                           0.0f,        19.9954033f, 26.6906605f, 35.627758f,  47.5573502f,
                                                           63.4814453f, 84.7375641f, 113.111076f, 150.985184f, 201.541031f,
                                                           269.024994f};

}  // namespace obscura::detail
#endif

HWY_BEFORE_NAMESPACE();
namespace obscura::detail {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// The nearest integer (ties to even) of floats of magnitude below 2^22:
// adding 1.5 * 2^23 rounds them into the low mantissa bits. One addition and
// one subtraction, where Round and ConvertTo would be two operations and an
// overflow fix-up.
template <class D>
HWY_INLINE hn::Vec<hn::RebindToSigned<D>> nearestInt(D d, hn::Vec<D> x) {
    const hn::RebindToSigned<D> di;
    return hn::Sub(hn::BitCast(di, hn::Add(x, hn::Set(d, 12582912.0f))), hn::Set(di, 0x4B400000));
}

// table[idx] for idx in [0, 16), the same values on every target: from
// registers where a vector holds 8 or 16 lanes, loaded lane by lane elsewhere.
template <class D>
HWY_INLINE hn::Vec<D> lookup16(D d, const float* table, hn::Vec<hn::RebindToSigned<D>> idx) {
    if constexpr (hn::MaxLanes(d) >= 16) {
        return hn::TableLookupLanes(hn::LoadU(d, table), hn::IndicesFromVec(d, idx));
    } else if constexpr (hn::MaxLanes(d) == 8) {
        const hn::RebindToSigned<D> di;
        const auto low = hn::IndicesFromVec(d, hn::And(idx, hn::Set(di, 7)));
        return hn::IfThenElse(hn::RebindMask(d, idx > hn::Set(di, 7)), hn::TableLookupLanes(hn::LoadU(d, table + 8), low),
                              hn::TableLookupLanes(hn::LoadU(d, table), low));
    } else {
        return hn::GatherIndex(d, table, idx);
    }
}

// The sRGB code (0..255) of linear values in [0, 1], without a table: the
// linear segment as it is, the power segment as lin = 2^e x with x in [1, 2):
// 255 (1.055 lin^(1/2.4) - 0.055) = scale(e) x^(5/12) - 14.025, x^(5/12) a
// degree-4 polynomial in x - 1.5 (Chebyshev nodes). Against the transfer
// function in double, over every float in [0, 1]: within 0.0036 of its code
// value, so the nearest code but for 0.004% of them, whose code values lie
// within 0.004 of a half (tests/postfx/composite_test.cpp), and monotonic. A table
// would need gathers, which cost more than the polynomial.
template <class D>
HWY_INLINE hn::Vec<hn::RebindToSigned<D>> srgbCodes(D df, hn::Vec<D> lin) {
    const hn::RebindToSigned<D> di;
    const auto bits = hn::BitCast(di, lin);
    const auto octave = hn::And(hn::ShiftRight<23>(bits), hn::Set(di, 15));
    const auto x = hn::BitCast(df, hn::Or(hn::And(bits, hn::Set(di, 0x7FFFFF)), hn::Set(di, 0x3F800000)));
    const auto u = hn::Sub(x, hn::Set(df, 1.5f));
    auto p = hn::Set(df, -0.01048321f);
    p = hn::Add(hn::Mul(p, u), hn::Set(df, 0.0240542851f));
    p = hn::Add(hn::Mul(p, u), hn::Set(df, -0.0639029071f));
    p = hn::Add(hn::Mul(p, u), hn::Set(df, 0.328805089f));
    p = hn::Add(hn::Mul(p, u), hn::Set(df, 1.18405354f));
    const auto power = hn::Sub(hn::Mul(lookup16(df, kSrgbOctaveScale, octave), p), hn::Set(df, 14.025f));
    const auto linear = hn::Mul(lin, hn::Set(df, 3294.6001f));  // 255 * 12.92
    const auto code = hn::IfThenElse(lin <= hn::Set(df, 0.0031308f), linear, power);
    // code is in [0, 255.003]: to the nearest integer (ties to even) by the
    // float addition itself, in [0, 255].
    return nearestInt(df, code);
}

// The material range of the last lookup: pixels in a row mostly share one.
struct MaterialCursor {
    const SurfaceMaterial *begin, *end, *last;
    // The range holding prim, or null.
    const SurfaceMaterial* find(uint32_t prim) {
        if (last != end && prim >= last->firstPrim && prim < last->endPrim) return last;
        const SurfaceMaterial* m = std::upper_bound(begin, end, prim, [](uint32_t p, const SurfaceMaterial& r) { return p < r.firstPrim; });
        if (m == begin || prim >= (m - 1)->endPrim) return nullptr;
        return last = m - 1;
    }
};

// The lanes' metallic and roughness (-1: Lambert, no material range).
// texels: the lanes' metallic-roughness texels, or null (no such plane).
template <class D>
HWY_INLINE void materialLanes(D df, hn::Vec<hn::RebindToUnsigned<D>> prims, const uint32_t* texels, MaterialCursor* cursor,
                              hn::Vec<D>* metallic, hn::Vec<D>* roughness) {
    const hn::RebindToUnsigned<D> du;
    const uint32_t p0 = hn::GetLane(prims);
    const SurfaceMaterial* m0 = cursor->find(p0);
    // In range: prim - first <= count - 1, unsigned (wrapping below first).
    if (m0 && !m0->textured) {
        const auto offset = hn::Sub(prims, hn::Set(du, m0->firstPrim));
        if (hn::AllTrue(du, hn::Eq(hn::Min(offset, hn::Set(du, m0->endPrim - m0->firstPrim - 1)), offset))) {
            *metallic = hn::Set(df, m0->metallic);
            *roughness = hn::Set(df, m0->roughness);
            return;
        }
    }
    alignas(64) uint32_t p[hn::MaxLanes(du)];
    alignas(64) float mv[hn::MaxLanes(du)], rv[hn::MaxLanes(du)];
    hn::Store(prims, du, p);
    for (size_t i = 0; i < hn::Lanes(du); ++i) {
        const SurfaceMaterial* m = p[i] == kNoPrimitive ? nullptr : cursor->find(p[i]);
        mv[i] = m ? m->metallic : -1.0f;
        rv[i] = m ? m->roughness : 1.0f;
        if (m && m->textured && texels) {  // lanes past the row's end hold no primitive: never read
            mv[i] *= float((texels[i] >> 16) & 0xFFu) * (1.0f / 255.0f);
            rv[i] *= float((texels[i] >> 8) & 0xFFu) * (1.0f / 255.0f);
        }
    }
    *metallic = hn::Load(df, mv);
    *roughness = hn::Load(df, rv);
}

// One light at the lanes' view-space positions: the unit vector towards it
// and its irradiance at normal incidence (intensity x attenuation).
template <class D>
HWY_INLINE void lightAt(D df, const PunctualLight& L, hn::Vec<D> px, hn::Vec<D> py, hn::Vec<D> pz, hn::Vec<D>* tx, hn::Vec<D>* ty,
                        hn::Vec<D>* tz, hn::Vec<D>* e) {
    const auto zero = hn::Zero(df), one = hn::Set(df, 1.0f);
    if (L.type == PunctualLight::Type::kDirectional) {
        *tx = hn::Set(df, -L.direction.x), *ty = hn::Set(df, -L.direction.y), *tz = hn::Set(df, -L.direction.z);
        *e = hn::Set(df, L.intensity);
        return;
    }
    const auto dx = hn::Sub(hn::Set(df, L.position.x), px), dy = hn::Sub(hn::Set(df, L.position.y), py), dz = hn::Sub(hn::Set(df, L.position.z), pz);
    const auto d2 = hn::Max(hn::Add(hn::Add(hn::Mul(dx, dx), hn::Mul(dy, dy)), hn::Mul(dz, dz)), hn::Set(df, 1e-12f));
    const auto inv = hn::Div(one, hn::Sqrt(d2));
    *tx = hn::Mul(dx, inv), *ty = hn::Mul(dy, inv), *tz = hn::Mul(dz, inv);
    auto att = hn::Div(one, d2);
    if (L.range > 0.0f) {
        const auto r2 = hn::Div(d2, hn::Set(df, L.range * L.range));  // (d / range)^2
        const auto w = hn::Max(hn::Sub(one, hn::Mul(r2, r2)), zero);
        att = hn::Mul(att, hn::Mul(w, w));
    }
    if (L.type == PunctualLight::Type::kSpot) {
        const auto cd = hn::Neg(hn::Add(hn::Add(hn::Mul(*tx, hn::Set(df, L.direction.x)), hn::Mul(*ty, hn::Set(df, L.direction.y))),
                                        hn::Mul(*tz, hn::Set(df, L.direction.z))));
        const float span = std::max(L.cosInner - L.cosOuter, 1e-4f);
        const auto t = hn::Min(hn::Max(hn::Div(hn::Sub(cd, hn::Set(df, L.cosOuter)), hn::Set(df, span)), zero), one);
        att = hn::Mul(att, hn::Mul(t, t));
    }
    *e = hn::Mul(att, hn::Set(df, L.intensity));
}

// The general path's colour of a vector: every light (or the built-in one),
// Lambert or glTF's metallic-roughness BRDF (the spec's appendix B: GGX
// distribution, height-correlated Smith visibility, Schlick Fresnel; times pi,
// so that a light of 1 lights a white Lambert surface facing it to 1), the
// hemisphere ambient times AO (for metallic-roughness surfaces times their
// diffuse colour plus F0, a constant environment), the exposure.
template <class D>
HWY_INLINE hn::Vec<hn::RebindToUnsigned<D>> shadeGeneral(D df, const CompositeJob& j, int x, int y, hn::Vec<D> depth,
                                                        hn::Vec<hn::RebindToUnsigned<D>> packedNormal,
                                                        hn::Vec<hn::RebindToUnsigned<D>> albedoBits, hn::Vec<D> ao,
                                                        hn::Vec<hn::RebindToUnsigned<D>> prims, MaterialCursor* cursor) {
    const hn::RebindToSigned<D> di;
    const hn::RebindToUnsigned<D> du;
    const CompositeSettings& cs = *j.s;
    const GBufferConstView& gb = *j.gb;
    const auto zero = hn::Zero(df), one = hn::Set(df, 1.0f), half = hn::Set(df, 0.5f);
    hn::Vec<D> nx, ny, nz;
    decodeOctahedralNormals(df, hn::BitCast(di, packedNormal), &nx, &ny, &nz);
    // The pixel's view-space position, from its depth and centre.
    const auto ndcX = hn::Sub(hn::Mul(hn::Add(hn::ConvertTo(df, hn::Iota(di, x)), half), hn::Set(df, 2.0f / float(gb.width))), one);
    const float ndcY = 1.0f - (float(y) + 0.5f) * (2.0f / float(gb.height));
    // x_ndc = P00 x / d - P20, so x = (x_ndc + P20) d / P00 (orthographic: no d).
    const auto scale = cs.orthographic ? one : depth;
    const auto px = hn::Div(hn::Mul(hn::Add(ndcX, hn::Set(df, cs.projShiftX)), scale), hn::Set(df, cs.projX));
    const auto py = hn::Div(hn::Mul(hn::Set(df, ndcY + cs.projShiftY), scale), hn::Set(df, cs.projY));
    const auto pz = hn::Neg(depth);
    hn::Vec<D> metallic = hn::Set(df, -1.0f), roughness = one;
    if (cs.numMaterials > 0) {
        const uint32_t* texels = gb.metallicRoughness ? gb.metallicRoughness + size_t(y) * size_t(gb.stride) + size_t(x) : nullptr;
        materialLanes(df, prims, texels, cursor, &metallic, &roughness);
    }
    const auto pbr = hn::Ge(metallic, zero);
    const bool anyPbr = !hn::AllFalse(df, pbr);
    const auto albedo = hn::BitCast(di, albedoBits);
    hn::Vec<D> base[3], f0[3], diffuseColour[3], lambert[3], brdf[3];
    for (int c = 0; c < 3; ++c) {
        f0[c] = diffuseColour[c] = zero;
        base[c] = hn::GatherIndex(df, j.decode, hn::And(hn::ShiftRightSame(albedo, 8 * c), hn::Set(di, 0xFF)));
        lambert[c] = brdf[c] = zero;
        if (anyPbr) {
            const auto m = hn::Max(metallic, zero);
            f0[c] = hn::Add(hn::Set(df, 0.04f), hn::Mul(hn::Sub(base[c], hn::Set(df, 0.04f)), m));
            diffuseColour[c] = hn::Mul(base[c], hn::Sub(one, m));
        }
    }
    // The view direction and the roughness terms, for the BRDF.
    hn::Vec<D> vx = zero, vy = zero, vz = zero, nDotV = zero, alpha2 = zero;
    if (anyPbr) {
        if (cs.orthographic) {
            vz = one;
        } else {
            const auto inv = hn::Div(one, hn::Sqrt(hn::Max(hn::Add(hn::Add(hn::Mul(px, px), hn::Mul(py, py)), hn::Mul(pz, pz)), hn::Set(df, 1e-30f))));
            vx = hn::Neg(hn::Mul(px, inv)), vy = hn::Neg(hn::Mul(py, inv)), vz = hn::Neg(hn::Mul(pz, inv));
        }
        nDotV = hn::Max(hn::Add(hn::Add(hn::Mul(nx, vx), hn::Mul(ny, vy)), hn::Mul(nz, vz)), hn::Set(df, 1e-4f));
        const auto alpha = hn::Mul(roughness, roughness);
        alpha2 = hn::Max(hn::Mul(alpha, alpha), hn::Set(df, 1e-6f));
    }
    const PunctualLight builtIn{PunctualLight::Type::kDirectional, cs.lightColor, 1.0f, 0.0f, glm::vec3(0.0f), -j.light};
    const PunctualLight* lights = cs.numLights ? cs.lights : &builtIn;
    const uint32_t numLights = cs.numLights ? cs.numLights : 1;
    for (uint32_t i = 0; i < numLights; ++i) {
        const PunctualLight& L = lights[i];
        hn::Vec<D> tx, ty, tz, e;
        lightAt(df, L, px, py, pz, &tx, &ty, &tz, &e);
        const auto nDotL = hn::Max(hn::Add(hn::Add(hn::Mul(nx, tx), hn::Mul(ny, ty)), hn::Mul(nz, tz)), zero);
        const auto irradiance = hn::Mul(nDotL, e);
        for (int c = 0; c < 3; ++c) lambert[c] = hn::Add(lambert[c], hn::Mul(irradiance, hn::Set(df, L.color[c])));
        if (!anyPbr) continue;
        auto hx = hn::Add(tx, vx), hy = hn::Add(ty, vy), hz = hn::Add(tz, vz);
        const auto hInv = hn::Div(one, hn::Sqrt(hn::Max(hn::Add(hn::Add(hn::Mul(hx, hx), hn::Mul(hy, hy)), hn::Mul(hz, hz)), hn::Set(df, 1e-30f))));
        hx = hn::Mul(hx, hInv), hy = hn::Mul(hy, hInv), hz = hn::Mul(hz, hInv);
        const auto nDotH = hn::Max(hn::Add(hn::Add(hn::Mul(nx, hx), hn::Mul(ny, hy)), hn::Mul(nz, hz)), zero);
        const auto vDotH = hn::Max(hn::Add(hn::Add(hn::Mul(vx, hx), hn::Mul(vy, hy)), hn::Mul(vz, hz)), zero);
        const auto a2m1 = hn::Sub(alpha2, one);
        const auto dDen = hn::Add(hn::Mul(hn::Mul(nDotH, nDotH), a2m1), one);
        const auto dTerm = hn::Div(alpha2, hn::Mul(hn::Set(df, 3.14159265f), hn::Mul(dDen, dDen)));
        const auto oneMinusA2 = hn::Sub(one, alpha2);
        const auto gv = hn::Mul(nDotL, hn::Sqrt(hn::Add(hn::Mul(hn::Mul(nDotV, nDotV), oneMinusA2), alpha2)));
        const auto gl = hn::Mul(nDotV, hn::Sqrt(hn::Add(hn::Mul(hn::Mul(nDotL, nDotL), oneMinusA2), alpha2)));
        const auto vis = hn::Div(half, hn::Max(hn::Add(gv, gl), hn::Set(df, 1e-12f)));
        const auto w = hn::Sub(one, vDotH), w2 = hn::Mul(w, w), fresnel = hn::Mul(hn::Mul(w2, w2), w);
        const auto specular = hn::Mul(dTerm, vis);
        for (int c = 0; c < 3; ++c) {
            const auto f = hn::Add(f0[c], hn::Mul(hn::Sub(one, f0[c]), fresnel));
            // pi x (diffuse / pi + specular) = (1 - F) c_diff + pi F D V
            const auto lobe = hn::Add(hn::Mul(hn::Sub(one, f), diffuseColour[c]), hn::Mul(hn::Mul(f, specular), hn::Set(df, 3.14159265f)));
            brdf[c] = hn::Add(brdf[c], hn::Mul(hn::Mul(lobe, irradiance), hn::Set(df, L.color[c])));
        }
    }
    // Hemisphere ambient: the sky's where the normal points up, the ground's where down.
    const auto down = hn::Sub(half, hn::Mul(half, hn::Add(hn::Add(hn::Mul(nx, hn::Set(df, cs.upView.x)), hn::Mul(ny, hn::Set(df, cs.upView.y))),
                                                          hn::Mul(nz, hn::Set(df, cs.upView.z)))));
    const auto exposure = hn::Set(df, cs.exposure);
    auto result = hn::Set(du, 0xFF000000u);
    for (int c = 0; c < 3; ++c) {
        const auto amb = hn::Mul(hn::Add(hn::Set(df, cs.ambientColor[c]), hn::Mul(hn::Set(df, cs.groundAmbientColor[c] - cs.ambientColor[c]), down)), ao);
        auto lin = hn::Mul(base[c], hn::Mul(hn::Add(amb, lambert[c]), exposure));
        if (anyPbr) lin = hn::IfThenElse(pbr, hn::Mul(hn::Add(hn::Mul(amb, hn::Add(diffuseColour[c], f0[c])), brdf[c]), exposure), lin);
        result = hn::Or(result, hn::ShiftLeftSame(hn::BitCast(du, srgbCodes(df, hn::Min(hn::Max(lin, zero), one))), 8 * c));
    }
    return result;
}

// One function on purpose: the lighting constants and the repeated-vector
// shortcut's state stay in registers along the row.
void CompositeRows(const CompositeJob& j, int y0, int y1) {
    const hn::ScalableTag<float> df;
    const hn::RebindToSigned<decltype(df)> di;
    const hn::RebindToUnsigned<decltype(df)> du;
    const size_t N = hn::Lanes(df);
    const GBufferConstView& gb = *j.gb;
    const auto zero = hn::Zero(df), one = hn::Set(df, 1.0f);
    const auto lx = hn::Set(df, j.light.x), ly = hn::Set(df, j.light.y), lz = hn::Set(df, j.light.z);
    const auto mask8 = hn::Set(di, 0xFF);
    // The settings as vectors and the tables in locals, before the loop: read
    // through j inside it, they were loaded again for every vector (the stores
    // to the image might alias them).
    const float* const decodeTable = j.decode;
    const hn::Vec<decltype(df)> ambient[3] = {hn::Set(df, j.s->ambientColor[0]), hn::Set(df, j.s->ambientColor[1]),
                                             hn::Set(df, j.s->ambientColor[2])};
    const hn::Vec<decltype(df)> lightColor[3] = {hn::Set(df, j.s->lightColor[0]), hn::Set(df, j.s->lightColor[1]),
                                                hn::Set(df, j.s->lightColor[2])};
    const auto background = hn::Set(du, j.s->background);
    const bool aoOnly = j.s->aoOnly;
    const bool materialOcclusion = j.s->materialOcclusion;
    // Lights, materials, a hemisphere or an exposure: the general path, per
    // pixel (a colour then depends on the pixel's position too, so no shortcut).
    const CompositeSettings& cs = *j.s;
    const bool general = !aoOnly && (cs.numLights > 0 || cs.numMaterials > 0 || cs.groundAmbientColor != cs.ambientColor ||
                                     cs.exposure != 1.0f);
    MaterialCursor material{cs.materials, cs.materials + cs.numMaterials, cs.materials};
    // The last vector whose 16 pixels had one normal, one albedo and one AO
    // (bit for bit), and its colour: flat, open, untextured surfaces repeat it
    // vector after vector, and its colour is a function of those inputs alone,
    // so reusing it gives the bits computing it would.
    bool memoValid = false;
    uint32_t memoNormal = 0, memoAlbedo = 0, memoAo = 0, memoColour = 0;
    bool diffuseValid = false;
    uint32_t diffuseNormal = 0;
    float diffuseValue = 0.0f;
    for (int y = y0; y < y1; ++y) {
        const size_t rowStart = size_t(y) * size_t(gb.stride);
        uint32_t* out = j.out + size_t(y) * size_t(j.outStride);
        const float* aoRow = j.ao ? j.ao + size_t(y) * size_t(j.aoStride) : nullptr;
        int x = 0;
        // Coverage from the depth plane (0 = background, as primId's kNoPrimitive):
        // the upsample has just read it, so it is likelier in cache than primId,
        // which nothing reads since the resolve wrote it.
        auto shade = [&](size_t count, auto loadU32, auto loadF32, auto loadDepth, auto store) {
            (void)count;
            const auto covered = loadDepth(gb.depth + rowStart + size_t(x)) > zero;
            if (hn::AllFalse(df, covered)) {  // background only
                store(background, out + x);
                return;
            }
            auto ao = aoRow ? loadF32(aoRow + x) : one;
            if (materialOcclusion && !aoOnly) {
                const auto bakedCode = hn::ShiftRight<24>(loadU32(gb.albedo + rowStart + size_t(x)));
                ao = hn::Min(ao, hn::Mul(hn::ConvertTo(df, hn::BitCast(di, bakedCode)), hn::Set(df, 1.0f / 255.0f)));
            }
            hn::Vec<decltype(du)> result;
            if (general) {
                result = shadeGeneral(df, j, x, y, loadDepth(gb.depth + rowStart + size_t(x)), loadU32(gb.normal + rowStart + size_t(x)),
                                      loadU32(gb.albedo + rowStart + size_t(x)), ao, loadU32(gb.primId + rowStart + size_t(x)), &material);
                store(hn::IfThenElse(hn::RebindMask(du, covered), result, background), out + x);
                return;
            }
            const auto packedNormal = loadU32(gb.normal + rowStart + size_t(x));
            const auto albedoBits = loadU32(gb.albedo + rowStart + size_t(x));
            const auto aoBits = hn::BitCast(du, ao);
            const uint32_t n0 = hn::GetLane(packedNormal), a0 = hn::GetLane(albedoBits), o0 = hn::GetLane(aoBits);
            const auto sameNormal = hn::Eq(packedNormal, hn::Set(du, n0));
            const bool uniformInputs =
                !aoOnly && hn::AllTrue(du, hn::And(hn::And(sameNormal, hn::Eq(albedoBits, hn::Set(du, a0))),
                                                   hn::And(hn::Eq(aoBits, hn::Set(du, o0)), hn::RebindMask(du, covered))));
            if (uniformInputs && memoValid && n0 == memoNormal && a0 == memoAlbedo && o0 == memoAo) {
                store(hn::Set(du, memoColour), out + x);
                return;
            }
            if (aoOnly) {
                const auto g = hn::BitCast(du, srgbCodes(df, hn::Min(hn::Max(ao, zero), one)));
                result = hn::Or(hn::Or(g, hn::ShiftLeft<8>(g)), hn::Or(hn::ShiftLeft<16>(g), hn::Set(du, 0xFF000000u)));
            } else {
                // A vector of one normal has one diffuse term: reused while the
                // normal stays (the same bits as decoding it again).
                hn::Vec<decltype(df)> diffuse;
                const bool uniformNormal = hn::AllTrue(du, sameNormal);
                if (uniformNormal && diffuseValid && n0 == diffuseNormal) {
                    diffuse = hn::Set(df, diffuseValue);
                } else {
                    hn::Vec<decltype(df)> nx, ny, nz;
                    decodeOctahedralNormals(df, hn::BitCast(di, packedNormal), &nx, &ny, &nz);
                    const auto ndl = hn::Add(hn::Add(hn::Mul(nx, lx), hn::Mul(ny, ly)), hn::Mul(nz, lz));
                    diffuse = hn::Max(ndl, zero);
                    if (uniformNormal) {
                        diffuseValid = true;
                        diffuseNormal = n0;
                        diffuseValue = hn::GetLane(diffuse);
                    }
                }
                const auto albedo = hn::BitCast(di, albedoBits);
                // Untextured surfaces give runs of one albedo: decode it once
                // (the same table entry, so the same bits) instead of gathering.
                const uint32_t first = uint32_t(hn::GetLane(albedo));
                const bool uniform = hn::AllTrue(di, hn::Eq(albedo, hn::Set(di, int32_t(first))));
                result = hn::Set(du, 0xFF000000u);
                for (int c = 0; c < 3; ++c) {
                    const auto lightC = hn::Add(hn::Mul(ambient[c], ao), hn::Mul(lightColor[c], diffuse));
                    const auto code = hn::And(hn::ShiftRightSame(albedo, 8 * c), mask8);
                    const auto decoded = uniform ? hn::Set(df, decodeTable[(first >> (8 * c)) & 0xFFu]) : hn::GatherIndex(df, decodeTable, code);
                    const auto lin = hn::Min(hn::Max(hn::Mul(decoded, lightC), zero), one);
                    result = hn::Or(result, hn::ShiftLeftSame(hn::BitCast(du, srgbCodes(df, lin)), 8 * c));
                }
            }
            if (uniformInputs) {  // every lane covered and alike: lane 0 is the colour
                memoValid = true;
                memoNormal = n0;
                memoAlbedo = a0;
                memoAo = o0;
                memoColour = hn::GetLane(result);
            }
            store(hn::IfThenElse(hn::RebindMask(du, covered), result, background), out + x);
        };
        for (; x + int(N) <= gb.width; x += int(N)) {
            shade(N, [&](const uint32_t* p) { return hn::LoadU(du, p); }, [&](const float* p) { return hn::LoadU(df, p); },
                  [&](const float* p) { return hn::LoadU(df, p); }, [&](hn::Vec<decltype(du)> v, uint32_t* p) { hn::StoreU(v, du, p); });
        }
        // Tail: pad into a small buffer so the same vector code shades it.
        if (x < gb.width) {
            const int rest = gb.width - x;
            alignas(64) uint32_t tn[64] = {}, ta[64] = {}, tp[64], to[64];
            alignas(64) float tao[64], td[64] = {};
            for (int i = 0; i < int(N); ++i) {
                td[i] = i < rest ? gb.depth[rowStart + size_t(x + i)] : 0.0f;
                tn[i] = i < rest ? gb.normal[rowStart + size_t(x + i)] : 0u;
                ta[i] = i < rest ? gb.albedo[rowStart + size_t(x + i)] : 0u;
                tp[i] = i < rest ? gb.primId[rowStart + size_t(x + i)] : kNoPrimitive;
                tao[i] = (aoRow && i < rest) ? aoRow[x + i] : 1.0f;
            }
            const int base = x;
            // The padded copy of whichever plane the shading asks for.
            auto pick = [&](const uint32_t* p) {
                const size_t at = rowStart + size_t(base);
                const uint32_t* src = p == gb.normal + at ? tn : p == gb.albedo + at ? ta : tp;
                return hn::Load(du, src);
            };
            shade(N, pick, [&](const float*) { return hn::Load(df, tao); }, [&](const float*) { return hn::Load(df, td); },
                  [&](hn::Vec<decltype(du)> v, uint32_t*) { hn::Store(v, du, to); });
            for (int i = 0; i < rest; ++i) out[x + i] = to[i];
        }
    }
}

}  // namespace HWY_NAMESPACE
}  // namespace obscura::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "core/simd_dispatch.h"

namespace obscura {

namespace detail {
HWY_EXPORT(CompositeRows);
}  // namespace detail

void composite(const GBufferConstView& gbuffer, const float* ao, int aoStride, const CompositeSettings& settings,
               uint32_t* out, int outStride, Scheduler& scheduler, SimdTarget simd) {
    struct Ctx {
        detail::CompositeJob job;
        void (*fn)(const detail::CompositeJob&, int, int);
    };
    const SimdTarget target = resolveSimdTarget(simd);
    Ctx ctx{{&gbuffer, ao, aoStride, &settings, glm::normalize(settings.lightDirView), out, outStride, 16, srgbDecodeTable()},
            detail::pickKernel(HWY_DISPATCH_TABLE(detail::CompositeRows), target)};
    const uint32_t tasks = uint32_t((gbuffer.height + ctx.job.rowsPerTask - 1) / ctx.job.rowsPerTask);
    scheduler.parallelFor(
        tasks,
        [](void* p, uint32_t task) {
            const Ctx& c = *static_cast<const Ctx*>(p);
            const int y0 = int(task) * c.job.rowsPerTask;
            c.fn(c.job, y0, std::min(c.job.gb->height, y0 + c.job.rowsPerTask));
        },
        &ctx);
}

}  // namespace obscura
#endif
