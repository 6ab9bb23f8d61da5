#pragma once
// FNV-1a over bytes: the tests' fingerprint of pixel planes, the same on every platform.
#include <cstddef>
#include <cstdint>

namespace obscura::test {

inline constexpr uint64_t kFnvBasis = 0xCBF29CE484222325ull;

inline uint64_t fnv1a(uint64_t h, const void* data, size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 0x100000001B3ull;
    return h;
}

}  // namespace obscura::test
