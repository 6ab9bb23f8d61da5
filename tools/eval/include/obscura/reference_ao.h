#pragma once
// Ground-truth ambient occlusion by ray tracing (Embree 3; optional at build time).
//
// Definition: AO(p) = fraction of cosine-weighted directions about the surface
// normal at p that are NOT blocked within distance R (binary visibility). SSAO
// estimates the same quantity from the depth buffer: its kernel radius is R, its
// hemisphere flip plays the role of the normal hemisphere, the range check stands
// in for "within R", and cosine weighting is what a kernel denser near the normal
// axis approximates.
#include <cstdint>
#include <memory>

#include <glm/vec3.hpp>

#include "obscura/gbuffer.h"
#include "obscura/scene.h"
#include "obscura/scheduler.h"
#include "obscura/status.h"

namespace obscura {

struct ReferenceAoSettings {
    float radius = 1.0f;  //!< world units; rays end at R (infinity allowed)
    int rays = 256;       //!< per pixel, stratified sqrt(N) x sqrt(N) (rounded up to a square)
    uint32_t seed = 0;    //!< the per-pixel stratification offset is a hash of (pixel, seed)
};

//! Whether this build has Embree.
bool referenceAoAvailable();

class ReferenceAoTracer {
public:
    ReferenceAoTracer();
    ~ReferenceAoTracer();
    //! Builds the acceleration structure over the scene's instances in world space.
    //! kUnsupported without Embree.
    Status build(const Scene& scene);
    //! AO at world point p with unit normal n (rays leave from p, slightly offset).
    //! `pixel` selects the deterministic stratification offset.
    float ambientOcclusion(const glm::vec3& p, const glm::vec3& n, const ReferenceAoSettings& s, uint32_t pixel) const;
    //! The geometric normal (world space, unit) of global triangle `primId` of the
    //! built scene, facing `towards` (a direction pointing to the viewer).
    glm::vec3 faceNormal(uint32_t primId, const glm::vec3& towards) const;
    //! Reference AO for every covered pixel of a G-buffer rendered from `camera`
    //! (world position from linear depth, geometric normal from primId); 1 for background.
    Status renderImage(const GBufferConstView& gbuffer, const Camera& camera, const ReferenceAoSettings& s,
                       float* out, Scheduler& scheduler) const;

private:
    struct Impl;
    std::unique_ptr<Impl> mImpl;
};

}  // namespace obscura
