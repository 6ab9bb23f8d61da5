#pragma once
// Allocator for frame-sized buffers (G-buffer planes, AO planes, per-vertex
// data): 64-byte aligned, and from 2 MiB up aligned to 2 MiB and, on Linux,
// marked for transparent huge pages, because on 4 KiB pages the first touch
// of a frame's buffers is mostly page faults.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <vector>
#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace obscura::detail {

inline constexpr size_t kHugePageBytes = size_t(2) << 20;
inline constexpr size_t kBufferAlignment = 64;

//! Advises the whole 2 MiB pages inside [p, p + bytes) for transparent huge
//! pages (Linux; elsewhere, and on failure, nothing happens). Effective for
//! pages not touched yet.
inline void adviseHugePages(void* p, size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    const uintptr_t begin = (reinterpret_cast<uintptr_t>(p) + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
    const uintptr_t end = (reinterpret_cast<uintptr_t>(p) + bytes) / kHugePageBytes * kHugePageBytes;
    if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
    (void)p;
    (void)bytes;
#endif
}

//! v.resize(n) for a vector whose type callers see (std::allocator): when it
//! must grow, the new storage is reserved untouched and advised for huge pages
//! before its first touch, as LargeAllocator's is.
template <class T>
void resizeWithHugePages(std::vector<T>& v, size_t n) {
    if (n > v.capacity() && n * sizeof(T) >= kHugePageBytes) {
        std::vector<T> fresh;
        fresh.reserve(n);
        adviseHugePages(fresh.data(), n * sizeof(T));
        fresh.assign(v.begin(), v.end());
        v.swap(fresh);
    }
    v.resize(n);
}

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
        adviseHugePages(p, rounded);  // advice only: failure just means small pages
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
