#pragma once
// Final shading: albedo x (ambient x AO + direct diffuse from one directional
// light), written as RGBA8 sRGB. Reads the G-buffer's depth (coverage), normal
// and albedo planes only.
#include <cstdint>

#include <glm/vec3.hpp>

#include "obscura/gbuffer.h"
#include "obscura/scheduler.h"
#include "obscura/simd.h"

namespace obscura {

struct CompositeSettings {
    glm::vec3 lightDirView{0.35f, 0.8f, 0.5f};  //!< direction towards the light, view space (normalized internally)
    glm::vec3 lightColor{0.85f, 0.82f, 0.78f};  //!< linear radiance scale of the direct term
    glm::vec3 ambientColor{0.45f, 0.47f, 0.52f};//!< linear ambient term, multiplied by AO
    uint32_t background = 0xFF302824u;          //!< RGBA8 (sRGB) of uncovered pixels (depth 0)
    bool aoOnly = false;                        //!< show AO as grey instead of the lit image
};

//! out[y * outStride + x] = shaded RGBA8 (R in the low byte). `ao` may be
//! nullptr (AO = 1); otherwise full-resolution, gbuffer.width x height, stride aoStride.
void composite(const GBufferConstView& gbuffer, const float* ao, int aoStride, const CompositeSettings& settings,
               uint32_t* out, int outStride, Scheduler& scheduler, SimdTarget simd = SimdTarget::kBest);

//! What a range of triangles shows instead of (or on top of) composite's lighting.
struct SurfaceShading {
    uint32_t firstPrim = 0, endPrim = 0;  //!< the G-buffer primIds [firstPrim, endPrim) it applies to
    bool unlit = false;                   //!< the albedo as it is (no light, no AO)
    glm::vec3 emissive{0.0f};             //!< linear radiance added to the lit colour
};

//! Applies `surfaces` (ascending, disjoint ranges) to the composited image:
//! an unlit pixel becomes its albedo's RGB, an emissive one decode + emissive,
//! encoded again (nearest sRGB code). Pixels of other triangles stay.
void applySurfaceShading(const GBufferConstView& gbuffer, const SurfaceShading* surfaces, uint32_t numSurfaces, uint32_t* out,
                         int outStride, Scheduler& scheduler);

}  // namespace obscura
