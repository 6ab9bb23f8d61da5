// SSAO quality regression: default settings against the ray-traced reference on
// two scenes at small size. Fails if the error rises above the recorded bound
// (measured when the defaults were chosen, docs/ao-quality.md, plus a margin).
#include <gtest/gtest.h>

#include <cstdio>

#include "obscura/ao_metrics.h"
#include "obscura/builtin_scenes.h"
#include "obscura/frame_renderer.h"
#include "obscura/reference_ao.h"

namespace obscura {
namespace {

AoErrorMetrics measure(const char* name, float detail, const Camera* view = nullptr, float radius = 0.0f) {
    const Scene scene = *makeBuiltinScene(name, detail);
    const Camera camera = view ? *view : *scene.defaultCamera;
    FrameSettings s;
    s.width = 240;
    s.height = 135;
    if (radius > 0.0f) s.ao.radius = radius;
    FrameRenderer r(s);
    EXPECT_TRUE(r.setScene(scene).ok());
    SerialScheduler sched;
    EXPECT_TRUE(r.render(camera, sched).ok());
    ReferenceAoTracer tracer;
    EXPECT_TRUE(tracer.build(scene).ok());
    ReferenceAoSettings rs;
    rs.radius = r.aoRadius();
    rs.rays = 256;
    std::vector<float> ref(size_t(s.width) * s.height), mask(ref.size());
    EXPECT_TRUE(tracer.renderImage(r.gbuffer().view(), camera, rs, ref.data(), sched).ok());
    for (size_t i = 0; i < mask.size(); ++i) mask[i] = r.gbuffer().view().depth[i];
    const AoErrorMetrics m = aoErrorMetrics(r.ao().ao().data, ref.data(), mask.data(), s.width, s.height);
    std::printf("%s: rmse %.4f bias %.4f pearson %.4f ssim %.4f fit_rmse %.4f\n", name, m.rmse, m.bias, m.pearson, m.ssim,
                m.fitRmse);
    return m;
}

TEST(AoReferenceRegression, DefaultSettingsStayCloseToTheReference) {
    if (!referenceAoAvailable()) GTEST_SKIP() << "built without Embree";
    const AoErrorMetrics room = measure("default", 0.25f);
    EXPECT_LT(room.fitRmse, 0.076);  // measured 0.0738
    EXPECT_GT(room.ssim, 0.78);      // 0.797
    EXPECT_LT(std::fabs(room.bias), 0.03);
    const AoErrorMetrics ball = measure("sphere-plane", 1.0f);
    EXPECT_LT(ball.fitRmse, 0.033);  // 0.0314
    EXPECT_GT(ball.ssim, 0.965);     // 0.973
    EXPECT_LT(std::fabs(ball.bias), 0.02);
}

// Three views of the held-out half of the evaluation corpus (scenes/ao-corpus/views.txt,
// the same cameras and radii): scenes no default was chosen on. Bounds a few per cent
// above the values measured at this size (docs/ao-quality.md).
TEST(AoReferenceRegression, HeldOutCorpusViewsStayCloseToTheReference) {
    if (!referenceAoAvailable()) GTEST_SKIP() << "built without Embree";
    const Camera bracket{.eye = {0.16f, 0.14f, 0.2f}, .target = {0.0f, 0.03f, 0.0f}, .fovYDegrees = 40.0f, .nearPlane = 0.01f, .farPlane = 3.0f};
    const Camera tableTop{.eye = {0.3f, 1.25f, 0.45f}, .target = {0.05f, 0.75f, 0.0f}, .fovYDegrees = 45.0f, .nearPlane = 0.02f, .farPlane = 20.0f};
    const Camera hallLow{.eye = {-13.0f, 0.5f, -1.5f}, .target = {10.0f, 1.0f, -3.2f}, .fovYDegrees = 60.0f, .nearPlane = 0.1f, .farPlane = 80.0f};
    const AoErrorMetrics a = measure("bracket", 1.0f, &bracket, 0.01f);
    EXPECT_LT(a.fitRmse, 0.068);  // measured 0.0657
    EXPECT_GT(a.pearson, 0.79);   // 0.804
    const AoErrorMetrics b = measure("tabletop", 1.0f, &tableTop, 0.03f);
    EXPECT_LT(b.fitRmse, 0.055);  // 0.0531
    EXPECT_GT(b.pearson, 0.745);  // 0.761
    const AoErrorMetrics c = measure("colonnade", 0.25f, &hallLow, 0.4f);
    EXPECT_LT(c.fitRmse, 0.076);  // 0.0732
    EXPECT_GT(c.pearson, 0.75);   // 0.768
}

}  // namespace
}  // namespace obscura
