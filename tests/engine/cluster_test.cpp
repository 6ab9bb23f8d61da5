// Cluster culling: clusters hold what they claim (boxes hold their vertices,
// cones their face normals), and culling them changes no pixel of any plane,
// from views that cull many (inside the room) and views that test the
// margins (outside a wall, grazing, mirrored and stretched instances).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "obscura/builtin_scenes.h"
#include "obscura/frame_renderer.h"
#include "clusters.h"
#include "test_util.h"

namespace obscura {
namespace {

TEST(Cluster, BoxesHoldTheirVerticesAndConesTheirNormals) {
    const Scene scene = *makeBuiltinScene("default", 0.1f);
    size_t withCone = 0, total = 0;
    for (const Mesh& mesh : scene.meshes) {
        const std::vector<TriangleCluster> clusters =
            buildTriangleClusters(mesh.positions.data(), mesh.numVertices(), mesh.indices.data(), uint32_t(mesh.indices.size()));
        uint32_t next = 0;
        for (const TriangleCluster& c : clusters) {
            ASSERT_EQ(c.firstTriangle, next);
            next += c.numTriangles;
            ++total;
            const bool cone = glm::length(c.coneAxis) > 0.5f;
            withCone += cone ? 1 : 0;
            for (uint32_t t = c.firstTriangle; t < c.firstTriangle + c.numTriangles; ++t) {
                glm::vec3 p[3];
                for (int k = 0; k < 3; ++k) {
                    const uint32_t i = mesh.indices[3 * size_t(t) + size_t(k)];
                    ASSERT_GE(i, c.firstVertex);
                    ASSERT_LT(i, c.firstVertex + c.numVertices);
                    p[k] = glm::vec3(mesh.positions[3 * size_t(i)], mesh.positions[3 * size_t(i) + 1], mesh.positions[3 * size_t(i) + 2]);
                    for (int a = 0; a < 3; ++a) ASSERT_LE(std::fabs(p[k][a] - c.center[a]), c.halfExtent[a]);
                }
                if (!cone) continue;
                // Within the half angle, whose sine is stored: cos = sqrt(1 - sin^2).
                const glm::vec3 n = glm::normalize(glm::cross(p[1] - p[0], p[2] - p[0]));
                const float cosHalf = std::sqrt(1.0f - c.coneSinHalfAngle * c.coneSinHalfAngle);
                EXPECT_GE(glm::dot(n, c.coneAxis), cosHalf - 1e-5f);
            }
        }
        EXPECT_EQ(next, mesh.numTriangles());
    }
    EXPECT_GT(withCone, total / 2);  // flat and gently curved runs have cones
}

// The kernel decides like the scalar test, on every target, cluster for
// cluster (the counts of the default view are in the note in clusters.h).
TEST(Cluster, EveryTargetDecidesLikeTheScalarTest) {
    const Scene scene = *makeBuiltinScene("default", 0.25f);
    const Camera cam = *scene.defaultCamera;
    const glm::mat4 view = viewMatrix(cam), proj = projectionMatrix(cam, 320, 180);
    const glm::mat4 worlds[] = {glm::mat4(1.0f), glm::scale(glm::mat4(1.0f), {1.0f, 2.0f, 1.0f}),
                                glm::rotate(glm::translate(glm::mat4(1.0f), {1, 0, 2}), 0.7f, glm::vec3(0, 1, 0))};
    size_t culled = 0, total = 0;
    for (const Mesh& mesh : scene.meshes) {
        const std::vector<TriangleCluster> clusters =
            buildTriangleClusters(mesh.positions.data(), mesh.numVertices(), mesh.indices.data(), uint32_t(mesh.indices.size()));
        for (const glm::mat4& world : worlds) {
            const detail::ClusterCullParams p = detail::makeClusterCullParams(proj * view * world, view * world, proj, CullMode::kBack);
            std::vector<uint8_t> expected(clusters.size());
            for (size_t i = 0; i < clusters.size(); ++i) expected[i] = detail::clusterCulled(p, clusters[i]) ? 1 : 0;
            for (size_t i = 0; i < clusters.size(); ++i) culled += expected[i];
            total += clusters.size();
            for (SimdTarget t : kAllSimdTargets) {
                if (!simdTargetSupported(t)) continue;
                std::vector<uint8_t> got(clusters.size(), 7);
                detail::clusterKernel(t)(p, clusters.data(), uint32_t(clusters.size()), got.data());
                EXPECT_EQ(got, expected) << simdTargetName(t);
            }
        }
    }
    EXPECT_GT(culled, total / 10);  // both outcomes occur
    EXPECT_LT(culled, total);
}

struct Planes {
    std::vector<float> depth;
    std::vector<uint32_t> normal, albedo, primId;
    uint64_t culled = 0;
};

Planes render(const Scene& scene, const Camera& cam, const std::vector<Instance>& draws, bool clusters) {
    FrameSettings s;
    s.width = 320;
    s.height = 180;
    s.clusterCulling = clusters;
    FrameRenderer r(s);
    EXPECT_TRUE(r.setScene(scene).ok());
    SerialScheduler serial;
    FrameTimings t;
    EXPECT_TRUE(r.renderDraws(cam, draws.data(), uint32_t(draws.size()), serial, &t).ok());
    const GBufferConstView v = r.gbuffer().view();
    const size_t n = size_t(v.stride) * size_t(v.height);
    return {std::vector<float>(v.depth, v.depth + n), std::vector<uint32_t>(v.normal, v.normal + n),
            std::vector<uint32_t>(v.albedo, v.albedo + n), std::vector<uint32_t>(v.primId, v.primId + n), t.raster.clustersCulled};
}

TEST(Cluster, CullingChangesNoPixel) {
    const Scene scene = *makeBuiltinScene("default", 0.25f);
    std::vector<Instance> draws = scene.instances;
    // A stretched, a mirrored and a scaled copy of the spheres (no cone test
    // for the first two: their transforms do not keep angles or orientation).
    for (const glm::mat4& m : {glm::scale(glm::translate(glm::mat4(1.0f), {0, 0, 3}), {1.0f, 2.5f, 1.0f}),
                               glm::scale(glm::translate(glm::mat4(1.0f), {0, 0, -3}), {-1.0f, 1.0f, 1.0f}),
                               glm::scale(glm::translate(glm::mat4(1.0f), {2, 0, 5}), {0.5f, 0.5f, 0.5f})}) {
        Instance copy = scene.instances[6];  // the gold spheres
        copy.world = m;
        draws.push_back(copy);
    }
    auto camera = [](glm::vec3 eye, glm::vec3 target) {
        Camera c;
        c.eye = eye;
        c.target = target;
        c.fovYDegrees = 60.0f;
        c.nearPlane = 0.1f;
        c.farPlane = 60.0f;
        return c;
    };
    const Camera cameras[] = {
        *scene.defaultCamera,
        camera({0.0f, 1.0f, 6.0f}, {0.5f, 0.9f, 0.0f}),       // close to the big sphere
        camera({0.0f, 4.0f, 30.0f}, {0.0f, 3.0f, 0.0f}),      // outside the front wall: the walls' backs face it
        camera({-11.5f, 8.5f, 9.5f}, {11.0f, 0.2f, -9.0f}),   // a corner, looking across the room
        camera({5.0f, 0.05f, 2.0f}, {-5.0f, 0.05f, -1.0f}),   // grazing the floor
        camera({-6.0f, 3.0f, -2.0f}, {-6.0f, 0.0f, -2.01f}),  // straight down
    };
    for (size_t i = 0; i < std::size(cameras); ++i) {
        const Planes off = render(scene, cameras[i], draws, false);
        const Planes on = render(scene, cameras[i], draws, true);
        EXPECT_EQ(off.culled, 0u);
        if (i == 0) {
            EXPECT_GT(on.culled, 100u);  // the default view culls a fair share
        }
        EXPECT_TRUE(on.depth == off.depth) << "camera " << i;
        EXPECT_TRUE(on.normal == off.normal) << "camera " << i;
        EXPECT_TRUE(on.albedo == off.albedo) << "camera " << i;
        EXPECT_TRUE(on.primId == off.primId) << "camera " << i;
    }
}

// Cluster bounds come from setScene: vertices moved in place afterwards need
// updateMesh, or a stale box culls what is now in view.
TEST(Cluster, MovedVerticesNeedUpdateMesh) {
    Scene scene = *makeBuiltinScene("default", 0.25f);
    const uint32_t mesh = scene.instances[6].mesh;  // the gold spheres
    std::vector<float>& positions = scene.meshes[mesh].positions;
    const std::vector<float> original = positions;
    for (size_t i = 1; i < positions.size(); i += 3) positions[i] += 1000.0f;  // far above the room
    FrameSettings s;
    s.width = 320;
    s.height = 180;
    FrameRenderer renderer(s);
    ASSERT_TRUE(renderer.setScene(scene).ok());
    SerialScheduler serial;
    ASSERT_TRUE(renderer.render(*scene.defaultCamera, serial).ok());
    positions = original;  // back in view, in place (same storage)
    auto depthOf = [](const FrameRenderer& r) {
        const GBufferConstView v = r.gbuffer().view();
        return std::vector<float>(v.depth, v.depth + size_t(v.stride) * size_t(v.height));
    };
    FrameRenderer fresh(s);
    ASSERT_TRUE(fresh.setScene(scene).ok());
    ASSERT_TRUE(fresh.render(*scene.defaultCamera, serial).ok());
    ASSERT_TRUE(renderer.render(*scene.defaultCamera, serial).ok());
    EXPECT_FALSE(depthOf(renderer) == depthOf(fresh)) << "stale clusters should have culled the spheres";
    ASSERT_TRUE(renderer.updateMesh(mesh).ok());
    ASSERT_TRUE(renderer.render(*scene.defaultCamera, serial).ok());
    EXPECT_TRUE(depthOf(renderer) == depthOf(fresh));
    EXPECT_EQ(renderer.updateMesh(uint32_t(scene.meshes.size())).code, StatusCode::kInvalidArgument);
}

// Clusters that do not tile the draw's triangles exactly, or reach past its
// vertices, are ignored (the draw is drawn unclustered): the cull tasks check
// them, and the serial step the joins between tasks (a grid of 1058 clusters
// takes two tasks of 1024).
TEST(Cluster, InvalidClustersAreIgnored) {
    test::Geometry g;
    constexpr int kQuads = 130;
    for (int y = 0; y <= kQuads; ++y)
        for (int x = 0; x <= kQuads; ++x) g.vertex(-2.0f + 4.0f * float(x) / kQuads, -2.0f + 4.0f * float(y) / kQuads, -3.0f);
    for (int y = 0; y < kQuads; ++y)
        for (int x = 0; x < kQuads; ++x) {
            const uint32_t a = uint32_t(y * (kQuads + 1) + x), b = a + 1, c = a + kQuads + 2, d = a + kQuads + 1;
            g.tri(a, b, c);
            g.tri(a, c, d);
        }
    const DrawCall plain = g.draw(CullMode::kBack);
    const std::vector<TriangleCluster> good =
        buildTriangleClusters(plain.positions, plain.numVertices, plain.indices, plain.numIndices);
    ASSERT_GT(good.size(), 1024u);
    SerialScheduler serial;
    auto render = [&](const std::vector<TriangleCluster>* clusters, RasterStats* stats) {
        DrawCall d = plain;
        if (clusters) {
            d.clusters = clusters->data();
            d.numClusters = uint32_t(clusters->size());
        }
        Rasterizer r;
        GBuffer gb(96, 64);
        RasterFrame frame;
        frame.draws = &d;
        frame.numDraws = 1;
        frame.projection = glm::perspective(1.0f, 1.5f, 0.1f, 10.0f);
        EXPECT_TRUE(r.render(frame, gb.view(), serial, stats).ok());
        const GBufferConstView v = gb.view();
        const size_t n = size_t(v.stride) * size_t(v.height);
        return Planes{std::vector<float>(v.depth, v.depth + n), std::vector<uint32_t>(v.normal, v.normal + n),
                      std::vector<uint32_t>(v.albedo, v.albedo + n), std::vector<uint32_t>(v.primId, v.primId + n), stats->clustersCulled};
    };
    RasterStats stats;
    const Planes reference = render(nullptr, &stats);
    const Planes clustered = render(&good, &stats);
    EXPECT_EQ(stats.clustersIn, good.size());
    EXPECT_GT(stats.clustersCulled, 0u);  // the grid is wider than the view
    EXPECT_TRUE(clustered.depth == reference.depth && clustered.primId == reference.primId);
    const uint32_t numVertices = plain.numVertices;
    const std::function<void(std::vector<TriangleCluster>&)> corruptions[] = {
        [](auto& c) { c[5].firstTriangle += 1; },                 // a gap inside the first task
        [](auto& c) { c[1024].firstTriangle -= 1; },              // an overlap where the second task starts
        [](auto& c) { c.back().numTriangles -= 1; },              // short of the last triangle
        [](auto& c) { c.back().numTriangles += 5; },              // past the last triangle
        [](auto& c) { c[3].numTriangles = 0; },                   // an empty cluster
        [=](auto& c) { c[7].numVertices = numVertices + 1; },     // vertices past the end
        [=](auto& c) { c[1030].firstVertex = numVertices + 9; },  // in the second task
        [](auto& c) { c.resize(1024); },                          // clusters for part of the draw
        [](auto& c) {  // the second task consistent in itself, overlapping the first by a triangle
            for (size_t i = 1024; i < c.size(); ++i) c[i].firstTriangle -= 1;
            c.back().numTriangles += 1;
        },
    };
    for (size_t k = 0; k < std::size(corruptions); ++k) {
        std::vector<TriangleCluster> bad = good;
        corruptions[k](bad);
        const Planes got = render(&bad, &stats);
        EXPECT_EQ(stats.clustersIn, 0u) << "corruption " << k;
        EXPECT_EQ(stats.clustersCulled, 0u) << "corruption " << k;
        EXPECT_TRUE(got.depth == reference.depth && got.primId == reference.primId && got.normal == reference.normal)
            << "corruption " << k;
    }
}

}  // namespace
}  // namespace obscura
