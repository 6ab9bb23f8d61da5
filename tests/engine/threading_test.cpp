// The threaded paths with the std::thread scheduler (every synchronisation in
// it is visible to ThreadSanitizer, which tools/scripts/tsan.sh runs these
// under): a moving camera with temporal AO on a pool of workers, and two
// renderers on two threads at once, each frame equal to the serial render.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>
#include <vector>

#include "obscura/builtin_scenes.h"
#include "obscura/frame_renderer.h"
#include "camera_path.h"
#include "thread_pool.h"

namespace obscura {
namespace {

// Images of `frames` frames of an orbit, rendered on `scheduler`.
std::vector<std::vector<uint32_t>> renderOrbit(const Scene& scene, const FrameSettings& settings, int frames, Scheduler& scheduler) {
    FrameRenderer renderer(settings);
    EXPECT_TRUE(renderer.setScene(scene).ok());
    std::vector<std::vector<uint32_t>> images;
    for (int f = 0; f < frames; ++f) {
        EXPECT_TRUE(renderer.render(test::orbit(*scene.defaultCamera, f, 0.05f), scheduler).ok());
        images.push_back(renderer.image());
    }
    return images;
}

FrameSettings small(bool temporal) {
    FrameSettings s;
    s.width = 160;
    s.height = 96;
    s.ao.temporal = temporal;
    return s;
}

TEST(Threading, TemporalFramesOnAPoolMatchTheSerialOnes) {
    const Scene scene = *makeBuiltinScene("default", 0.25f);
    SerialScheduler serial;
    test::ThreadPool pool(3);
    EXPECT_TRUE(renderOrbit(scene, small(true), 6, pool) == renderOrbit(scene, small(true), 6, serial));
}

TEST(Threading, TwoRenderersOnTwoThreadsAtOnce) {
    const Scene room = *makeBuiltinScene("default", 0.25f);
    const Scene spheres = *makeBuiltinScene("sphere-plane", 1.0f);
    SerialScheduler serial;
    const auto wantA = renderOrbit(room, small(false), 4, serial), wantB = renderOrbit(spheres, small(true), 4, serial);
    std::vector<std::vector<uint32_t>> gotA, gotB;
    std::thread a([&] {
        test::ThreadPool pool(2);
        gotA = renderOrbit(room, small(false), 4, pool);
    });
    std::thread b([&] {
        test::ThreadPool pool(2);
        gotB = renderOrbit(spheres, small(true), 4, pool);
    });
    a.join();
    b.join();
    EXPECT_TRUE(gotA == wantA);
    EXPECT_TRUE(gotB == wantB);
}

}  // namespace
}  // namespace obscura
