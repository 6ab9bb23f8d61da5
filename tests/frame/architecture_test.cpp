// Whole frames of built-in scenes through FrameRenderer (raster, AO, lights
// and materials, anti-aliasing): the same bits on x86-64 and aarch64, for
// every SIMD target of each. tools/scripts/test-aarch64.sh runs this under
// qemu. With levels of detail the frames are the same on every target of an
// architecture but not across them: the levels come from Debian's build of
// meshoptimizer, whose arithmetic differs between the two (docs/determinism.md).
#include <gtest/gtest.h>

#include <string>

#include "hash_util.h"
#include "obscura/builtin_scenes.h"
#include "obscura/frame_renderer.h"

namespace obscura {
namespace {

struct Case {
    const char* scene;
    float detail;
    int width, height;
    bool antialias;
    float lodPixels;
    uint64_t expected;         // x86-64's hash of the image and the G-buffer planes
    uint64_t expectedAarch64;  // aarch64's, where it differs (levels of detail); 0: the same
};

uint64_t frameHash(const Case& c, SimdTarget simd) {
    const Scene scene = *makeBuiltinScene(c.scene, c.detail);
    FrameSettings s;
    s.width = c.width;
    s.height = c.height;
    s.simd = simd;
    s.antialias = c.antialias;
    s.lodPixelError = c.lodPixels;
    FrameRenderer r(s);
    EXPECT_TRUE(r.setScene(scene).ok());
    SerialScheduler serial;
    EXPECT_TRUE(r.render(*scene.defaultCamera, serial).ok());
    const GBufferConstView g = r.gbuffer().view();
    const size_t bytes = size_t(c.width) * size_t(c.height) * 4;
    uint64_t h = test::fnv1a(test::kFnvBasis, r.image().data(), bytes);
    for (const void* plane : {static_cast<const void*>(g.depth), static_cast<const void*>(g.normal), static_cast<const void*>(g.albedo),
                              static_cast<const void*>(g.primId)})
        h = test::fnv1a(h, plane, bytes);
    return h;
}

TEST(Architecture, SameFramesOnEveryArchitecture) {
    const Case cases[] = {
        // Widths whose last vector is partial for 4, 8 and 16 lanes alike, but one.
        {"default", 0.25f, 150, 90, true, 0.0f, 0x0eecc78780de18baull, 0},
        {"default", 0.25f, 160, 90, false, 1.0f, 0x5e1e2d52a5c1fb37ull, 0xd8e17f4c72b95a4cull},
        {"materials", 0.25f, 118, 68, true, 0.0f, 0xe3749b62c4da6c24ull, 0},
        {"sphere-plane", 1.0f, 94, 64, true, 1.0f, 0xe4436514aece74e0ull, 0x72351b1389d4320dull},
    };
    for (const Case& c : cases) {
        const std::string name = std::string(c.scene) + (c.antialias ? " aa" : "") + (c.lodPixels > 0.0f ? " lod" : "");
        uint64_t first = 0;
        for (SimdTarget t : kAllSimdTargets) {
            if (!simdTargetSupported(t)) continue;
            const uint64_t h = frameHash(c, t);
            if (first == 0) first = h;
            EXPECT_EQ(h, first) << name << ": " << simdTargetName(t) << " differs from the first target";
#if defined(__aarch64__)
            const uint64_t expected = c.expectedAarch64 ? c.expectedAarch64 : c.expected;
#else
            const uint64_t expected = c.expected;
#endif
            EXPECT_EQ(h, expected) << name << ", " << simdTargetName(t) << ": not the recorded bits (hash 0x" << std::hex << h << ")";
        }
    }
}

}  // namespace
}  // namespace obscura
