#pragma once
// Batched triangle set-up in SIMD (setup_kernel.cpp), after Intel's Masked
// Occlusion Culling: the scalar loop culls and stages the survivors' vertices
// in structure-of-arrays form, and the kernel sets up a vector of triangles
// at a time, with the same operations and bits as emitFacing (setup.cpp),
// which stays the path of clipped and textured triangles.
#include <cstddef>
#include <cstdint>

#include "obscura/simd.h"
#include "setup.h"

namespace obscura::detail {

inline constexpr size_t kSetupBatch = 64;  //!< a multiple of every target's lane count

//! Untextured, unclipped triangles that passed the culls, counter-clockwise
//! on screen (as emitFacing receives them), in submission order.
struct SetupBatch {
    alignas(64) int32_t X[3][kSetupBatch];
    alignas(64) int32_t Y[3][kSetupBatch];
    alignas(64) float invW[3][kSetupBatch];
    alignas(64) float nx[3][kSetupBatch];
    alignas(64) float ny[3][kSetupBatch];
    alignas(64) float nz[3][kSetupBatch];
    alignas(64) double area[kSetupBatch];       //!< doubled area in fixed point, > 0 (exact: < 2^50)
    alignas(64) uint32_t backFacing[kSetupBatch]; //!< 1: the normal planes are negated
    alignas(64) uint32_t primId[kSetupBatch];
    uint32_t count = 0;

    //! V: a ScreenVertex or a PostVertex.
    template <class V>
    void add(const V& a, const V& b, const V& c, bool back, int64_t doubledArea, uint32_t prim) {
        const size_t i = count++;
        const V* v[3] = {&a, &b, &c};
        for (int k = 0; k < 3; ++k) {
            X[k][i] = v[k]->X;
            Y[k][i] = v[k]->Y;
            invW[k][i] = v[k]->invW;
            nx[k][i] = v[k]->nOverW.x;
            ny[k][i] = v[k]->nOverW.y;
            nz[k][i] = v[k]->nOverW.z;
        }
        area[i] = double(doubledArea);
        backFacing[i] = back ? 1u : 0u;
        primId[i] = prim;
    }
};

//! Sets up batch.count triangles of constant albedo into `sink`, in order, each
//! exactly as emitFacing would (those covering no pixel centre are dropped),
//! and empties the batch. Writes its unused slots (padding of the last vector).
using SetupTrianglesFn = void (*)(SetupBatch& batch, uint32_t albedo, const ViewportParams& vp, SetupSink& sink);

//! The kernel for `target` (already resolved: not kBest, and supported).
SetupTrianglesFn setupKernel(SimdTarget target);

}  // namespace obscura::detail
