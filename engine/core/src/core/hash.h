#pragma once
// A 32-bit integer hash (lowbias32, Chris Wellons' hash-prospector): counter-based
// pseudo-random values, the same on every platform, with no state to seed.
#include <cstdint>

namespace obscura::detail {

inline uint32_t hash32(uint32_t x) {
    x ^= x >> 16;
    x *= 0x7FEB352Du;
    x ^= x >> 15;
    x *= 0x846CA68Bu;
    x ^= x >> 16;
    return x;
}

}  // namespace obscura::detail
