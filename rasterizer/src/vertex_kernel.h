#pragma once
// The vertex stage, compiled once per SIMD target (vertex_kernel.cpp).
#include <cstdint>

#include "obscura/simd.h"
#include "setup.h"

namespace obscura::detail {

//! One draw's vertex range, with its transforms.
struct VertexBatch {
    const float* positions;  //!< xyz per vertex, object space
    const float* normals;    //!< xyz per vertex, or null (normals then zero)
    const float* texcoords;  //!< uv per vertex, or null (uv then zero)
    uint32_t count;
    float* uvOut;            //!< texcoords / w per vertex (2 floats), or null: not written
    float clipFromObject[16];       //!< column-major, as glm stores it
    float viewNormalFromObject[9];  //!< column-major
};

//! Transforms, classifies and projects batch vertex i into out[i], on every
//! target with the same bits as glm's matrix-vector products followed by the
//! projection in setup.cpp.
using TransformVerticesFn = void (*)(const VertexBatch& batch, const ViewportParams& vp, PostVertex* out);

//! The kernel for `target` (already resolved: not kBest, and supported).
TransformVerticesFn vertexKernel(SimdTarget target);

}  // namespace obscura::detail
