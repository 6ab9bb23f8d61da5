#pragma once
// Edge coverage (obscura/edge_coverage.h): which pixels sit at a geometric
// edge, and how their 16 samples split between the triangles seen around them.
#include <cstdint>

#include "obscura/gbuffer.h"
#include "obscura/simd.h"
#include "setup.h"
#include "tile_kernel.h"

namespace obscura::detail {

//! A pixel is at an edge when the inverse depth is not affine across it in x
//! or y (a silhouette or a crease: |w_a + w_b - 2 w_p| > kEdgeDepthCurvature w_p,
//! w = 1 / depth, evaluated without a division), when coverage changes across
//! it, or when a normal component (octahedral, snorm16) jumps by more than
//! kEdgeNormalStep to a 4-neighbour.
inline constexpr float kEdgeDepthCurvature = 1.0f / 128.0f;
inline constexpr int kEdgeNormalStep = 3000;

//! The edge test of pixel x (0 <= x < width) of a row, rows above and below
//! given (the row itself at the image's border); the scalar reference of the kernel.
//! affineDepth (an orthographic frame): depth itself, not its inverse, is
//! affine across a plane.
bool isEdgePixel(const float* up, const float* row, const float* down, const uint32_t* nUp, const uint32_t* nRow,
                 const uint32_t* nDown, int x, int width, bool affineDepth);

//! Writes the edge pixels of [x0, x1) of a row, ascending, to xs; returns how
//! many. Same arguments as isEdgePixel.
using EdgePixelsFn = uint32_t (*)(const float* up, const float* row, const float* down, const uint32_t* nUp, const uint32_t* nRow,
                                  const uint32_t* nDown, int x0, int x1, int width, bool affineDepth, uint32_t* xs);
EdgePixelsFn edgePixelsKernel(SimdTarget target);

//! A triangle ready for coverage samples, in 1/256 pixel: sample s of pixel
//! (px, py) is inside when A x + B y + C >= 0 for every edge at the sample
//! (x, y) (exact in double: integers below 2^50); its inverse depth is the raster pass's
//! plane at (px - x0 + kSampleX[s], py - y0 + kSampleY[s]).
struct SampleTriangle {
    int64_t A[3], B[3], C[3];
    float planeA, planeB, planeC, x0, y0;
    uint32_t primId;
};

//! Where sample s sits in its pixel: a 4 x 4 grid, row by row.
inline constexpr float kSampleX[16] = {0.125f, 0.375f, 0.625f, 0.875f, 0.125f, 0.375f, 0.625f, 0.875f,
                                       0.125f, 0.375f, 0.625f, 0.875f, 0.125f, 0.375f, 0.625f, 0.875f};
inline constexpr float kSampleY[16] = {0.125f, 0.125f, 0.125f, 0.125f, 0.375f, 0.375f, 0.375f, 0.375f,
                                       0.625f, 0.625f, 0.625f, 0.625f, 0.875f, 0.875f, 0.875f, 0.875f};

//! Tests triangle t at the 16 samples of pixel (px, py); unless testOnly,
//! keeps at each covered sample the nearer of it and what depth / prim hold
//! (larger inverse depth is nearer; a tie keeps what is there). Returns
//! whether it covers any sample.
using SamplePixelFn = bool (*)(const SampleTriangle& t, int px, int py, bool testOnly, float* depth, uint32_t* prim);
SamplePixelFn samplePixelKernel(SimdTarget target);

//! Candidates a pixel's samples are matched against: the pixel's own triangle,
//! then its 8 neighbours' in CoverageDir order.
inline constexpr int kSampleCandidates = 9;

//! Sample masks of one pixel (bit s for sample s): masks[0] the samples that
//! hold a triangle (depth > 0), masks[1 + c] those whose triangle is
//! candidates[c].
using MatchSamplesFn = void (*)(const float* depth, const uint32_t* prim, const uint32_t* candidates, uint32_t* masks);
MatchSamplesFn matchSamplesKernel(SimdTarget target);

struct CoverageFrame {
    const uint32_t* drawFirstPrim = nullptr;  //!< ascending: each draw's first global triangle id
    uint32_t numDraws = 0;
    GBufferView target;                       //!< planes written by the raster pass; coverage written here
    EdgePixelsFn edgePixels = nullptr;
    SamplePixelFn samplePixel = nullptr;
    MatchSamplesFn matchSamples = nullptr;
    bool affineDepth = false;  //!< orthographic frame (isEdgePixel)
};

//! Writes the coverage words of the tile whose top-left pixel is (tileX,
//! tileY): finds its edge pixels, then rasterizes the tile's triangles (the
//! raster pass's ranges, in the same order) at their 16 samples each, with
//! the raster pass's edge functions and depth planes. `scratch` is a tile
//! buffer, its contents overwritten. Returns the number of edge pixels.
uint64_t coverageTile(const CoverageFrame& frame, int tileX, int tileY, const TileRange* ranges, uint32_t numRanges,
                      const TileBuffer& scratch);

}  // namespace obscura::detail
