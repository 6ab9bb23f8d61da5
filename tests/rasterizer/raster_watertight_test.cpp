// Watertightness: meshes whose triangles share edges cover every pixel inside
// exactly once. Each triangle is rendered alone and the hits are counted.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include "test_util.h"

namespace obscura {
namespace {

using test::Geometry;

// Renders every triangle of `g` on its own and returns per-pixel hit counts.
std::vector<int> hitCounts(const Geometry& g, int width, int height, const glm::mat4& view, const glm::mat4& proj,
                           CullMode cull) {
    SerialScheduler sched;
    Rasterizer r;
    GBuffer gb(width, height);
    std::vector<int> hits(size_t(width) * height, 0);
    for (size_t t = 0; t < g.indices.size() / 3; ++t) {
        DrawCall d = g.draw(cull);
        d.indices = g.indices.data() + 3 * t;
        d.numIndices = 3;
        RasterFrame f;
        f.draws = &d;
        f.numDraws = 1;
        f.view = view;
        f.projection = proj;
        EXPECT_TRUE(r.render(f, gb.view(), sched).ok());
        const auto v = gb.view();
        for (int i = 0; i < width * height; ++i) hits[i] += v.primId[i] != kNoPrimitive;
    }
    return hits;
}

// A pixel whose centre is farther than `margin` pixels from the region's
// outline must be hit exactly once inside and never outside.
struct Expect {
    int wrongInside = 0, outsideHits = 0, insidePixels = 0;
};

TEST(RasterWatertight, FanAroundPixelCentre) {
    // 24 triangles sharing a centre vertex placed exactly on the centre of pixel (31, 29).
    const int W = 64, H = 64;
    Geometry g;
    const glm::mat4 proj = test::exactProjection();
    auto clipX = [&](float px) { return 2.0f * px / W - 1.0f; };
    auto clipY = [&](float py) { return 1.0f - 2.0f * py / H; };
    const uint32_t c = g.vertex(clipX(31.5f), clipY(29.5f), -1.0f);
    const int n = 24;
    for (int i = 0; i < n; ++i) {
        const float a = 2.0f * 3.14159265f * float(i) / float(n);
        g.vertex(clipX(31.5f + 20.0f * std::cos(a)), clipY(29.5f + 20.0f * std::sin(a)), -1.0f);
    }
    for (int i = 0; i < n; ++i) g.tri(c, 1 + uint32_t(i), 1 + uint32_t((i + 1) % n));
    const auto hits = hitCounts(g, W, H, glm::mat4(1.0f), proj, CullMode::kNone);
    int inside = 0;
    for (int y = 0; y < H; ++y) {
        for (int x = 0; x < W; ++x) {
            const float r = std::hypot(float(x) + 0.5f - 31.5f, float(y) + 0.5f - 29.5f);
            const int h = hits[size_t(y) * W + x];
            if (r < 19.0f) { EXPECT_EQ(h, 1) << x << "," << y; ++inside; }
            if (r > 20.5f) {
                EXPECT_EQ(h, 0) << x << "," << y;
            }
            EXPECT_LE(h, 1) << x << "," << y;
        }
    }
    EXPECT_EQ(hits[size_t(29) * W + 31], 1);  // the shared centre itself
    EXPECT_GT(inside, 1000);
}

// A jittered grid in perspective, crossing tile boundaries and the near plane.
TEST(RasterWatertight, JitteredGridThroughNearPlane) {
    const int W = 200, H = 150;
    Geometry g;
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> jitter(-0.1f, 0.1f);  // < a third of a cell: no folds
    const int n = 24;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const bool border = i == 0 || j == 0 || i == n || j == n;
            g.vertex(-4.0f + 8.0f * float(i) / n + (border ? 0 : jitter(rng)), 0.0f,
                     -8.0f + 9.0f * float(j) / n + (border ? 0 : jitter(rng)));  // z up to +1: behind the eye
        }
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const uint32_t a = uint32_t(j * (n + 1) + i), b = a + 1, c = a + uint32_t(n + 1), d = c + 1;
            g.tri(a, c, d);
            g.tri(a, d, b);
        }
    const glm::mat4 view = glm::lookAt(glm::vec3(0, 1.0f, 0), glm::vec3(0, 0.2f, -3), glm::vec3(0, 1, 0));
    const glm::mat4 proj = glm::perspective(glm::radians(70.0f), float(W) / H, 0.5f, 100.0f);
    const auto hits = hitCounts(g, W, H, view, proj, CullMode::kNone);
    int once = 0;
    for (int i = 0; i < W * H; ++i) {
        EXPECT_LE(hits[i], 1) << "pixel " << i % W << "," << i / W;
        once += hits[i] == 1;
    }
    // The plane y = 0 seen from above fills the lower part of the image; its
    // far edge (z = -8) is a straight line. Every pixel below that line is covered.
    int holes = 0;
    for (int x = 10; x < W - 10; ++x) {
        bool seen = false;
        for (int y = 0; y < H; ++y) {
            const int h = hits[size_t(y) * W + x];
            if (h) seen = true;
            else if (seen && y < H) ++holes;
        }
    }
    EXPECT_EQ(holes, 0);
    EXPECT_GT(once, W * H / 4);
}

// A closed sphere: the front faces cover its silhouette exactly once.
TEST(RasterWatertight, SphereFrontFacesCoverSilhouetteOnce) {
    const int W = 128, H = 128;
    Geometry g;
    const int seg = 48, rings = 24;
    for (int j = 0; j <= rings; ++j)
        for (int i = 0; i <= seg; ++i) {
            const float th = 3.14159265f * float(j) / rings, ph = 2.0f * 3.14159265f * float(i) / seg;
            g.vertex(std::sin(th) * std::cos(ph), std::cos(th), -std::sin(th) * std::sin(ph));
        }
    for (int j = 0; j < rings; ++j)
        for (int i = 0; i < seg; ++i) {
            const uint32_t a = uint32_t(j * (seg + 1) + i), b = a + 1, c = a + uint32_t(seg + 1), d = c + 1;
            if (j > 0) g.tri(a, c, b);
            if (j + 1 < rings) g.tri(b, c, d);
        }
    const glm::mat4 view = glm::lookAt(glm::vec3(0.3f, 0.4f, 3.0f), glm::vec3(0), glm::vec3(0, 1, 0));
    const glm::mat4 proj = glm::perspective(glm::radians(45.0f), 1.0f, 0.1f, 10.0f);
    const auto hits = hitCounts(g, W, H, view, proj, CullMode::kBack);
    int covered = 0;
    for (int i = 0; i < W * H; ++i) {
        EXPECT_LE(hits[i], 1) << "pixel " << i % W << "," << i / W;
        covered += hits[i];
    }
    // No holes: every covered row is one contiguous run.
    for (int y = 0; y < H; ++y) {
        int first = -1, last = -1, count = 0;
        for (int x = 0; x < W; ++x)
            if (hits[size_t(y) * W + x]) { if (first < 0) first = x; last = x; ++count; }
        if (first >= 0) {
            EXPECT_EQ(count, last - first + 1) << "row " << y;
        }
    }
    EXPECT_GT(covered, 2000);
}

}  // namespace
}  // namespace obscura
