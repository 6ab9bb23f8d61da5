// Temporal AO accumulation: the first frame is the single-frame result, a
// disoccluded pixel takes the current frame only, and sequences are deterministic.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "obscura/builtin_scenes.h"
#include "obscura/frame_renderer.h"
#include "obscura/image_io.h"
#include "obscura/tbb_scheduler.h"

namespace obscura {
namespace {

Camera orbitCamera(const Camera& base, float degrees) {
    Camera c = base;
    const float a = degrees * 3.14159265f / 180.0f;
    const glm::vec3 d = base.eye - base.target;
    c.eye = base.target + glm::vec3(d.x * std::cos(a) + d.z * std::sin(a), d.y, -d.x * std::sin(a) + d.z * std::cos(a));
    return c;
}

std::vector<float> aoPlane(const FrameRenderer& r) {
    const PlaneView p = r.ao().ao();
    std::vector<float> v(size_t(p.width) * p.height);
    for (int y = 0; y < p.height; ++y) std::memcpy(v.data() + size_t(y) * p.width, p.data + size_t(y) * p.stride, size_t(p.width) * 4);
    return v;
}

TEST(Temporal, FirstFrameIsTheSingleFrameResult) {
    const Scene scene = *makeBuiltinScene("sphere-plane", 1.0f);
    FrameSettings s;
    s.width = 96;
    s.height = 64;
    FrameRenderer plain(s);
    s.ao.temporal = true;
    FrameRenderer temporal(s);
    ASSERT_TRUE(plain.setScene(scene).ok());
    ASSERT_TRUE(temporal.setScene(scene).ok());
    SerialScheduler sched;
    ASSERT_TRUE(plain.render(*scene.defaultCamera, sched).ok());
    ASSERT_TRUE(temporal.render(*scene.defaultCamera, sched).ok());
    EXPECT_EQ(aoPlane(plain), aoPlane(temporal));
}

// After a cut to a view with nothing in common with the last one, every pixel is
// disoccluded: the result must be exactly the current frame's (no history used).
TEST(Temporal, RejectedHistoryLeavesTheCurrentFrame) {
    const Scene scene = *makeBuiltinScene("default", 0.2f);
    FrameSettings s;
    s.width = 96;
    s.height = 64;
    s.ao.temporal = true;
    FrameRenderer r(s);
    ASSERT_TRUE(r.setScene(scene).ok());
    SerialScheduler sched;
    for (int f = 0; f < 4; ++f) ASSERT_TRUE(r.render(*scene.defaultCamera, sched).ok());
    Camera away = *scene.defaultCamera;  // look at the opposite wall
    away.target = away.eye + (away.eye - away.target);
    ASSERT_TRUE(r.render(away, sched).ok());
    FrameRenderer fresh(s);
    ASSERT_TRUE(fresh.setScene(scene).ok());
    // Same frame count (so the same kernel rotation), but its history forgotten.
    for (int f = 0; f < 4; ++f) ASSERT_TRUE(fresh.render(*scene.defaultCamera, sched).ok());
    fresh.resetTemporalHistory();
    ASSERT_TRUE(fresh.render(away, sched).ok());
    EXPECT_EQ(aoPlane(r), aoPlane(fresh));
}

TEST(Temporal, OrbitSequenceIsDeterministic) {
    const Scene scene = *makeBuiltinScene("default", 0.2f);
    auto run = [&](unsigned threads, SimdTarget simd) {
        FrameSettings s;
        s.width = 141;
        s.height = 80;
        s.simd = simd;
        s.ao.temporal = true;
        FrameRenderer r(s);
        EXPECT_TRUE(r.setScene(scene).ok());
        TbbScheduler sched(threads);
        for (int f = 0; f < 5; ++f) EXPECT_TRUE(r.render(orbitCamera(*scene.defaultCamera, 3.0f * float(f)), sched).ok());
        return aoPlane(r);
    };
    const auto reference = run(1, SimdTarget::kScalar);
    EXPECT_EQ(run(3, SimdTarget::kBest), reference);
    EXPECT_EQ(run(2, SimdTarget::kSse4), reference);
}

}  // namespace
}  // namespace obscura
