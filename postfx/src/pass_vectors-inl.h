// What every SSAO pass's Highway body shares: the vector types and the normal
// decode. Included by several per-target translation units: Highway's
// per-target include guard below, not #pragma once.
#if defined(OBSCURA_POSTFX_PASS_VECTORS_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef OBSCURA_POSTFX_PASS_VECTORS_INL_H_
#undef OBSCURA_POSTFX_PASS_VECTORS_INL_H_
#else
#define OBSCURA_POSTFX_PASS_VECTORS_INL_H_
#endif

#include <hwy/highway.h>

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

}  // namespace HWY_NAMESPACE
}  // namespace obscura::detail
HWY_AFTER_NAMESPACE();

#endif
