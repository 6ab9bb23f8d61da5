#pragma once
// The per-tile kernels, compiled once per SIMD target (tile_kernel.cpp).
#include <cstdint>

#include "obscura/simd.h"
#include "setup.h"

namespace obscura::detail {

//! Visibility-buffer storage of one 64x64 tile, row-major, 64-byte aligned.
struct TileBuffer {
    float* invW;     //!< depth key, 0 = empty
    uint32_t* ids;   //!< (chunk << kChunkShift) | index in chunk; kNoPrimitive = empty
};

inline constexpr int kChunkShift = 20;  //!< set-up triangles per chunk < 2^20, chunks < 4095

//! Rasterizes tris[list[i]] for i in [0, count) into the tile whose top-left
//! pixel is (tileX, tileY), in list order, writing id (idBase | list[i]).
using RasterTrisFn = void (*)(const SetupTri* tris, const uint32_t* list, uint32_t count, uint32_t idBase,
                              int tileX, int tileY, TileBuffer tile);

//! The kernel for `target` (already resolved: not kBest, and supported).
RasterTrisFn rasterTrisKernel(SimdTarget target);

}  // namespace obscura::detail
