// Depth, interpolation, culling and determinism of the G-buffer.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "obscura/builtin_scenes.h"
#include "obscura/frame_renderer.h"
#include "obscura/tbb_scheduler.h"
#include "test_util.h"

namespace obscura {
namespace {

using test::Geometry;

constexpr int W = 160, H = 120;

glm::dvec3 rayThroughPixel(int x, int y, double fovY, double aspect) {
    const double t = std::tan(fovY * 0.5);
    const double ndcX = (2.0 * (x + 0.5) / W - 1.0), ndcY = 1.0 - 2.0 * (y + 0.5) / H;
    return glm::dvec3(ndcX * t * aspect, ndcY * t, -1.0);
}

// A tilted triangle with distinct vertex normals; depth and normal are checked
// against a double-precision ray-triangle intersection (perspective-correct by
// construction: barycentrics are those of the 3D hit point).
TEST(RasterShading, PerspectiveCorrectDepthAndNormals) {
    Geometry g;
    const glm::dvec3 p[3] = {{-3.0, -2.0, -2.5}, {3.5, -1.5, -9.0}, {-0.5, 3.0, -5.0}};
    const glm::dvec3 n[3] = {glm::normalize(glm::dvec3(1, 0, 1)), glm::normalize(glm::dvec3(0, 1, 1)),
                             glm::normalize(glm::dvec3(-1, -1, 1))};
    for (int i = 0; i < 3; ++i) {
        g.vertex(float(p[i].x), float(p[i].y), float(p[i].z));
        g.normals.insert(g.normals.end(), {float(n[i].x), float(n[i].y), float(n[i].z)});
    }
    g.tri(0, 1, 2);
    const double fov = glm::radians(60.0);
    const glm::mat4 proj = glm::perspective(float(fov), float(W) / H, 0.1f, 100.0f);
    SerialScheduler sched;
    const GBuffer gb = test::renderDraws({g.draw(CullMode::kNone)}, W, H, proj, sched);
    const auto v = gb.view();
    int checked = 0;
    double worstDepth = 0, worstAngle = 0;
    for (int y = 0; y < H; ++y) {
        for (int x = 0; x < W; ++x) {
            const size_t i = size_t(y) * W + x;
            if (v.primId[i] == kNoPrimitive) continue;
            const glm::dvec3 d = rayThroughPixel(x, y, fov, double(W) / H);
            // Moeller-Trumbore.
            const glm::dvec3 e1 = p[1] - p[0], e2 = p[2] - p[0], pv = glm::cross(d, e2);
            const double det = glm::dot(e1, pv);
            const glm::dvec3 tv = -p[0];
            const double u = glm::dot(tv, pv) / det;
            const glm::dvec3 qv = glm::cross(tv, e1);
            const double w = glm::dot(d, qv) / det, t = glm::dot(e2, qv) / det;
            if (u < 0.01 || w < 0.01 || u + w > 0.99) continue;  // away from edges (snapping)
            const double expectedDepth = t;  // d.z == -1, so t is the view depth
            worstDepth = std::max(worstDepth, std::abs(v.depth[i] - expectedDepth) / expectedDepth);
            const glm::dvec3 expectedN = glm::normalize((1 - u - w) * n[0] + u * n[1] + w * n[2]);
            const glm::vec3 got = decodeOctahedral(v.normal[i]);
            worstAngle = std::max(worstAngle, std::acos(std::min(1.0, glm::dot(glm::dvec3(got), expectedN))));
            ++checked;
        }
    }
    EXPECT_GT(checked, 2000);
    EXPECT_LT(worstDepth, 2e-3);   // sub-pixel snapping moves the plane by < 1/512 px
    EXPECT_LT(worstAngle, 3e-3);   // radians
    // Affine (not perspective-correct) interpolation would miss by far more:
    // the depths along this triangle vary by a factor of 3.6.
}

TEST(RasterShading, NearerSurfaceWinsAndTiesKeepTheFirst) {
    auto quad = [](float z) {
        Geometry g;
        g.vertex(-5, -5, z); g.vertex(5, -5, z); g.vertex(5, 5, z); g.vertex(-5, 5, z);
        g.tri(0, 1, 2); g.tri(0, 2, 3);
        return g;
    };
    const Geometry nearQ = quad(-2.0f), farQ = quad(-4.0f), sameQ = quad(-2.0f);
    const glm::mat4 proj = glm::perspective(glm::radians(60.0f), float(W) / H, 0.1f, 100.0f);
    SerialScheduler sched;
    for (int order = 0; order < 2; ++order) {
        std::vector<DrawCall> draws = order ? std::vector<DrawCall>{farQ.draw(), nearQ.draw()}
                                            : std::vector<DrawCall>{nearQ.draw(), farQ.draw()};
        const GBuffer gb = test::renderDraws(draws, W, H, proj, sched);
        const uint32_t nearFirstPrim = order ? 2u : 0u;
        for (int i = 0; i < W * H; ++i) {
            ASSERT_NEAR(gb.view().depth[i], 2.0f, 1e-4f);
            ASSERT_TRUE(gb.view().primId[i] == nearFirstPrim || gb.view().primId[i] == nearFirstPrim + 1);
        }
    }
    const GBuffer tie = test::renderDraws({nearQ.draw(), sameQ.draw()}, W, H, proj, sched);
    for (int i = 0; i < W * H; ++i) ASSERT_LT(tie.view().primId[i], 2u) << "equal depth must keep the first draw";
}

// Binning stores each tile's triangles as runs of consecutive ones (a run
// ends at a tile change, a multi-tile triangle or a change of shading pass).
// One coplanar layer drawn twice over makes every pixel's winner the first
// triangle covering it, so any misordered, lost or doubled run changes the
// planes. Expected: the same triangles as one draw each (a chunk of one
// triangle: no run longer than one), which must give the same planes.
TEST(RasterShading, BinRunsKeepSubmissionOrder) {
    constexpr int kW = 256, kH = 192;
    const glm::mat4 proj = glm::perspective(glm::radians(60.0f), float(kW) / kH, 0.1f, 100.0f);
    const float pixel = 2.0f * 2.0f * std::tan(glm::radians(30.0f)) / kH;  // world units per pixel at z = -2
    Geometry all;
    std::vector<Geometry> single;
    auto add = [&](float x0, float y0, float x1, float y1, float x2, float y2, float z) {
        const float p[3][2] = {{x0, y0}, {x1, y1}, {x2, y2}};
        Geometry one;
        for (const auto& v : p) {
            all.vertex(v[0] * pixel, v[1] * pixel, z);
            one.vertex(v[0] * pixel, v[1] * pixel, z);
            all.normals.insert(all.normals.end(), {v[0] / kW, v[1] / kH, 1.0f});
            one.normals.insert(one.normals.end(), {v[0] / kW, v[1] / kH, 1.0f});
        }
        const uint32_t b = uint32_t(all.positions.size() / 3 - 3);
        all.tri(b, b + 1, b + 2);
        one.tri(0, 1, 2);
        single.push_back(one);
    };
    uint32_t seed = 12345u;
    auto rnd = [&](float lo, float hi) {
        seed = seed * 1664525u + 1013904223u;
        return lo + (hi - lo) * float(seed >> 8) / float(1u << 24);
    };
    // Pixel coordinates centred on the image, y up.
    for (int layer = 0; layer < 2; ++layer) {
        for (int row = 0; row < 12; ++row) {
            for (int col = 0; col < 40; ++col) {
                // A strip of ~3 px cells (runs within a tile), with a large
                // (deferred, multi-tile) and a medium triangle every few cells.
                const float x = -120.0f + float(col) * 6.0f + rnd(0, 1), y = -90.0f + float(row) * 15.0f + rnd(0, 1);
                add(x, y, x + 6.0f, y, x, y + 5.0f, -2.0f);
                add(x + 6.0f, y, x + 6.0f, y + 5.0f, x, y + 5.0f, -2.0f);
                if (col % 7 == 3) add(x, y, x + rnd(70, 140), y + rnd(-20, 20), x + rnd(-20, 20), y + rnd(70, 120), -2.0f);
                if (col % 5 == 1) add(x, y, x + rnd(8, 30), y + rnd(-5, 5), x + rnd(-5, 5), y + rnd(8, 30), -2.0f);
                if (col % 9 == 0) add(x, y + 2, x + 2, y + 2, x + 1, y + 4, rnd(-2.5f, -1.5f));  // tiny, at another depth
            }
        }
    }
    std::vector<DrawCall> separate;
    for (const Geometry& g : single) separate.push_back(g.draw());
    SerialScheduler sched;
    TbbScheduler tbb(3);
    const GBuffer one = test::renderDraws({all.draw()}, kW, kH, proj, sched);
    const GBuffer oneThreaded = test::renderDraws({all.draw()}, kW, kH, proj, tbb);
    const GBuffer each = test::renderDraws(separate, kW, kH, proj, sched);
    ASSERT_GT(all.indices.size() / 3, 2048u) << "the draw should span two set-up chunks";
    size_t covered = 0, secondLayer = 0;
    const uint32_t layerSize = uint32_t(all.indices.size() / 6);
    for (int i = 0; i < kW * kH; ++i) {
        ASSERT_EQ(one.view().primId[i], each.view().primId[i]) << "pixel " << i;
        ASSERT_EQ(one.view().primId[i], oneThreaded.view().primId[i]) << "pixel " << i;
        ASSERT_EQ(one.view().depth[i], each.view().depth[i]) << "pixel " << i;
        ASSERT_EQ(one.view().normal[i], each.view().normal[i]) << "pixel " << i;
        covered += one.view().primId[i] != kNoPrimitive;
        secondLayer += one.view().primId[i] != kNoPrimitive && one.view().primId[i] >= layerSize;
    }
    EXPECT_GT(covered, size_t(kW * kH) / 2);
    // Only the off-plane tiny triangles of the second layer can win (nearer).
    EXPECT_LT(secondLayer, covered / 20);
}

TEST(RasterShading, CullingAndDoubleSidedNormals) {
    Geometry ccw, cw;
    for (Geometry* g : {&ccw, &cw}) {
        g->vertex(-1, -1, -3); g->vertex(1, -1, -3); g->vertex(0, 1, -3);
        g->normals = {0, 0, 1, 0, 0, 1, 0, 0, 1};
    }
    ccw.tri(0, 1, 2);
    cw.tri(0, 2, 1);
    const glm::mat4 proj = glm::perspective(glm::radians(60.0f), float(W) / H, 0.1f, 100.0f);
    SerialScheduler sched;
    auto covered = [&](const GBuffer& gb) {
        int n = 0;
        for (int i = 0; i < W * H; ++i) n += gb.view().primId[i] != kNoPrimitive;
        return n;
    };
    const GBuffer front = test::renderDraws({ccw.draw(CullMode::kBack)}, W, H, proj, sched);
    const GBuffer backCulled = test::renderDraws({cw.draw(CullMode::kBack)}, W, H, proj, sched);
    const GBuffer frontCulled = test::renderDraws({ccw.draw(CullMode::kFront)}, W, H, proj, sched);
    const GBuffer twoSided = test::renderDraws({cw.draw(CullMode::kNone)}, W, H, proj, sched);
    EXPECT_GT(covered(front), 1000);
    EXPECT_EQ(covered(backCulled), 0);
    EXPECT_EQ(covered(frontCulled), 0);
    EXPECT_EQ(covered(twoSided), covered(front));
    const size_t centre = size_t(H / 2) * W + W / 2;
    EXPECT_GT(decodeOctahedral(front.view().normal[centre]).z, 0.999f);
    EXPECT_LT(decodeOctahedral(twoSided.view().normal[centre]).z, -0.999f) << "back faces get the flipped normal";
}

TEST(RasterShading, OctahedralRoundTrip) {
    for (int i = 0; i < 2000; ++i) {
        const float a = float(i) * 0.7f, b = float(i) * 1.3f;
        const glm::vec3 n = glm::normalize(glm::vec3(std::sin(a) * std::cos(b), std::sin(a) * std::sin(b), std::cos(a)));
        EXPECT_GT(glm::dot(decodeOctahedral(encodeOctahedral(n)), n), 0.99999f);
    }
}

// Identical planes for every thread count and every SIMD target.
TEST(RasterShading, DeterminismPlanesIdenticalAcrossThreadsAndTargets) {
    const std::optional<Scene> scene = makeBuiltinScene("default", 0.25f);
    ASSERT_TRUE(scene);
    const Camera cam = *scene->defaultCamera;
    auto renderWith = [&](unsigned threads, SimdTarget simd) {
        FrameSettings s;
        s.width = 333;
        s.height = 197;
        s.simd = simd;
        auto r = std::make_unique<FrameRenderer>(s);
        EXPECT_TRUE(r->setScene(*scene).ok());
        TbbScheduler sched(threads);
        EXPECT_TRUE(r->render(cam, sched).ok());
        return r;
    };
    const auto ref = renderWith(1, SimdTarget::kScalar);
    const size_t n = size_t(333) * 197;
    const auto rv = ref->gbuffer().view();
    int covered = 0;
    for (size_t i = 0; i < n; ++i) covered += rv.primId[i] != kNoPrimitive;
    EXPECT_EQ(covered, int(n)) << "the default view is filled with geometry";
    for (unsigned threads : {1u, 2u, 3u, 8u}) {
        for (SimdTarget simd : kAllSimdTargets) {
            if (!simdTargetSupported(simd)) continue;
            const auto r = renderWith(threads, simd);
            const auto v = r->gbuffer().view();
            EXPECT_EQ(std::memcmp(v.depth, rv.depth, n * 4), 0) << threads << " threads, " << simdTargetName(simd);
            EXPECT_EQ(std::memcmp(v.normal, rv.normal, n * 4), 0) << threads << " threads, " << simdTargetName(simd);
            EXPECT_EQ(std::memcmp(v.albedo, rv.albedo, n * 4), 0) << threads << " threads, " << simdTargetName(simd);
            EXPECT_EQ(std::memcmp(v.primId, rv.primId, n * 4), 0) << threads << " threads, " << simdTargetName(simd);
            EXPECT_EQ(r->image(), ref->image());
        }
    }
}

TEST(RasterShading, ValidationBadSizesAndDrawsAreRejectedCleanly) {
    Rasterizer r;
    SerialScheduler sched;
    GBuffer gb(4, 4);
    RasterFrame f;
    f.projection = glm::perspective(1.0f, 1.0f, 0.1f, 10.0f);
    GBufferView v = gb.view();
    v.width = 0;
    EXPECT_EQ(r.render(f, v, sched).code, StatusCode::kInvalidArgument);
    v = gb.view();
    v.width = v.stride = 20000;
    EXPECT_EQ(r.render(f, v, sched).code, StatusCode::kInvalidArgument);
    // A NaN transform and an out-of-range index: the frame completes without them.
    Geometry g;
    g.vertex(-1, -1, -3); g.vertex(1, -1, -3); g.vertex(0, 1, -3);
    g.tri(0, 1, 2);
    g.tri(0, 1, 7);
    DrawCall good = g.draw(), bad = g.draw();
    bad.world[1][1] = std::nanf("");
    const DrawCall draws[] = {bad, good};
    f.draws = draws;
    f.numDraws = 2;
    RasterStats stats;
    ASSERT_TRUE(r.render(f, gb.view(), sched, &stats).ok());
    EXPECT_EQ(stats.rejectedDraws, 1u);
    EXPECT_EQ(stats.rejectedTriangles, 1u);
    int covered = 0;
    for (int i = 0; i < 16; ++i) covered += gb.view().primId[i] == 2u;  // first triangle of the good draw
    EXPECT_GT(covered, 0);
}

}  // namespace
}  // namespace obscura
