// The built-in room is closed: from anywhere inside it, every pixel sees a
// surface. Random interior views at random sizes, plus the default view at the
// sizes where seams between separately tessellated grids once let background
// through (1280x720, 1366x768).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include <glm/geometric.hpp>

#include "obscura/builtin_scenes.h"
#include "obscura/frame_renderer.h"

namespace obscura {
namespace {

uint64_t backgroundPixels(const GBuffer& g) {
    const GBufferConstView v = g.view();
    uint64_t n = 0;
    for (int y = 0; y < v.height; ++y)
        for (int x = 0; x < v.width; ++x) n += v.primId[size_t(y) * size_t(v.stride) + size_t(x)] == kNoPrimitive;
    return n;
}

TEST(SceneWatertight, TheDefaultRoomShowsNoBackgroundFromInside) {
    const Scene scene = *makeBuiltinScene("default", 1.0f);
    FrameSettings settings;
    settings.ao.enabled = false;  // only the G-buffer matters
    FrameRenderer renderer(settings);
    ASSERT_TRUE(renderer.setScene(scene).ok());
    SerialScheduler serial;
    for (auto [w, h] : {std::pair{1280, 720}, {1366, 768}}) {
        ASSERT_TRUE(renderer.resize(w, h).ok());
        ASSERT_TRUE(renderer.render(*scene.defaultCamera, serial).ok());
        EXPECT_EQ(backgroundPixels(renderer.gbuffer()), 0u) << "default view at " << w << "x" << h;
    }
    // The room is 24 x 9 x 20 m. Eyes stay 0.5 m inside it, fields of view at
    // most 100 degrees and aspect ratios within 1:3, so the near plane (0.1 m)
    // clips no part of the room's shell: every ray meets a wall, the floor or the ceiling.
    std::mt19937 rng(20261223);
    std::uniform_real_distribution<float> ex(-11.5f, 11.5f), ey(0.5f, 8.5f), ez(-9.5f, 9.5f), unit(-1.0f, 1.0f),
        fov(20.0f, 100.0f), aspect(1.0f / 3.0f, 3.0f);
    std::uniform_int_distribution<int> height(9, 200);
    for (int view = 0; view < 200; ++view) {
        Camera c;
        c.eye = {ex(rng), ey(rng), ez(rng)};
        glm::vec3 d;
        do d = {unit(rng), unit(rng), unit(rng)};
        while (glm::length(d) < 0.2f || std::fabs(glm::normalize(d).y) > 0.95f);
        c.target = c.eye + glm::normalize(d);
        c.fovYDegrees = fov(rng);
        c.nearPlane = 0.1f;
        c.farPlane = 60.0f;
        const int h = height(rng), w = std::max(1, int(std::lround(float(h) * aspect(rng))));
        ASSERT_TRUE(renderer.resize(w, h).ok());
        ASSERT_TRUE(renderer.render(c, serial).ok());
        const uint64_t holes = backgroundPixels(renderer.gbuffer());
        EXPECT_EQ(holes, 0u) << "view " << view << ": " << w << "x" << h << " --eye " << c.eye.x << "," << c.eye.y << ","
                             << c.eye.z << " --target " << c.target.x << "," << c.target.y << "," << c.target.z
                             << " --fov " << c.fovYDegrees;
    }
}

}  // namespace
}  // namespace obscura
