#pragma once
// The SSAO passes, one file each in pipeline order: downsample_pass.cpp,
// ao_pass.cpp, blur_passes.cpp, upsample_pass.cpp (the temporal accumulation
// is in ao_pipeline.cpp), each compiled once per SIMD target. Each runs over a
// band of rows [y0, y1) of its output; bands are independent.
#include <cstdint>

#include "ao_constants.h"
#include "obscura/ao.h"

namespace obscura::detail {

inline constexpr int kNumRotations = 64;
inline constexpr int kMaxAoSamples = 64;  // the largest built-in kernel

struct AoLaneTables;

//! What a pass reads: the frame's constants and the buffers they apply to.
struct AoFrame : AoConstants {
    // Full-resolution input (fullW x fullH).
    int fullStride;
    const float* fullDepth;
    const uint32_t* fullNormal;
    // AO resolution planes: pixel (x, y) at plane + y * stride + x (x may be
    // in [-kMargin, w + kMargin)).
    float *depth, *nx, *ny, *nz;
    float *aoRaw, *aoTmp, *aoBlur;
    //! The depth plane with background (and margins) +inf instead of 0: the AO
    //! pass gathers its taps from it, and no tap needs a coverage test then.
    float* occluders;
    float* aoFull;  // fullW x fullH, stride fullW
    const float* rotCos;  // kNumRotations
    const float* rotSin;
    const AoLaneTables* laneTables;  // the 4x4 tile's rotated kernel (noise kTile4), built per frame
};

//! 4x4 ordered-dither (Bayer) order of the 16 tile rotations: neighbours get
//! rotations far apart, so a 4-wide blur sees evenly spread kernels.
inline constexpr int kBayer4[16] = {0, 8, 2, 10, 12, 4, 14, 6, 3, 11, 1, 9, 15, 7, 13, 5};
inline constexpr int kLaneTable = 20;  // 16 lanes + 3 phases of x, padded

//! For each row phase (y & 3) of the 4x4 tile and each sample: the rotated,
//! scaled x and y offsets of the four rotations of a row less/plus their
//! projection parts (see AoT), repeated over the lanes (the tile's period along
//! x is 4, so every vector of a row sees the same lane pattern from phase x & 3).
//! Built once per frame rather than per row: 20 KB less stack per AO task, for
//! job systems with small stacks.
struct AoLaneTables {
    alignas(64) float projX[4][kMaxAoSamples][kLaneTable];
    alignas(64) float projY[4][kMaxAoSamples][kLaneTable];
};
void buildAoLaneTables(const AoFrame& f, AoLaneTables* out);

using AoRowsFn = void (*)(const AoFrame& f, int y0, int y1);

struct AoKernels {
    AoRowsFn downsample;  // full -> AO resolution depth and normal
    AoRowsFn ao;          // -> aoRaw (AoMethod::kHemisphere)
    AoRowsFn horizon;     // -> aoRaw (AoMethod::kHorizon)
    AoRowsFn blurH;       // aoRaw -> aoTmp (or copy when blur is off)
    AoRowsFn blurV;       // aoTmp -> aoBlur
    AoRowsFn upsample;    // aoBlur -> aoFull, rows of the full-resolution image
};

AoRowsFn downsampleKernel(SimdTarget resolvedTarget);
AoRowsFn aoKernel(SimdTarget resolvedTarget);
AoRowsFn horizonKernel(SimdTarget resolvedTarget);
AoRowsFn blurHKernel(SimdTarget resolvedTarget);
AoRowsFn blurVKernel(SimdTarget resolvedTarget);
AoRowsFn upsampleKernel(SimdTarget resolvedTarget);

inline AoKernels aoKernels(SimdTarget t) {
    return {downsampleKernel(t), aoKernel(t), horizonKernel(t), blurHKernel(t), blurVKernel(t), upsampleKernel(t)};
}

inline float* row(float* plane, int stride, int y) { return plane + size_t(y) * size_t(stride); }

//! What an AO pass reads and writes of row y: the low-resolution depth and
//! normal planes, and the raw AO.
struct AoRow {
    const float *depth, *nx, *ny, *nz;
    float* out;
};
inline AoRow aoRow(const AoFrame& f, int y) {
    return {row(f.depth, f.stride, y), row(f.nx, f.stride, y), row(f.ny, f.stride, y), row(f.nz, f.stride, y),
            row(f.aoRaw, f.stride, y)};
}

}  // namespace obscura::detail
