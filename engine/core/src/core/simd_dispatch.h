#pragma once
// Per-object SIMD dispatch over Highway's HWY_EXPORT tables.
//
// HWY_DYNAMIC_DISPATCH reads one process-wide chosen target; a renderer must be
// able to pick its own (and two renderers may pick differently), so we index the
// exported table directly. Include after hwy/highway.h, inside `#if HWY_ONCE`.
#include <hwy/highway.h>
#include <hwy/targets.h>

#include "obscura/simd.h"

namespace obscura::detail {

inline int64_t hwyTargetBit(SimdTarget target) {
    switch (target) {
        case SimdTarget::kSse4: return HWY_SSE4;
        case SimdTarget::kAvx2: return HWY_AVX2;
        case SimdTarget::kAvx512: return HWY_AVX3;
        case SimdTarget::kNeon: return HWY_NEON;
        default: return HWY_EMU128;
    }
}

//! Entry of an HWY_EXPORT table for an already resolved target.
template <class Fn, size_t kN>
Fn pickKernel(Fn const (&table)[kN], SimdTarget target) {
    const int64_t bit = hwyTargetBit(target);
    if (bit == HWY_EMU128) return table[HWY_MAX_DYNAMIC_TARGETS + 1];
    const size_t index = hwy::Num0BitsBelowLS1Bit_Nonzero64(uint64_t(HWY_CHOSEN_TARGET_SHIFT(bit)));
    Fn fn = table[index];
    return fn ? fn : table[HWY_MAX_DYNAMIC_TARGETS + 1];
}

}  // namespace obscura::detail
