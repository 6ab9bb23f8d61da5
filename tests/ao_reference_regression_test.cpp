// SSAO quality regression: default settings against the ray-traced reference on
// two scenes at small size. Fails if the error rises above the recorded bound
// (measured when the defaults were chosen, docs/ao-sweep.md, plus a margin).
#include <gtest/gtest.h>

#include <cstdio>

#include "obscura/ao_metrics.h"
#include "obscura/builtin_scenes.h"
#include "obscura/frame_renderer.h"
#include "obscura/reference_ao.h"

namespace obscura {
namespace {

AoErrorMetrics measure(const char* name, float detail) {
    const Scene scene = *makeBuiltinScene(name, detail);
    FrameSettings s;
    s.width = 240;
    s.height = 135;
    FrameRenderer r(s);
    EXPECT_TRUE(r.setScene(scene).ok());
    SerialScheduler sched;
    EXPECT_TRUE(r.render(*scene.defaultCamera, sched).ok());
    ReferenceAoTracer tracer;
    EXPECT_TRUE(tracer.build(scene).ok());
    ReferenceAoSettings rs;
    rs.radius = r.aoRadius();
    rs.rays = 256;
    std::vector<float> ref(size_t(s.width) * s.height), mask(ref.size());
    EXPECT_TRUE(tracer.renderImage(r.gbuffer().view(), *scene.defaultCamera, rs, ref.data(), sched).ok());
    for (size_t i = 0; i < mask.size(); ++i) mask[i] = r.gbuffer().view().depth[i];
    const AoErrorMetrics m = aoErrorMetrics(r.ao().ao().data, ref.data(), mask.data(), s.width, s.height);
    std::printf("%s: rmse %.4f bias %.4f pearson %.4f ssim %.4f fit_rmse %.4f\n", name, m.rmse, m.bias, m.pearson, m.ssim,
                m.fitRmse);
    return m;
}

TEST(AoQuality, DefaultSettingsStayCloseToTheReference) {
    if (!referenceAoAvailable()) GTEST_SKIP() << "built without Embree";
    const AoErrorMetrics room = measure("default", 0.25f);
    EXPECT_LT(room.fitRmse, 0.085);
    EXPECT_GT(room.ssim, 0.78);
    EXPECT_LT(std::fabs(room.bias), 0.03);
    const AoErrorMetrics ball = measure("sphere-plane", 1.0f);
    EXPECT_LT(ball.fitRmse, 0.045);
    EXPECT_GT(ball.ssim, 0.95);
    EXPECT_LT(std::fabs(ball.bias), 0.02);
}

}  // namespace
}  // namespace obscura
