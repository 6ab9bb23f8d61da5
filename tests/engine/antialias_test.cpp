// Anti-aliasing: coverage words against analytic edges, the image against a
// 16-samples-per-pixel reference, data planes untouched, the same bits everywhere.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "obscura/builtin_scenes.h"
#include "obscura/color.h"
#include "obscura/edge_coverage.h"
#include "obscura/frame_renderer.h"
#include "test_util.h"
#include "thread_pool.h"

namespace obscura {
namespace {

using test::Geometry;

// A quad at z = -1 whose right edge is the vertical line x = edgeX in pixels
// (W x H image, 90 degree field of view: x_ndc = x_view at z = -1).
Geometry quadUpTo(double edgeX, int W, int H) {
    const double aspect = double(W) / H;
    const float right = float((2.0 * edgeX / W - 1.0) * aspect);
    Geometry g;
    g.vertex(-10.0f, -10.0f, -1.0f);
    g.vertex(right, -10.0f, -1.0f);
    g.vertex(right, 10.0f, -1.0f);
    g.vertex(-10.0f, 10.0f, -1.0f);
    g.tri(0, 1, 2);
    g.tri(0, 2, 3);
    return g;
}

GBuffer renderWithCoverage(const Geometry& g, int W, int H, SimdTarget simd = SimdTarget::kBest) {
    SerialScheduler sched;
    return test::renderDraws({g.draw(CullMode::kNone)}, W, H, glm::perspective(glm::radians(90.0f), float(W) / float(H), 0.1f, 100.0f),
                             sched, simd, true);
}

int othersSamples(uint32_t word) {
    int n = 0;
    for (int k = 0; k < kCoverageEntries; ++k) n += coverageSamples(word, k);
    return n;
}

// Samples sit at x + (i + 0.5) / 4: an edge at x = 10 + f covers, of pixel 10's
// four columns, those left of f; the pixel's centre is covered iff f > 0.5.
TEST(AntiAlias, CoverageOfAVerticalEdgeCountsTheSampleColumnsItCovers) {
    constexpr int W = 32, H = 16;
    for (const double f : {0.05, 0.2, 0.3, 0.45, 0.55, 0.7, 0.8, 0.95}) {
        const GBuffer gb = renderWithCoverage(quadUpTo(10.0 + f, W, H), W, H);
        const auto v = gb.view();
        const int columns = int(std::floor(f * 4.0 + 0.5));  // sample columns at 0.125, 0.375, ... left of f
        const bool centreCovered = f > 0.5;
        for (int y = 2; y < H - 2; ++y) {
            const uint32_t word = v.coverage[size_t(y) * W + 10];
            ASSERT_EQ(v.primId[size_t(y) * W + 10] != kNoPrimitive, centreCovered) << f;
            if (centreCovered) {
                // The background's share comes from the right neighbour.
                EXPECT_EQ(othersSamples(word), 16 - 4 * columns) << "f " << f << " y " << y;
                if (columns < 4) {
                    EXPECT_EQ(coverageDir(word, 0), int(CoverageDir::kRight));
                }
            } else {
                EXPECT_EQ(othersSamples(word), 4 * columns) << "f " << f << " y " << y;
                if (columns > 0) {
                    EXPECT_EQ(coverageDir(word, 0), int(CoverageDir::kLeft));
                }
            }
            // Pixels two away from the edge are whole.
            EXPECT_EQ(v.coverage[size_t(y) * W + 7], 0u);
            EXPECT_EQ(v.coverage[size_t(y) * W + 13], 0u);
        }
    }
}

struct Rendered {
    std::vector<uint32_t> image;
    GBuffer gbuffer;
};

Rendered renderDefault(int W, int H, bool antialias, SimdTarget simd = SimdTarget::kBest, unsigned threads = 2) {
    const Scene scene = *makeBuiltinScene("default");
    FrameSettings s;
    s.width = W;
    s.height = H;
    s.simd = simd;
    s.antialias = antialias;
    s.ao.enabled = false;
    FrameRenderer r(s);
    EXPECT_TRUE(r.setScene(scene).ok());
    test::ThreadPool sched(threads);
    EXPECT_TRUE(r.render(*scene.defaultCamera, sched).ok());
    return {r.image(), r.gbuffer()};
}

// The goal's metric at a small size: against the renderer at 4x width and
// height without anti-aliasing, box-filtered in linear light, the sRGB RMSE
// within 2 px of a silhouette is at most a third of the point-sampled image's.
TEST(AntiAlias, SilhouettesMatchASupersampledReference) {
    constexpr int W = 960, H = 540;
    const Rendered point = renderDefault(W, H, false), aa = renderDefault(W, H, true), big = renderDefault(4 * W, 4 * H, false);
    const float* decode = srgbDecodeTable();
    const GBufferConstView g = point.gbuffer.view();
    // Silhouettes: coverage or a depth jump of 5% between 4-neighbours; then 2 px around.
    std::vector<uint8_t> edge(size_t(W) * H, 0), mask(size_t(W) * H, 0);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{0, 1}}) {
                if (x + dx >= W || y + dy >= H) continue;
                const float a = g.depth[size_t(y) * W + x], b = g.depth[size_t(y + dy) * W + x + dx];
                if ((a > 0) != (b > 0) || std::fabs(a - b) > 0.05f * std::min(a, b)) {
                    edge[size_t(y) * W + x] = 1;
                    edge[size_t(y + dy) * W + x + dx] = 1;
                }
            }
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            for (int dy = -2; dy <= 2; ++dy)
                for (int dx = -2; dx <= 2; ++dx)
                    if (x + dx >= 0 && x + dx < W && y + dy >= 0 && y + dy < H && edge[size_t(y + dy) * W + x + dx]) mask[size_t(y) * W + x] = 1;
    double errPoint = 0, errAa = 0;
    int n = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            if (!mask[size_t(y) * W + x]) continue;
            ++n;
            for (int c = 0; c < 3; ++c) {
                double lin = 0;
                for (int j = 0; j < 4; ++j)
                    for (int i = 0; i < 4; ++i) lin += decode[(big.image[size_t(4 * y + j) * 4 * W + 4 * x + i] >> (8 * c)) & 0xFF];
                const double ref = linearToSrgb(float(lin / 16.0));
                const double p = ((point.image[size_t(y) * W + x] >> (8 * c)) & 0xFF) / 255.0;
                const double a = ((aa.image[size_t(y) * W + x] >> (8 * c)) & 0xFF) / 255.0;
                errPoint += (p - ref) * (p - ref);
                errAa += (a - ref) * (a - ref);
            }
        }
    ASSERT_GT(n, 1000);
    const double rmsePoint = std::sqrt(errPoint / (3.0 * n)), rmseAa = std::sqrt(errAa / (3.0 * n));
    RecordProperty("rmse_point", std::to_string(rmsePoint));
    RecordProperty("rmse_aa", std::to_string(rmseAa));
    EXPECT_GT(rmsePoint, 0.01);
    EXPECT_LE(rmseAa, rmsePoint / 3.0) << "point " << rmsePoint << " aa " << rmseAa;
}

// Anti-aliasing changes the image only: depth, normal, albedo and ids stay point-sampled.
TEST(AntiAlias, DataPlanesStayPointSampled) {
    constexpr int W = 256, H = 144;
    const Rendered off = renderDefault(W, H, false), on = renderDefault(W, H, true);
    const GBufferConstView a = off.gbuffer.view(), b = on.gbuffer.view();
    const size_t n = size_t(W) * H;
    EXPECT_EQ(std::memcmp(a.depth, b.depth, n * sizeof(float)), 0);
    EXPECT_EQ(std::memcmp(a.normal, b.normal, n * sizeof(uint32_t)), 0);
    EXPECT_EQ(std::memcmp(a.albedo, b.albedo, n * sizeof(uint32_t)), 0);
    EXPECT_EQ(std::memcmp(a.primId, b.primId, n * sizeof(uint32_t)), 0);
    int changed = 0, unmarkedChanged = 0;
    for (size_t i = 0; i < n; ++i) {
        if (off.image[i] == on.image[i]) continue;
        ++changed;
        unmarkedChanged += b.coverage[i] == 0;
    }
    EXPECT_GT(changed, 100);
    EXPECT_EQ(unmarkedChanged, 0);
}

TEST(AntiAlias, SameBitsOnEveryTargetAndThreadCount) {
    constexpr int W = 200, H = 120;
    const std::vector<uint32_t> reference = renderDefault(W, H, true, SimdTarget::kScalar, 1).image;
    for (const SimdTarget t : kAllSimdTargets) {
        if (!simdTargetSupported(t)) continue;
        for (const unsigned threads : {1u, 3u}) {
            EXPECT_EQ(renderDefault(W, H, true, t, threads).image, reference) << simdTargetName(t) << " threads " << threads;
        }
    }
}

// An orthographic view, AO and anti-aliasing on: the depth key, the edge
// test, the horizon estimator's parallel rays and the composite take other
// paths there.
TEST(AntiAlias, OrthographicFrameSameBitsOnEveryTargetAndThreadCount) {
    const Scene scene = *makeBuiltinScene("default");
    Camera cam = *scene.defaultCamera;
    cam.orthographic = true;
    cam.orthoHalfHeight = 5.0f;
    auto render = [&](SimdTarget simd, unsigned threads) {
        FrameSettings s;
        s.width = 160;
        s.height = 96;
        s.simd = simd;
        FrameRenderer r(s);
        EXPECT_TRUE(r.setScene(scene).ok());
        test::ThreadPool sched(threads);
        EXPECT_TRUE(r.render(cam, sched).ok());
        return r.image();
    };
    const std::vector<uint32_t> reference = render(SimdTarget::kScalar, 1);
    for (const SimdTarget t : kAllSimdTargets) {
        if (!simdTargetSupported(t)) continue;
        for (const unsigned threads : {1u, 3u}) EXPECT_EQ(render(t, threads), reference) << simdTargetName(t) << " threads " << threads;
    }
}

}  // namespace
}  // namespace obscura
