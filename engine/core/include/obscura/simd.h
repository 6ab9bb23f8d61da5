#pragma once
// SIMD target selection. Kernels are written once with Google Highway and
// compiled for every target below; a renderer picks one at creation time.
#include <cstdint>
#include <string_view>

namespace obscura {

enum class SimdTarget : uint8_t {
    kBest = 0,  //!< the best target this CPU supports
    kScalar,    //!< Highway's portable emulated target (HWY_EMU128): the reference path
    kSse4,
    kAvx2,
    kAvx512,
    kNeon,      //!< aarch64 Advanced SIMD
};

//! Every concrete target, the reference first (tests compare each one it runs with it).
inline constexpr SimdTarget kAllSimdTargets[] = {SimdTarget::kScalar, SimdTarget::kSse4, SimdTarget::kAvx2,
                                                 SimdTarget::kAvx512, SimdTarget::kNeon};

//! Parses "best", "scalar", "sse4", "avx2", "avx512", "neon"; false on anything else.
bool parseSimdTarget(std::string_view text, SimdTarget* out);
const char* simdTargetName(SimdTarget target);
//! Whether this CPU can run `target` (kBest and kScalar: always).
bool simdTargetSupported(SimdTarget target);
//! The concrete target a renderer runs: `target` itself when this CPU supports
//! it, else (and for kBest) the best one it does. The library never reads the
//! environment; the CLI maps OBSCURA_SIMD onto this setting.
SimdTarget resolveSimdTarget(SimdTarget target);

}  // namespace obscura
