#pragma once
// Frame orchestration: scene -> rasterizer -> G-buffer -> post-fx -> RGBA8 image.
#include <cstdint>
#include <memory>
#include <vector>

#include <glm/mat4x4.hpp>

#include "obscura/antialias.h"
#include "obscura/ao.h"
#include "obscura/composite.h"
#include "obscura/gbuffer.h"
#include "obscura/log.h"
#include "obscura/rasterizer.h"
#include "obscura/scene.h"

namespace obscura {

struct FrameSettings {
    int width = 1280;                     //!< pixels, [1, 16384]
    int height = 720;                     //!< pixels, [1, 16384]
    SimdTarget simd = SimdTarget::kBest;  //!< kernel target for every stage (capped to what the CPU runs)
    CompositeSettings composite;          //!< lighting of the final image
    AoSettings ao;                        //!< ambient occlusion; ao.radius 0 = scene-scaled (resolveAoRadius)
    //! Cull clusters of 32 triangles (frustum, back faces) before vertex
    //! processing; never changes a pixel. Costs 56 bytes per cluster and the
    //! cluster build in setScene.
    bool clusterCulling = true;
    //! Anti-alias the final image: 16 coverage samples per edge pixel, blended
    //! in linear light (obscura/edge_coverage.h). Depth, normal, id and AO
    //! planes stay point-sampled at pixel centres either way.
    bool antialias = true;
    //! Level of detail: draw each mesh of 256+ triangles simplified (meshoptimizer,
    //! positions only, borders kept) as far as that moves its surface by at most
    //! this many pixels on screen, estimated per draw from its bounding sphere;
    //! primitive ids keep naming the full mesh's triangles. 0: always the full
    //! meshes. The levels of a mesh are built on its first frame drawn with it.
    float lodPixelError = 0.0f;
    LogSink log;  //!< warnings (rejected draws) and the reason of every failed call
};

//! Wall time of each stage of the last frame, milliseconds.
struct FrameTimings {
    double vertexMs = 0, setupMs = 0, rasterMs = 0;
    double gbufferMs = 0;    //!< everything up to a finished G-buffer
    AoTimings ao;            //!< per post-fx pass
    double postfxMs = 0;     //!< all AO passes
    double compositeMs = 0;
    double antialiasMs = 0;  //!< edge coverage (raster.coverageMs) plus the resolve
    double blendMs = 0;      //!< the alpha-blended draws: their raster, shading and blend
    double frameMs = 0;      //!< the whole frame
    RasterStats raster;
    uint32_t rejectedDraws = 0;  //!< draws naming a missing mesh, plus the rasterizer's rejections
};

//! A caller-owned final image: settings.width x settings.height RGBA8 (sRGB,
//! R in the low byte), `stride` pixels between rows.
struct RgbaTarget {
    uint32_t* pixels = nullptr;
    int stride = 0;
};

//! Why `camera` cannot be rendered (names the field and the problem), or
//! null: eye, target and up finite; eye and target apart; up neither zero nor
//! parallel to the view direction; 0 < near < far; 0 < fov < 180; a finite
//! view matrix (eye and target within ~1e19 of the origin).
const char* cameraProblem(const Camera& camera);

glm::mat4 viewMatrix(const Camera& camera);
glm::mat4 projectionMatrix(const Camera& camera, int width, int height);

//! The renderer: owns its scratch and output buffers, borrows the scene.
//! Every call returns a Status and throws nothing: a failed allocation is
//! kOutOfMemory, and the renderer stays usable (a later call with memory
//! available succeeds). Not thread-safe on one instance; distinct instances
//! are independent.
class FrameRenderer {
public:
    explicit FrameRenderer(const FrameSettings& settings);
    ~FrameRenderer();
    FrameRenderer(const FrameRenderer&) = delete;
    FrameRenderer& operator=(const FrameRenderer&) = delete;

    //! Uploads a scene: its meshes, materials and textures are used by every
    //! later frame and must outlive the renderer's use of them (they are borrowed,
    //! not copied). Its instances are the default draw list. With clusterCulling
    //! (the default) the meshes' cluster bounds are computed here: after moving a
    //! mesh's vertices in place, call updateMesh (a stale box could cull
    //! triangles that are now in view); index buffers that no longer match their
    //! clusters are detected, and such a mesh is drawn unclustered.
    Status setScene(const Scene& scene);
    //! Recomputes what setScene derived from one mesh of the uploaded scene (its
    //! clusters), after its vertices or indices changed in place.
    Status updateMesh(uint32_t mesh);
    //! Changes the output size (1..16384 each); scratch is reallocated on the next frame.
    Status resize(int width, int height);
    //! Changes AO (radius 0 = scene-scaled, resolveAoRadius) for the next frames.
    Status setAoSettings(const AoSettings& ao);
    //! Changes the lighting of the next frames.
    void setCompositeSettings(const CompositeSettings& composite);
    //! Turns anti-aliasing of the next frames on or off.
    void setAntialias(bool on);
    //! Forgets the temporal AO history (call after a camera cut).
    void resetTemporalHistory();
    //! Renders the scene's own instances.
    Status render(const Camera& camera, Scheduler& scheduler, FrameTimings* timings = nullptr);
    //! Renders a per-frame draw list (mesh, material, world transform) over the
    //! uploaded scene, as a game does. Draws naming a missing mesh or with a
    //! non-finite transform are skipped and counted in timings->rejectedDraws;
    //! the frame still completes. With `target`, the final image goes to the
    //! caller's buffer instead of image(). No allocation once the draw list and
    //! sizes have been seen before.
    Status renderDraws(const Camera& camera, const Instance* draws, uint32_t numDraws, Scheduler& scheduler,
                       FrameTimings* timings = nullptr, const RgbaTarget* target = nullptr);

    //! Lights the last frame again with `ao` (width x height, 1 = open; e.g. ray-traced
    //! AO) in place of its SSAO, into image(): the same lights, materials, anti-aliasing
    //! and blended layers. kInvalidArgument when no frame of this size came before.
    Status composeWithAo(const PlaneView& ao, Scheduler& scheduler);

    //! The last frame's G-buffer.
    const GBuffer& gbuffer() const;
    //! The last frame's image: RGBA8 sRGB, width x height, R in the low byte.
    const std::vector<uint32_t>& image() const;
    //! The last frame's AO planes.
    const AoPipeline& ao() const;
    //! The AO radius used (resolves ao.radius = 0 against the scene bounds).
    float aoRadius() const;
    const FrameSettings& settings() const;

private:
    struct Impl;
    std::unique_ptr<Impl> mImpl;
};

}  // namespace obscura
