#pragma once
// The per-tile kernels, compiled once per SIMD target (tile_kernel.cpp).
#include <cstdint>

#include "obscura/simd.h"
#include "setup.h"

namespace obscura::detail {

//! Storage of one kTile x kTile tile, block-linear planes, 64-byte aligned. Attributes
//! are written by every fragment that passes the depth test (shading at
//! rasterization time, in SIMD), so the copy-out needs no triangle look-ups.
struct TileBuffer {
    float* invW;        //!< depth key, 0 = empty
    uint32_t* winner;   //!< position in the tile's triangle sequence of the frontmost fragment
    uint32_t* primId;   //!< written for covered pixels only (by the shading pass)
    //! The interpolated normal / w, unnormalized: the octahedral encode runs once
    //! per pixel in the resolve, not for every fragment that passes the depth test.
    float *normalX, *normalY, *normalZ;
    uint32_t* albedo;
    //! Texels of the draws with an emissive or a metallic-roughness texture
    //! (other pixels keep stale values: the G-buffer's readers skip them).
    uint32_t *emissive, *metallicRoughness;
};

//! One chunk's triangles in one tile: a tile's list is its ranges in chunk
//! order, so the tile task reads neither the chunks nor their empty bins.
struct TileRange {
    const SetupTri* tris;
    const SetupTex* texs;
    const BinRun* runs;
    uint32_t numRuns;
};

//! Planes of a TileBuffer (each kTile * kTile 32-bit values), the optional material texel planes aside.
inline constexpr size_t kTilePlanes = 7;

//! Visibility pass: rasterizes the triangles of runs[0, numRuns) (setup.h's
//! BinRun: indices into tris) into the tile whose top-left pixel is (tileX,
//! tileY), in order, keeping depth and the winner's sequence number: seqBase
//! plus the triangle's position in that order. Alpha-masked textured fragments
//! are tested here. trackWinners = false (no triangle of the tile needs the
//! shading pass): no winner is written. Returns the number of triangles.
using RasterTrisFn = uint32_t (*)(const SetupTri* tris, const SetupTex* texs, const BinRun* runs, uint32_t numRuns, uint32_t seqBase,
                                  bool trackWinners, int tileX, int tileY, TileBuffer tile);

//! Shading pass: for the same sequence, writes primId, albedo and normal of the
//! pixels each triangle won, so overdrawn fragments are never shaded. Returns
//! the number of triangles.
using ShadeTrisFn = uint32_t (*)(const SetupTri* tris, const SetupTex* texs, const BinRun* runs, uint32_t numRuns, uint32_t seqBase,
                                 int tileX, int tileY, TileBuffer tile);

//! How the tile's invW plane turns into view depth: 1 / invW (perspective), or
//! for an orthographic frame's depth key scale * key + offset.
struct DepthKey {
    bool affine = false;
    float scale = 0.0f, offset = 0.0f;
};

//! Copies the tile's first `width` x `height` pixels into the G-buffer
//! (depth from invW by `key`, the normal octahedral-encoded; where empty:
//! depth 0, no primitive, zero normal and albedo).
using ResolveTileFn = void (*)(const TileBuffer& tile, const DepthKey& key, int width, int height, float* depth, uint32_t* primId,
                               uint32_t* normal, uint32_t* albedo, size_t stride);

//! Copies the first `width` x `height` pixels of a block-linear tile plane to
//! row-major rows `stride` apart.
void copyTilePlane(const uint32_t* tilePlane, int width, int height, uint32_t* out, size_t stride);

struct TileKernels {
    RasterTrisFn rasterTris;
    ShadeTrisFn shadeTris;
    ResolveTileFn resolveTile;
};

//! The kernels for `target` (already resolved: not kBest, and supported).
TileKernels tileKernels(SimdTarget target);

}  // namespace obscura::detail
