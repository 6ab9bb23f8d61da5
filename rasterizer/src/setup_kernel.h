#pragma once
// Batched triangle set-up in SIMD (setup_kernel.cpp), after Intel's Masked
// Occlusion Culling: the scalar loop culls and stages the survivors' vertices
// in structure-of-arrays form, and the kernel sets up a vector of triangles
// at a time, with the same operations and bits as emitFacing (setup.cpp),
// which stays the path of clipped triangles.
#include <cstddef>
#include <cstdint>

#include "obscura/simd.h"
#include "setup.h"

namespace obscura::detail {

//! A multiple of every target's lane count, small enough for the staging
//! arrays to stay in L1.
inline constexpr size_t kSetupBatch = 64;

//! Unclipped triangles of one draw that passed the culls, counter-clockwise on
//! screen (as emitFacing receives them), in submission order.
struct SetupBatch {
    alignas(64) int32_t X[3][kSetupBatch];
    alignas(64) int32_t Y[3][kSetupBatch];
    alignas(64) float invW[3][kSetupBatch];
    alignas(64) float nx[3][kSetupBatch];
    alignas(64) float ny[3][kSetupBatch];
    alignas(64) float nz[3][kSetupBatch];
    alignas(64) float u[3][kSetupBatch];  //!< texture coordinates / w: textured draws only (ScreenVertex input)
    alignas(64) float v[3][kSetupBatch];
    alignas(64) double area[kSetupBatch];       //!< doubled area in fixed point, > 0 (exact: < 2^50)
    alignas(64) uint32_t backFacing[kSetupBatch]; //!< 1: the normal planes are negated
    alignas(64) uint32_t primId[kSetupBatch];
    uint32_t count = 0;

    //! V: a ScreenVertex or a PostVertex.
    template <class V>
    void add(const V& a, const V& b, const V& c, bool back, int64_t doubledArea, uint32_t prim) {
        const size_t i = count++;
        const V* vert[3] = {&a, &b, &c};
        for (int k = 0; k < 3; ++k) {
            X[k][i] = vert[k]->X;
            Y[k][i] = vert[k]->Y;
            invW[k][i] = vert[k]->invW;
            nx[k][i] = vert[k]->nOverW.x;
            ny[k][i] = vert[k]->nOverW.y;
            nz[k][i] = vert[k]->nOverW.z;
            if constexpr (requires { vert[k]->uvOverW; }) {
                u[k][i] = vert[k]->uvOverW.x;
                v[k][i] = vert[k]->uvOverW.y;
            }
        }
        area[i] = double(doubledArea);
        backFacing[i] = back ? 1u : 0u;
        primId[i] = prim;
    }
};

//! Sets up batch.count triangles into `sink`, in order, each exactly as
//! emitFacing would with the same albedo and shading (those covering no pixel
//! centre are dropped), and empties the batch. With `shading` (a textured draw)
//! the batch must have been filled from ScreenVertex records (texture
//! coordinates). Writes its unused slots (padding of the last vector).
using SetupTrianglesFn = void (*)(SetupBatch& batch, uint32_t albedo, const DrawShading* shading, const ViewportParams& vp,
                                  SetupSink& sink);

//! The kernel for `target` (already resolved: not kBest, and supported).
SetupTrianglesFn setupKernel(SimdTarget target);

}  // namespace obscura::detail
