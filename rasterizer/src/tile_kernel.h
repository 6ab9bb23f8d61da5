#pragma once
// The per-tile kernels, compiled once per SIMD target (tile_kernel.cpp).
#include <cstdint>

#include "obscura/simd.h"
#include "setup.h"

namespace obscura::detail {

//! Storage of one 64x64 tile, row-major planes, 64-byte aligned. Attributes
//! are written by every fragment that passes the depth test (shading at
//! rasterization time, in SIMD), so the copy-out needs no triangle look-ups.
struct TileBuffer {
    float* invW;        //!< depth key, 0 = empty
    uint32_t* primId;   //!< kNoPrimitive = empty
    uint32_t* normal;   //!< octahedral snorm16 x 2
    uint32_t* albedo;
};

//! Rasterizes tris[list[i]] for i in [0, count) into the tile whose top-left
//! pixel is (tileX, tileY), in list order.
using RasterTrisFn = void (*)(const SetupTri* tris, const uint32_t* list, uint32_t count, int tileX, int tileY,
                              TileBuffer tile);

//! Copies the tile's first `width` x `height` pixels into the G-buffer
//! (depth = 1 / invW, 0 where empty).
using ResolveTileFn = void (*)(const TileBuffer& tile, int width, int height, float* depth, uint32_t* primId,
                               uint32_t* normal, uint32_t* albedo, size_t stride);

struct TileKernels {
    RasterTrisFn rasterTris;
    ResolveTileFn resolveTile;
};

//! The kernels for `target` (already resolved: not kBest, and supported).
TileKernels tileKernels(SimdTarget target);

}  // namespace obscura::detail
