// The embedding API: a per-frame draw list over an uploaded scene, resize,
// caller-owned output, bad draws rejected while the frame completes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "obscura/builtin_scenes.h"
#include "obscura/frame_renderer.h"
#include "obscura/image_compare.h"
#include "obscura/image_io.h"
#include "thread_pool.h"

namespace obscura {
namespace {

FrameSettings sized(int width, int height) {
    FrameSettings s;
    s.width = width;
    s.height = height;
    return s;
}

std::string imageHash(const std::vector<uint32_t>& image, int w, int h) {
    return pixelHash(w, h, "rgba8", image.data(), size_t(w) * 4, size_t(w) * 4);
}

TEST(Api, DrawListMatchesTheSceneWithTheSameInstances) {
    const Scene scene = *makeBuiltinScene("sphere-plane", 1.0f);
    const Camera cam = *scene.defaultCamera;
    // The same scene with the ball moved, as a scene of its own...
    Scene moved = scene;
    moved.instances[1].world = glm::translate(glm::mat4(1.0f), glm::vec3(1.5f, 0.0f, -0.5f));
    const FrameSettings s = sized(96, 64);
    FrameRenderer a(s), b(s);
    ASSERT_TRUE(a.setScene(moved).ok());
    test::ThreadPool pool(1);
    ASSERT_TRUE(a.render(cam, pool).ok());
    // ...and as a per-frame draw list over the original upload.
    ASSERT_TRUE(b.setScene(scene).ok());
    ASSERT_TRUE(b.render(cam, pool).ok());
    const std::string before = imageHash(b.image(), 96, 64);
    ASSERT_TRUE(b.renderDraws(cam, moved.instances.data(), uint32_t(moved.instances.size()), pool).ok());
    EXPECT_EQ(imageHash(b.image(), 96, 64), imageHash(a.image(), 96, 64));
    EXPECT_NE(imageHash(b.image(), 96, 64), before) << "moving the ball changes the image";
}

// Lighting a frame again with an AO plane of its own (the CLI's --ao reference):
// with AO 1 everywhere it must be the frame rendered without AO, lights, materials,
// anti-aliasing and blended layers included (the materials scene has all of them).
TEST(Api, ComposeWithAoLightsTheFrameAsItsOwnAoWould) {
    const Scene scene = *makeBuiltinScene("materials", 0.25f);
    const Camera cam = *scene.defaultCamera;
    const int w = 120, h = 68;
    SerialScheduler serial;
    FrameSettings noAo = sized(w, h);
    noAo.ao.enabled = false;
    FrameRenderer plain(noAo), relit(sized(w, h));
    ASSERT_TRUE(plain.setScene(scene).ok());
    ASSERT_TRUE(plain.render(cam, serial).ok());
    ASSERT_TRUE(relit.setScene(scene).ok());
    const std::vector<float> open(size_t(w) * h, 1.0f);
    EXPECT_EQ(relit.composeWithAo(PlaneView{open.data(), w, h, w}, serial).code, StatusCode::kInvalidArgument) << "no frame yet";
    ASSERT_TRUE(relit.render(cam, serial).ok());
    const std::string withSsao = imageHash(relit.image(), w, h);
    EXPECT_EQ(relit.composeWithAo(PlaneView{open.data(), w - 1, h, w}, serial).code, StatusCode::kInvalidArgument) << "wrong size";
    ASSERT_TRUE(relit.composeWithAo(PlaneView{open.data(), w, h, w}, serial).ok());
    EXPECT_EQ(imageHash(relit.image(), w, h), imageHash(plain.image(), w, h));
    EXPECT_NE(imageHash(relit.image(), w, h), withSsao) << "the SSAO darkens the frame somewhere";
}

TEST(Api, ResizeAndCallerOwnedImage) {
    const Scene scene = *makeBuiltinScene("sphere-plane", 1.0f);
    const FrameSettings s = sized(64, 48);
    FrameRenderer r(s);
    ASSERT_TRUE(r.setScene(scene).ok());
    SerialScheduler serial;
    ASSERT_TRUE(r.render(*scene.defaultCamera, serial).ok());
    EXPECT_EQ(r.image().size(), 64u * 48u);
    ASSERT_TRUE(r.resize(100, 30).ok());
    EXPECT_EQ(r.resize(0, 30).code, StatusCode::kInvalidArgument);
    ASSERT_TRUE(r.render(*scene.defaultCamera, serial).ok());
    EXPECT_EQ(r.gbuffer().width(), 100);
    EXPECT_EQ(r.image().size(), 100u * 30u);
    const std::vector<uint32_t> own = r.image();
    // The caller's buffer with padding between rows gets the same pixels.
    std::vector<uint32_t> mine(size_t(128) * 30, 0xDEADBEEFu);
    const RgbaTarget target{mine.data(), 128};
    ASSERT_TRUE(r.renderDraws(*scene.defaultCamera, scene.instances.data(), uint32_t(scene.instances.size()), serial, nullptr,
                              &target).ok());
    for (int y = 0; y < 30; ++y)
        for (int x = 0; x < 128; ++x)
            ASSERT_EQ(mine[size_t(y) * 128 + x], x < 100 ? own[size_t(y) * 100 + x] : 0xDEADBEEFu) << x << "," << y;
}

TEST(Api, BadDrawsAreRejectedAndTheFrameCompletes) {
    const Scene scene = *makeBuiltinScene("sphere-plane", 1.0f);
    const FrameSettings s = sized(64, 48);
    FrameRenderer r(s);
    ASSERT_TRUE(r.setScene(scene).ok());
    std::vector<Instance> draws = scene.instances;
    draws.push_back({99, 0, glm::mat4(1.0f)});  // no such mesh
    Instance nan = scene.instances[1];
    nan.world[3][0] = std::nanf("");
    draws.push_back(nan);
    SerialScheduler serial;
    FrameTimings t;
    ASSERT_TRUE(r.renderDraws(*scene.defaultCamera, draws.data(), uint32_t(draws.size()), serial, &t).ok());
    EXPECT_EQ(t.rejectedDraws, 2u);
    FrameRenderer clean(s);
    ASSERT_TRUE(clean.setScene(scene).ok());
    ASSERT_TRUE(clean.render(*scene.defaultCamera, serial).ok());
    EXPECT_EQ(imageHash(r.image(), 64, 48), imageHash(clean.image(), 64, 48)) << "the good draws render as without the bad ones";
}

struct LogRecord {
    std::vector<std::pair<LogLevel, std::string>> lines;
    LogSink sink() {
        return {[](void* self, LogLevel level, const char* m) { static_cast<LogRecord*>(self)->lines.emplace_back(level, m); },
                this};
    }
};

// Rejected draws are said once (when their count changes), failures with their reason.
TEST(Api, TheLogCallbackHearsRejectedDrawsAndFailures) {
    const Scene scene = *makeBuiltinScene("sphere-plane", 1.0f);
    LogRecord log;
    FrameSettings s = sized(64, 48);
    s.log = log.sink();
    FrameRenderer r(s);
    ASSERT_TRUE(r.setScene(scene).ok());
    std::vector<Instance> draws = scene.instances;
    draws.push_back({99, 0, glm::mat4(1.0f)});
    SerialScheduler serial;
    for (int frame = 0; frame < 3; ++frame)
        ASSERT_TRUE(r.renderDraws(*scene.defaultCamera, draws.data(), uint32_t(draws.size()), serial).ok());
    ASSERT_EQ(log.lines.size(), 1u);
    EXPECT_EQ(log.lines[0].first, LogLevel::kWarning);
    EXPECT_NE(log.lines[0].second.find("1 of 3 draws rejected"), std::string::npos) << log.lines[0].second;
    Camera bad = *scene.defaultCamera;
    bad.target = bad.eye;
    const Status failed = r.render(bad, serial);
    ASSERT_FALSE(failed.ok());
    ASSERT_EQ(log.lines.size(), 2u);
    EXPECT_EQ(log.lines[1].first, LogLevel::kError);
    EXPECT_EQ(log.lines[1].second, failed.message);
}

// The SIMD target is a setting: OBSCURA_SIMD is the CLI's business, not the library's.
TEST(Api, TheLibraryReadsNoEnvironment) {
    if (!simdTargetSupported(SimdTarget::kSse4)) GTEST_SKIP() << "this CPU has only the scalar target";
    ::setenv("OBSCURA_SIMD", "scalar", 1);
    const SimdTarget best = resolveSimdTarget(SimdTarget::kBest);
    ::unsetenv("OBSCURA_SIMD");
    EXPECT_NE(best, SimdTarget::kScalar);
    EXPECT_EQ(resolveSimdTarget(SimdTarget::kScalar), SimdTarget::kScalar);
}

TEST(Api, DegenerateCamerasAreClearErrors) {
    const Scene scene = *makeBuiltinScene("sphere-plane", 1.0f);
    const FrameSettings s = sized(32, 24);
    FrameRenderer r(s);
    ASSERT_TRUE(r.setScene(scene).ok());
    SerialScheduler serial;
    const Camera good = *scene.defaultCamera;
    ASSERT_TRUE(r.render(good, serial).ok());
    EXPECT_EQ(cameraProblem(good), nullptr);
    auto expectError = [&](const Camera& c, const char* words) {
        const Status st = r.render(c, serial);
        EXPECT_EQ(st.code, StatusCode::kInvalidArgument) << words;
        EXPECT_NE(st.message.find(words), std::string::npos) << "message: " << st.message;
    };
    Camera c = good;
    c.target = c.eye;
    expectError(c, "eye and target are the same point");
    c = good;
    c.up = glm::vec3(0.0f);
    expectError(c, "up is zero or parallel");
    c = good;
    c.up = 3.0f * (c.target - c.eye);  // looking straight along up
    expectError(c, "up is zero or parallel");
    c = good;
    c.eye.y = std::nanf("");
    expectError(c, "must be finite");
    c = good;
    c.nearPlane = c.farPlane;
    expectError(c, "nearPlane");
    c = good;
    c.fovYDegrees = 180.0f;
    expectError(c, "fovYDegrees");
    // Looking straight down with a sideways up is fine.
    c = good;
    c.target = c.eye - glm::vec3(0.0f, 1.0f, 0.0f);
    c.up = glm::vec3(0.0f, 0.0f, -1.0f);
    EXPECT_TRUE(r.render(c, serial).ok());
    // Coordinates whose squares overflow a float: the view matrix cannot be built.
    c = good;
    c.eye = glm::vec3(0.0f, 0.0f, 1e20f);
    c.target = glm::vec3(1e20f, 0.0f, 1e20f);
    expectError(c, "too far out for a float view matrix");
}

// A mesh near 1e20: the squared distances overflow a float, the bounds must not
// (the AO radius and the framing camera come from them).
TEST(Api, BoundsOfFarGeometryStayFinite) {
    Scene scene;
    Mesh mesh;
    mesh.positions = {0.0f, 0.0f, 1e20f, 1e20f, 0.0f, 1e20f, 0.0f, 1e20f, 1e20f};
    mesh.indices = {0, 1, 2};
    scene.meshes.push_back(mesh);
    scene.instances.push_back(Instance{});
    const BoundingSphere b = scene.bounds();
    // Centre of the box (5e19, 5e19, 1e20); every vertex is sqrt(2) * 5e19 from it.
    EXPECT_FLOAT_EQ(b.center.x, 5e19f);
    EXPECT_FLOAT_EQ(b.center.y, 5e19f);
    EXPECT_FLOAT_EQ(b.center.z, 1e20f);
    EXPECT_NEAR(b.radius / 7.0710678e19f, 1.0f, 1e-6f);
    // Beyond half the float range the box's centre and radius still come out finite.
    scene.meshes[0].positions = {-3e38f, 0.0f, 0.0f, 3e38f, 0.0f, 0.0f, 0.0f, 3e38f, 0.0f};
    const BoundingSphere huge = scene.bounds();
    EXPECT_TRUE(std::isfinite(huge.center.x) && std::isfinite(huge.center.y) && std::isfinite(huge.radius));
    EXPECT_EQ(huge.center.x, 0.0f);
}

}  // namespace
}  // namespace obscura
