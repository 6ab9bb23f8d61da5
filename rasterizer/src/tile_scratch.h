#pragma once
// Tile scratch: one buffer of kTilePlanes planes (plus, in frames that need
// them, the material texel planes) per concurrently running tile
// task, taken from a free mask and given back, so it stays in the worker's
// cache instead of a frame-sized scratch streaming through memory. Which buffer
// a tile gets never changes its pixels.
#include <algorithm>
#include <atomic>
#include <bit>
#include <cstdint>

#include <hwy/aligned_allocator.h>

#include "fixed_point.h"
#include "tile_kernel.h"

namespace obscura::detail {

class TileScratchPool {
public:
    static constexpr uint32_t kMaxSlots = 64;
    static constexpr size_t kPixels = size_t(kTile) * kTile;

    //! Makes `slots` buffers available (at most kMaxSlots; grows, never shrinks) and marks all free;
    //! with `materialTexels`, also their emissive and metallic-roughness planes.
    void reset(uint32_t slots, bool materialTexels = false) {
        slots = std::min(slots, kMaxSlots);
        if (mSlots < slots) {
            allocate(&mBuffers, size_t(slots) * kPixels * kTilePlanes);
            mSlots = slots;
        }
        // A block of their own: the other planes keep their addresses (and cache sets) when they come.
        if (materialTexels && mMaterialSlots < slots) {
            allocate(&mMaterialBuffers, size_t(slots) * kPixels * kMaterialPlanes);
            mMaterialSlots = slots;
        }
        mFree.store(slots == kMaxSlots ? ~uint64_t(0) : (uint64_t(1) << slots) - 1);
    }
    //! A free slot; at most reset's count of tasks run at once, so one is free
    //! (it spins only if a scheduler runs more tasks than its concurrency()).
    uint32_t acquire() {
        for (;;) {
            uint64_t mask = mFree.load(std::memory_order_acquire);
            if (mask == 0) continue;
            const uint32_t slot = uint32_t(std::countr_zero(mask));
            if (mFree.compare_exchange_weak(mask, mask & ~(uint64_t(1) << slot), std::memory_order_acq_rel)) return slot;
        }
    }
    void release(uint32_t slot) { mFree.fetch_or(uint64_t(1) << slot, std::memory_order_release); }
    //! Slot's planes, kPixels each, as TileBuffer lays them out (the material
    //! texel planes null unless reset asked for them).
    TileBuffer buffer(uint32_t slot) const {
        uint32_t* base = mBuffers.get() + size_t(slot) * kPixels * kTilePlanes;
        auto plane = [&](size_t i) { return base + i * kPixels; };
        auto floatPlane = [&](size_t i) { return reinterpret_cast<float*>(plane(i)); };
        uint32_t* material = slot < mMaterialSlots ? mMaterialBuffers.get() + size_t(slot) * kPixels * kMaterialPlanes : nullptr;
        return {floatPlane(0), plane(1), plane(2), floatPlane(3), floatPlane(4), floatPlane(5), plane(6), material,
                material ? material + kPixels : nullptr};
    }

private:
    static constexpr size_t kMaterialPlanes = 2;
    static void allocate(hwy::AlignedFreeUniquePtr<uint32_t[]>* buffers, size_t n) {
        *buffers = hwy::AllocateAligned<uint32_t>(n);
        if (!*buffers) throw std::bad_alloc();
        // Attributes are not cleared per tile (the copy-out masks them by invW), but
        // the pages must be real: masked loads from never-written memory take
        // microcode assists on the zero page.
        std::fill(buffers->get(), buffers->get() + n, 0u);
    }
    hwy::AlignedFreeUniquePtr<uint32_t[]> mBuffers, mMaterialBuffers;
    uint32_t mSlots = 0, mMaterialSlots = 0;
    std::atomic<uint64_t> mFree{0};
};

}  // namespace obscura::detail
