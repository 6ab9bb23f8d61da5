// The determinism promise: identical pixels (hashed) for every thread count and
// SIMD target, for built-in scenes and a real glTF file, AO included.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <thread>

#include "obscura/builtin_scenes.h"
#include "obscura/frame_renderer.h"
#include "obscura/gltf_loader.h"
#include "obscura/image_compare.h"
#include "obscura/image_io.h"
#include "obscura/tbb_scheduler.h"

namespace obscura {
namespace {

std::map<std::string, std::string> renderHashes(const Scene& scene, const Camera& cam, unsigned threads, SimdTarget simd,
                                                const AoSettings& ao) {
    FrameSettings s;
    s.width = 141;  // a different tail for 4-, 8- and 16-lane vectors
    s.height = 117;
    s.simd = simd;
    s.ao = ao;
    FrameRenderer r(s);
    EXPECT_TRUE(r.setScene(scene).ok());
    TbbScheduler sched(threads);
    EXPECT_TRUE(r.render(cam, sched).ok());
    const GBufferConstView gb = r.gbuffer().view();
    const size_t row = size_t(gb.width) * 4, stride = size_t(gb.stride) * 4;
    std::map<std::string, std::string> h;
    h["image"] = pixelHash(s.width, s.height, "rgba8", r.image().data(), row, row);
    h["depth"] = pixelHash(gb.width, gb.height, "f32", gb.depth, row, stride);
    h["normal"] = pixelHash(gb.width, gb.height, "oct", gb.normal, row, stride);
    h["albedo"] = pixelHash(gb.width, gb.height, "rgba8", gb.albedo, row, stride);
    h["primId"] = pixelHash(gb.width, gb.height, "u32", gb.primId, row, stride);
    for (auto [name, p] : {std::pair{"ao", r.ao().ao()}, std::pair{"ao-raw", r.ao().aoRaw()}, std::pair{"ao-half", r.ao().aoHalf()}})
        h[name] = pixelHash(p.width, p.height, "f32", p.data, size_t(p.width) * 4, size_t(p.stride) * 4);
    return h;
}

TEST(Determinism, SameHashesForEveryThreadCountAndSimdTarget) {
    struct Case {
        std::string name;
        Scene scene;
        Camera camera;
    };
    std::vector<Case> cases;
    for (const char* name : {"default", "sphere-plane"}) {
        Scene s = *makeBuiltinScene(name, 0.2f);
        const Camera c = *s.defaultCamera;
        cases.push_back({name, std::move(s), c});
    }
    const std::string engine = "/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb";
    if (std::filesystem::exists(engine)) {
        GltfLoadResult r;
        ASSERT_TRUE(loadGltf(engine, {}, &r).ok());
        const Camera c = frameSphere(r.scene.bounds());
        cases.push_back({"2CylinderEngine", std::move(r.scene), c});
    }
    AoSettings jittered;  // a second AO configuration exercising the other code paths
    jittered.resolution = AoResolution::kQuarter;
    jittered.noise = AoNoise::kIgn;
    jittered.blurJitter = true;
    jittered.blurStride = 3;
    for (const Case& c : cases) {
        for (const AoSettings& ao : {AoSettings{}, jittered}) {
            const auto reference = renderHashes(c.scene, c.camera, 1, SimdTarget::kScalar, ao);
            for (unsigned threads : {1u, 2u, 3u, 8u, 64u})
                for (SimdTarget t : kAllSimdTargets) {
                    if (!simdTargetSupported(t)) continue;
                    EXPECT_EQ(renderHashes(c.scene, c.camera, threads, t, ao), reference)
                        << c.name << ", " << threads << " threads, " << simdTargetName(t);
                }
        }
    }
}

// The same pixels give the same file bytes, whenever they are written: image
// writers like to stamp the time (OpenEXR's capDate did), which the one-second
// gap between the two writes would show.
TEST(Determinism, SameFileBytesWrittenASecondApart) {
    const int w = 5, h = 3;
    std::vector<uint32_t> rgba(size_t(w) * h);
    std::vector<float> depth(size_t(w) * h);
    for (size_t i = 0; i < rgba.size(); ++i) {
        rgba[i] = 0xFF000000u | uint32_t(i * 40503u);
        depth[i] = 1.0f + float(i) / 7.0f;
    }
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("obscura-bytes-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    auto writeAll = [&](const std::string& tag) {
        EXPECT_TRUE(writeRgba8((dir / (tag + ".png")).string(), w, h, rgba.data(), w).ok());
        EXPECT_TRUE(writeRgba8((dir / (tag + ".rgba.exr")).string(), w, h, rgba.data(), w).ok());
        EXPECT_TRUE(writeFloat((dir / (tag + ".depth.exr")).string(), w, h, 1, depth.data()).ok());
        EXPECT_TRUE(writeFloat((dir / (tag + ".depth.tif")).string(), w, h, 1, depth.data()).ok());
    };
    auto bytes = [](const std::filesystem::path& p) {
        std::ifstream in(p, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    writeAll("a");
    std::this_thread::sleep_for(std::chrono::milliseconds(1100));
    writeAll("b");
    for (const char* suffix : {".png", ".rgba.exr", ".depth.exr", ".depth.tif"}) {
        const std::string a = bytes(dir / (std::string("a") + suffix)), b = bytes(dir / (std::string("b") + suffix));
        EXPECT_FALSE(a.empty()) << suffix;
        EXPECT_EQ(a, b) << suffix << " differs between two writes of the same pixels";
    }
    std::filesystem::remove_all(dir);
}

// No global mutable state: two renderers on two threads render what each renders alone.
TEST(Determinism, TwoRenderersOnTwoThreads) {
    const Scene a = *makeBuiltinScene("default", 0.2f), b = *makeBuiltinScene("sphere-plane", 1.0f);
    AoSettings quarter;
    quarter.resolution = AoResolution::kQuarter;
    const auto refA = renderHashes(a, *a.defaultCamera, 1, SimdTarget::kBest, AoSettings{});
    const auto refB = renderHashes(b, *b.defaultCamera, 1, SimdTarget::kScalar, quarter);
    std::vector<std::map<std::string, std::string>> gotA(10), gotB(10);
    std::thread ta([&] { for (auto& h : gotA) h = renderHashes(a, *a.defaultCamera, 1, SimdTarget::kBest, AoSettings{}); });
    std::thread tb([&] { for (auto& h : gotB) h = renderHashes(b, *b.defaultCamera, 1, SimdTarget::kScalar, quarter); });
    ta.join();
    tb.join();
    for (int i = 0; i < 10; ++i) {
        EXPECT_EQ(gotA[size_t(i)], refA) << "frame " << i;
        EXPECT_EQ(gotB[size_t(i)], refB) << "frame " << i;
    }
}

}  // namespace
}  // namespace obscura
