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

//! A light of glTF's KHR_lights_punctual, in view space. Its contribution to a
//! surface is albedo x color x intensity x max(N.L, 0) x attenuation: for point
//! and spot lights intensity / d^2 times the range window
//! (1 - (d / range)^4)^2 (range 0: none), for spots also the cone factor
//! t^2, t = clamp((cos angle - cos outer) / (cos inner - cos outer), 0, 1).
struct PunctualLight {
    enum class Type : uint8_t { kDirectional, kPoint, kSpot };
    Type type = Type::kDirectional;
    glm::vec3 color{1.0f};          //!< linear
    float intensity = 1.0f;         //!< directional: lux; point and spot: candela
    float range = 0.0f;             //!< world units; 0 = unlimited
    glm::vec3 position{0.0f};       //!< point and spot: view space
    glm::vec3 direction{0, 0, -1};  //!< directional and spot: where the light points, view space, unit
    float cosInner = 1.0f, cosOuter = 0.7071f;  //!< spot cone: cosines of the inner and outer angles
};

//! glTF metallic-roughness factors for a range of triangles (the G-buffer's
//! primIds [firstPrim, endPrim)); other triangles are shaded Lambert.
struct SurfaceMaterial {
    uint32_t firstPrim = 0, endPrim = 0;
    float metallic = 1.0f, roughness = 1.0f;  //!< in [0, 1]
    //! The factors are multiplied by the G-buffer's metallicRoughness texel
    //! (metallic by B / 255, roughness by G / 255); needs that plane.
    bool textured = false;
};

struct CompositeSettings {
    glm::vec3 lightDirView{0.35f, 0.8f, 0.5f};  //!< direction towards the light, view space (normalized internally)
    glm::vec3 lightColor{0.85f, 0.82f, 0.78f};  //!< linear radiance scale of the direct term
    glm::vec3 ambientColor{0.45f, 0.47f, 0.52f};//!< linear ambient from the sky (normals up), multiplied by AO
    //! Linear ambient from the ground (normals down); between, blended by the
    //! normal's up component. Equal to ambientColor: a flat ambient.
    glm::vec3 groundAmbientColor{0.45f, 0.47f, 0.52f};
    glm::vec3 upView{0.0f, 1.0f, 0.0f};         //!< world up in view space (unit), for the hemisphere
    //! Optional: lights replacing the one above (borrowed for the call; null = that one).
    const PunctualLight* lights = nullptr;
    uint32_t numLights = 0;
    //! Optional: metallic-roughness surfaces, ascending disjoint ranges (borrowed; null = all Lambert).
    const SurfaceMaterial* materials = nullptr;
    uint32_t numMaterials = 0;
    //! Projection terms, for the view-space position of each pixel (point and
    //! spot lights): P[0][0], P[1][1] of the projection.
    float projX = 1.0f, projY = 1.0f;
    float projShiftX = 0.0f, projShiftY = 0.0f;  //!< minus the lens shift (Camera::principalShift; 0: centred)
    bool orthographic = false;  //!< parallel view rays: x = (x_ndc + projShiftX) / projX, the view vector +z
    //! The albedo plane's alpha holds the materials' baked occlusion: the ambient
    //! term takes min(AO, it) (the two see the same creases; their product would
    //! darken those twice). False: the alpha is not read.
    bool materialOcclusion = false;
    float exposure = 1.0f;  //!< linear scale of the lit colour before the sRGB encode (no tone curve: clamped at 1)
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
    //! emissive is multiplied by the G-buffer's emissive texel (RGB, sRGB-decoded); needs that plane.
    bool emissiveTextured = false;
};

//! Applies `surfaces` (ascending, disjoint ranges) to the composited image:
//! an unlit pixel becomes its albedo's RGB, an emissive one decode + emissive,
//! encoded again (nearest sRGB code). Pixels of other triangles stay.
void applySurfaceShading(const GBufferConstView& gbuffer, const SurfaceShading* surfaces, uint32_t numSurfaces, uint32_t* out,
                         int outStride, Scheduler& scheduler);

//! Blends a layer over `image`: each pixel the layer covers (depth > 0) in
//! front of the opaque surface there (opaqueDepth 0: the background, or
//! farther than the layer) becomes layerColour x a + image x (1 - a) in linear
//! light, a = the layer albedo's A / 255 (DrawCall::alphaToAlbedo), encoded to
//! the nearest sRGB code. layerColour: the layer composited, its stride the
//! layer's; opaqueDepth: the opaque G-buffer's depth plane, same size and stride.
//! With `layerCoverage` (the layer's edge coverage words, its stride), also
//! clears the words of pixels no visible layer pixel is within one pixel of, so
//! that an edge resolve after it smooths the visible layer's silhouettes only.
void blendLayer(const GBufferConstView& layer, const uint32_t* layerColour, const float* opaqueDepth, uint32_t* image, int imageStride,
                Scheduler& scheduler, uint32_t* layerCoverage = nullptr);

}  // namespace obscura
