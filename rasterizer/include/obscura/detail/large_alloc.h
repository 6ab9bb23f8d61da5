#pragma once
// Allocator for frame-sized buffers (G-buffer planes, AO planes, per-vertex
// data): 64-byte aligned, and from 2 MiB up aligned to 2 MiB and, on Linux,
// marked for transparent huge pages. A 1080p frame's buffers are ~80 MB; with
// 4 KiB pages their first touch costs ~20k page faults, which is most of the
// first frame (measured on the 2-core VM: first frame 255 ms, steady 24 ms).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace obscura::detail {

inline constexpr size_t kHugePageBytes = size_t(2) << 20;
inline constexpr size_t kBufferAlignment = 64;

template <class T>
struct LargeAllocator {
    using value_type = T;
    LargeAllocator() = default;
    template <class U>
    LargeAllocator(const LargeAllocator<U>&) noexcept {}

    T* allocate(size_t n) {
        // Bounded so the rounding below cannot overflow (and the compiler can see it).
        if (n > (size_t(PTRDIFF_MAX) - kHugePageBytes) / sizeof(T)) throw std::bad_array_new_length();
        const size_t bytes = n * sizeof(T);
        if (bytes < kHugePageBytes) return static_cast<T*>(::operator new(bytes, std::align_val_t(kBufferAlignment)));
        const size_t rounded = (bytes + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
        void* p = std::aligned_alloc(kHugePageBytes, rounded);
        if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
        madvise(p, rounded, MADV_HUGEPAGE);  // advice only: failure just means small pages
#endif
        return static_cast<T*>(p);
    }
    void deallocate(T* p, size_t n) noexcept {
        if (n * sizeof(T) < kHugePageBytes) {
            ::operator delete(p, std::align_val_t(kBufferAlignment));
        } else {
            std::free(p);
        }
    }
    template <class U>
    bool operator==(const LargeAllocator<U>&) const noexcept {
        return true;
    }
};

}  // namespace obscura::detail
