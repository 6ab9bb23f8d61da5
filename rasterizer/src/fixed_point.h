#pragma once
// Fixed-point budget of the rasterizer. Every constant here is load-bearing.
//
// Snapping: screen positions are rounded to 1/256 pixel (kSubpixelBits = 8).
//
// Guard band: triangles are clipped in x/y only where a vertex lies more than
// kGuardBandPixels beyond the viewport. With viewports up to kMaxImageSize =
// 16384 = 2^14, every snapped coordinate satisfies
//     |x|, |y| <= 16384 + 8192 = 24576 pixels  ->  |X| <= 24576 * 256 < 2^23.
// Edge coefficients are differences of two coordinates:
//     |A|, |B| < 2^24.
// The edge constant C = -(A*x0 + B*y0) and the doubled area fit easily in int64:
//     |C| < 2 * 2^24 * 2^23 = 2^48.
// The edge is evaluated in "reduced" form, sampled on integer pixel indices:
//     E(px, py) = A*px + B*py + q,  q = floor((128*A + 128*B + C + bias) / 256),
// which has exactly the sign of the full-precision function at the pixel centre
// (256*px + 128, 256*py + 128) with the top-left tie-break folded into `bias`.
// Inside an 8x8 block that an edge crosses (some corner >= 0, some < 0), every
// value lies within 14 * (|A| + |B|) < 14 * 2^25 < 2^29 of zero, so the SIMD
// kernel evaluates those edges exactly in int32. Edges that do not cross a block
// are resolved per block in int64 and skipped by the kernel.
// Small triangles (unclipped extent < kSmallTrianglePixels = S per axis) skip
// the block classification: all three edges are evaluated in int32 over
// block-aligned windows of their bounding box, i.e. within S + 8 pixels of a
// vertex, where |A|, |B| < 256 * S and the reduced value is within |A| + |B|
// of zero, so |E| < 2 * 256 * S * (S + 9) (S = 64: < 2^22).
//
// So: every viewport from 1x1 to 16384x16384 is exact, and every vertex within
// the guard band snaps exactly; nothing depends on the tile size.
#include <cstdint>

namespace obscura::detail {

inline constexpr int kSubpixelBits = 8;
inline constexpr int kSubpixelScale = 1 << kSubpixelBits;
inline constexpr int kGuardBandPixels = 8192;
// 128: a tile's seven planes (448 KB) stay in a core's L2, and fewer
// triangles straddle tiles; the price is fewer tiles to balance across cores.
inline constexpr int kTile = 128;
inline constexpr int kBlock = 8;
inline constexpr int kBlocksPerTile = kTile / kBlock;

static_assert(int64_t(16384 + kGuardBandPixels) * kSubpixelScale < (int64_t(1) << 23),
              "snapped coordinates must stay below 2^23");
static_assert(int64_t(14) * (int64_t(1) << 25) < (int64_t(1) << 31),
              "partial-block edge values must fit int32");
inline constexpr int kSmallTrianglePixels = 64;
static_assert(int64_t(2) * kSubpixelScale * kSmallTrianglePixels * (kSmallTrianglePixels + 9) < (int64_t(1) << 31),
              "small-triangle edge values must fit int32");

}  // namespace obscura::detail
