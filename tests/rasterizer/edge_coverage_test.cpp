// Edge coverage and the anti-aliasing resolve: the same bits on x86-64 and
// aarch64, for every SIMD target of each (tools/scripts/test-aarch64.sh runs
// this under qemu; the constants are x86-64's).
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "obscura/antialias.h"
#include "obscura/gbuffer.h"
#include "hash_util.h"
#include "test_util.h"

namespace obscura {
namespace {

using test::fnv1a;
using test::Geometry;

// Overlapping triangles from big to thinner than a pixel, positions from
// integers (std::uniform_real_distribution goes through long double, which is
// not the same type on both architectures).
Geometry mixedTriangles() {
    Geometry g;
    std::mt19937 rng(11);
    auto u = [&rng](int range) { return float(int(rng() % uint32_t(2 * range + 1)) - range) / 1000.0f; };
    for (int i = 0; i < 400; ++i) {
        const float size = i < 40 ? 1.0f : i < 200 ? 0.15f : 0.02f;
        const float cx = u(2500), cy = u(1800), cz = -6.0f + u(1500);
        for (int k = 0; k < 3; ++k) {
            const float dx = size * u(1000), dy = size * u(1000), dz = size * u(300);  // in this order
            g.vertex(cx + dx, cy + dy, cz + dz);
        }
        g.tri(uint32_t(3 * i), uint32_t(3 * i + 1), uint32_t(3 * i + 2));
    }
    return g;
}

TEST(EdgeCoverage, SameWordsAndResolvedPixelsOnEveryArchitecture) {
    const int W = 160, H = 112;
    const Geometry g = mixedTriangles();
    const glm::mat4 projection = glm::perspective(glm::radians(60.0f), float(W) / float(H), 0.1f, 50.0f);
    SerialScheduler sched;
    uint64_t expectedWords = 0, expectedImage = 0;
    for (SimdTarget t : kAllSimdTargets) {
        if (!simdTargetSupported(t)) continue;
        const GBuffer gb = test::renderDraws({g.draw(CullMode::kNone)}, W, H, projection, sched, t, true);
        const GBufferConstView v = gb.view();
        uint64_t words = test::kFnvBasis;
        for (const void* plane : {static_cast<const void*>(v.coverage), static_cast<const void*>(v.primId), static_cast<const void*>(v.depth)})
            words = fnv1a(words, plane, size_t(W) * H * 4);
        // The resolve on an image coloured from the triangle ids (each neighbour a different colour).
        std::vector<uint32_t> image(size_t(W) * H);
        for (size_t i = 0; i < image.size(); ++i) image[i] = v.primId[i] == kNoPrimitive ? 0xFF202020u : 0xFF000000u | (v.primId[i] * 2654435761u >> 8);
        EdgeResolver resolver;
        const uint64_t changed = resolver.resolve(v.coverage, v.stride, W, H, image.data(), W, sched);
        EXPECT_GT(changed, 500u) << "the scene has edges to blend";
        const uint64_t pixels = fnv1a(test::kFnvBasis, image.data(), image.size() * 4);
        if (expectedWords == 0) expectedWords = words, expectedImage = pixels;
        EXPECT_EQ(words, expectedWords) << simdTargetName(t) << " differs from the first target";
        EXPECT_EQ(pixels, expectedImage) << simdTargetName(t) << " differs from the first target";
        EXPECT_EQ(words, 0x7db442deb52be056ull) << simdTargetName(t) << ": not the x86-64 words (hash 0x" << std::hex << words << ")";
        EXPECT_EQ(pixels, 0x9a7477ca82ebbd92ull) << simdTargetName(t) << ": not the x86-64 pixels (hash 0x" << std::hex << pixels << ")";
    }
}

}  // namespace
}  // namespace obscura
