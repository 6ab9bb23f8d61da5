// Octahedral normal decoding (gbuffer.h's format) for the Highway kernels of
// the SIMD kernels. Included by several per-target translation units: Highway's
// per-target include guard below, not #pragma once.
#if defined(OBSCURA_CORE_OCTAHEDRAL_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef OBSCURA_CORE_OCTAHEDRAL_INL_H_
#undef OBSCURA_CORE_OCTAHEDRAL_INL_H_
#else
#define OBSCURA_CORE_OCTAHEDRAL_INL_H_
#endif

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace obscura::detail {
namespace HWY_NAMESPACE {

// Unit normals from packed snorm16 pairs (x in the low half, y in the high half).
template <class DF>
HWY_INLINE void decodeOctahedralNormals(DF df, hwy::HWY_NAMESPACE::Vec<hwy::HWY_NAMESPACE::RebindToSigned<DF>> packed,
                                        hwy::HWY_NAMESPACE::Vec<DF>* nx, hwy::HWY_NAMESPACE::Vec<DF>* ny,
                                        hwy::HWY_NAMESPACE::Vec<DF>* nz) {
    namespace hn = hwy::HWY_NAMESPACE;
    const auto one = hn::Set(df, 1.0f), zero = hn::Zero(df), inv = hn::Set(df, 1.0f / 32767.0f);
    // Sign-extend each 16-bit half.
    const auto lo = hn::ShiftRight<16>(hn::ShiftLeft<16>(packed));
    const auto hi = hn::ShiftRight<16>(packed);
    auto u = hn::Mul(hn::ConvertTo(df, lo), inv), v = hn::Mul(hn::ConvertTo(df, hi), inv);
    const auto z = hn::Sub(hn::Sub(one, hn::Abs(u)), hn::Abs(v));
    const auto lower = z < zero;
    if (!hn::AllFalse(df, lower)) {  // normals facing away from the camera are rare: usually no fold
        const auto su = hn::IfThenElse(u >= zero, one, hn::Neg(one)), sv = hn::IfThenElse(v >= zero, one, hn::Neg(one));
        const auto fu = hn::Mul(hn::Sub(one, hn::Abs(v)), su), fv = hn::Mul(hn::Sub(one, hn::Abs(u)), sv);
        u = hn::IfThenElse(lower, fu, u);
        v = hn::IfThenElse(lower, fv, v);
    }
    const auto len = hn::Sqrt(hn::Add(hn::Add(hn::Mul(u, u), hn::Mul(v, v)), hn::Mul(z, z)));
    const auto invLen = hn::Div(one, hn::Max(len, hn::Set(df, 1e-20f)));
    *nx = hn::Mul(u, invLen);
    *ny = hn::Mul(v, invLen);
    *nz = hn::Mul(z, invLen);
}

}  // namespace HWY_NAMESPACE
}  // namespace obscura::detail
HWY_AFTER_NAMESPACE();

#endif  // per-target include guard
