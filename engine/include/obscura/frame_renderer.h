#pragma once
// Frame orchestration: scene -> rasterizer -> G-buffer -> post-fx -> RGBA8 image.
#include <cstdint>
#include <memory>
#include <vector>

#include <glm/mat4x4.hpp>

#include "obscura/ao.h"
#include "obscura/composite.h"
#include "obscura/gbuffer.h"
#include "obscura/rasterizer.h"
#include "obscura/scene.h"

namespace obscura {

struct FrameSettings {
    int width = 1280;                     //!< pixels, [1, 16384]
    int height = 720;                     //!< pixels, [1, 16384]
    SimdTarget simd = SimdTarget::kBest;  //!< kernel target for every stage
    CompositeSettings composite;          //!< lighting of the final image
    AoSettings ao;                        //!< ambient occlusion; ao.radius 0 = 5% of the scene's bounding radius
};

//! Wall time of each stage of the last frame, milliseconds.
struct FrameTimings {
    double vertexMs = 0, setupMs = 0, rasterMs = 0;
    double gbufferMs = 0;    //!< everything up to a finished G-buffer
    AoTimings ao;            //!< per post-fx pass
    double postfxMs = 0;     //!< all AO passes
    double compositeMs = 0;
    double frameMs = 0;      //!< the whole frame
    RasterStats raster;
};

glm::mat4 viewMatrix(const Camera& camera);
glm::mat4 projectionMatrix(const Camera& camera, int width, int height);

class FrameRenderer {
public:
    explicit FrameRenderer(const FrameSettings& settings);
    ~FrameRenderer();

    //! Builds the draw list; `scene` must outlive the renderer's use of it.
    Status setScene(const Scene& scene);
    Status render(const Camera& camera, Scheduler& scheduler, FrameTimings* timings = nullptr);

    const GBuffer& gbuffer() const { return mGBuffer; }
    //! RGBA8 sRGB, width x height, R in the low byte.
    const std::vector<uint32_t>& image() const { return mImage; }
    const AoPipeline& ao() const { return mAo; }
    //! The AO radius used (resolves ao.radius = 0 against the scene bounds).
    float aoRadius() const { return mAoRadius; }
    const FrameSettings& settings() const { return mSettings; }

private:
    FrameSettings mSettings;
    Rasterizer mRasterizer;
    AoPipeline mAo;
    GBuffer mGBuffer;
    float mAoRadius = 1.0f;
    std::vector<uint32_t> mImage;
    std::vector<DrawCall> mDraws;
    std::vector<TextureView> mTextureViews;  // one per scene texture; DrawCalls point into it
};

}  // namespace obscura
