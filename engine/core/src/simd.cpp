#include "obscura/simd.h"

#include <hwy/targets.h>

namespace obscura {

bool parseSimdTarget(std::string_view text, SimdTarget* out) {
    struct Entry { std::string_view name; SimdTarget target; };
    static constexpr Entry kEntries[] = {{"best", SimdTarget::kBest}, {"scalar", SimdTarget::kScalar},
                                         {"sse4", SimdTarget::kSse4}, {"avx2", SimdTarget::kAvx2},
                                         {"avx512", SimdTarget::kAvx512}, {"neon", SimdTarget::kNeon}};
    for (const Entry& e : kEntries) {
        if (e.name == text) {
            *out = e.target;
            return true;
        }
    }
    return false;
}

const char* simdTargetName(SimdTarget target) {
    switch (target) {
        case SimdTarget::kBest: return "best";
        case SimdTarget::kScalar: return "scalar";
        case SimdTarget::kSse4: return "sse4";
        case SimdTarget::kAvx2: return "avx2";
        case SimdTarget::kAvx512: return "avx512";
        case SimdTarget::kNeon: return "neon";
    }
    return "?";
}

bool simdTargetSupported(SimdTarget target) {
    // Detected once: each detection runs CPUID, which traps to the hypervisor in a VM.
    static const int64_t supported = hwy::SupportedTargets();
    switch (target) {
        case SimdTarget::kBest:
        case SimdTarget::kScalar: return true;
        case SimdTarget::kSse4: return (supported & HWY_SSE4) != 0;
        case SimdTarget::kAvx2: return (supported & HWY_AVX2) != 0;
        case SimdTarget::kAvx512: return (supported & HWY_AVX3) != 0;
        case SimdTarget::kNeon: return (supported & HWY_NEON) != 0;
    }
    return false;
}

SimdTarget resolveSimdTarget(SimdTarget target) {
    if (target != SimdTarget::kBest && simdTargetSupported(target)) return target;
    for (SimdTarget t : {SimdTarget::kAvx512, SimdTarget::kAvx2, SimdTarget::kSse4, SimdTarget::kNeon})
        if (simdTargetSupported(t)) return t;
    return SimdTarget::kScalar;
}

}  // namespace obscura
