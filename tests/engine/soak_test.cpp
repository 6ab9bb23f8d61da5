// A long run in one process: a moving camera, the size and the AO settings
// changing every `period` frames through a fixed cycle. Once every size and
// setting has been seen, resident memory and open file descriptors stay flat.
// CI runs 3,000 frames; the documented long run sets OBSCURA_SOAK_FRAMES=100000.
#include <gtest/gtest.h>

#include <dirent.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "camera_path.h"
#include "obscura/builtin_scenes.h"
#include "obscura/frame_renderer.h"
#include "thread_pool.h"

namespace obscura {
namespace {

size_t residentBytes() {
    long pages = 0, resident = 0;
    if (FILE* f = std::fopen("/proc/self/statm", "r")) {
        if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
        std::fclose(f);
    }
    return size_t(resident) * size_t(sysconf(_SC_PAGESIZE));
}

int openFileDescriptors() {
    int n = 0;
    if (DIR* d = opendir("/proc/self/fd")) {
        while (readdir(d)) ++n;
        closedir(d);
    }
    return n;
}

TEST(Soak, MemoryAndFileDescriptorsStayFlat) {
    const char* env = std::getenv("OBSCURA_SOAK_FRAMES");
    const int frames = env ? std::max(1000, std::atoi(env)) : 3000;
    constexpr int period = 100;
    const std::pair<int, int> sizes[] = {{320, 180}, {96, 64}, {257, 131}, {160, 90}};
    const Scene scene = *makeBuiltinScene("default", 0.25f);
    FrameSettings settings;
    settings.width = 320;
    settings.height = 180;
    FrameRenderer renderer(settings);
    ASSERT_TRUE(renderer.setScene(scene).ok());
    test::ThreadPool pool(1);
    const int cycle = period * 8;  // 4 sizes x (AO half + temporal, AO quarter)
    size_t residentAfterWarmUp = 0;
    int descriptorsAfterWarmUp = 0;
    for (int f = 0; f < frames; ++f) {
        if (f % period == 0) {
            const int step = (f / period) % 8;
            ASSERT_TRUE(renderer.resize(sizes[step % 4].first, sizes[step % 4].second).ok());
            AoSettings ao;
            ao.radius = 0.0f;
            ao.resolution = step < 4 ? AoResolution::kHalf : AoResolution::kQuarter;
            ao.temporal = step < 4;
            ASSERT_TRUE(renderer.setAoSettings(ao).ok());
        }
        ASSERT_TRUE(renderer.render(test::orbit(*scene.defaultCamera, f, 0.01f), pool).ok()) << "frame " << f;
        if (f == cycle - 1) {
            residentAfterWarmUp = residentBytes();
            descriptorsAfterWarmUp = openFileDescriptors();
        }
    }
    const size_t resident = residentBytes();
    std::printf("%d frames: resident %.1f MB after the first cycle, %.1f MB at the end; %d file descriptors\n", frames,
                double(residentAfterWarmUp) / 1e6, double(resident) / 1e6, openFileDescriptors());
    EXPECT_LE(resident, residentAfterWarmUp + (size_t(1) << 20)) << "resident memory grew by more than 1 MiB";
    EXPECT_EQ(openFileDescriptors(), descriptorsAfterWarmUp);
}

}  // namespace
}  // namespace obscura
