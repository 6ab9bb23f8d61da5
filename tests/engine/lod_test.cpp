// Level of detail: a simplified ball against the true sphere (ray-sphere
// intersection per pixel), the full mesh up close, ids in the full mesh's
// range, the same bits on every thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "obscura/frame_renderer.h"
#include "thread_pool.h"

namespace obscura {
namespace {

constexpr float kRadius = 1.0f;
constexpr int kW = 320, kH = 240;
constexpr float kFov = 50.0f;

// A UV sphere of kRadius at the origin: segments x rings quads, smooth normals.
Scene ballScene(int segments, int rings) {
    Scene scene;
    Mesh m;
    const double pi = 3.14159265358979323846;
    for (int r = 0; r <= rings; ++r) {
        const double theta = pi * r / rings;
        for (int s = 0; s <= segments; ++s) {
            const double phi = 2.0 * pi * s / segments;
            const float n[3] = {float(std::sin(theta) * std::cos(phi)), float(std::cos(theta)), float(std::sin(theta) * std::sin(phi))};
            for (const float c : n) {
                m.positions.push_back(kRadius * c);
                m.normals.push_back(c);
            }
        }
    }
    auto at = [&](int r, int s) { return uint32_t(r * (segments + 1) + s); };
    for (int r = 0; r < rings; ++r)
        for (int s = 0; s < segments; ++s) {
            // Counter-clockwise seen from outside.
            if (r > 0) m.indices.insert(m.indices.end(), {at(r, s), at(r, s + 1), at(r + 1, s)});
            if (r + 1 < rings) m.indices.insert(m.indices.end(), {at(r, s + 1), at(r + 1, s + 1), at(r + 1, s)});
        }
    scene.meshes.push_back(std::move(m));
    scene.materials.push_back(Material{});
    scene.instances.push_back(Instance{});
    return scene;
}

Camera cameraAt(float distance) {
    Camera c;
    c.eye = {0.0f, 0.0f, distance};
    c.target = {0.0f, 0.0f, 0.0f};
    c.fovYDegrees = kFov;
    c.nearPlane = 0.05f;
    c.farPlane = 100.0f;
    return c;
}

struct Frame {
    std::vector<float> depth;
    std::vector<uint32_t> prim, image;
    uint64_t triangles = 0;
};

Frame render(const Scene& scene, const Camera& camera, float lodPixels, Scheduler& scheduler) {
    FrameSettings s;
    s.width = kW;
    s.height = kH;
    s.lodPixelError = lodPixels;
    FrameRenderer r(s);
    EXPECT_TRUE(r.setScene(scene).ok());
    FrameTimings t;
    EXPECT_TRUE(r.render(camera, scheduler, &t).ok());
    const GBufferConstView g = r.gbuffer().view();
    Frame f;
    f.depth.assign(g.depth, g.depth + size_t(kW) * kH);
    f.prim.assign(g.primId, g.primId + size_t(kW) * kH);
    f.image = r.image();
    f.triangles = t.raster.trianglesIn;
    return f;
}

TEST(Lod, AFarBallIsSimplifiedAndKeepsTheTrueSilhouetteWithinAPixel) {
    const Scene scene = ballScene(256, 128);
    const float distance = 12.0f;
    SerialScheduler serial;
    const Frame full = render(scene, cameraAt(distance), 0.0f, serial);
    const Frame lod = render(scene, cameraAt(distance), 1.0f, serial);
    const uint32_t meshTriangles = scene.meshes[0].numTriangles();
    EXPECT_EQ(full.triangles, meshTriangles);
    EXPECT_LT(lod.triangles * 8, full.triangles) << "a 40-pixel ball needs far fewer than " << meshTriangles << " triangles";
    // Each pixel centre's view ray against the sphere, in double.
    const double tanHalf = std::tan(double(kFov) * 3.14159265358979323846 / 360.0);
    const double aspect = double(kW) / kH, focalPixels = 0.5 * kH / tanHalf;
    const double silhouette = std::asin(double(kRadius) / distance);
    int covered = 0, mismatched = 0;
    double maxDepthError = 0.0;  // pixels' worth
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            const double rx = (2.0 * (x + 0.5) / kW - 1.0) * aspect * tanHalf, ry = (1.0 - 2.0 * (y + 0.5) / kH) * tanHalf;
            const double r2 = rx * rx + ry * ry + 1.0;
            const double disc = distance * distance - r2 * (double(distance) * distance - double(kRadius) * kRadius);
            const bool hit = disc >= 0.0;
            const size_t i = size_t(y) * kW + size_t(x);
            const bool drawn = lod.depth[i] > 0.0f;
            // How far the pixel's ray is from the outline, in pixels.
            const double off = std::fabs(std::acos(1.0 / std::sqrt(r2)) - silhouette) * focalPixels;
            if (drawn != hit) {
                ++mismatched;
                EXPECT_LE(off, 1.5) << "pixel " << x << "," << y << (hit ? " misses the ball" : " is drawn outside the ball");
                continue;
            }
            if (!hit) continue;
            ++covered;
            ASSERT_LT(lod.prim[i], meshTriangles) << "ids stay those of the full mesh's triangles";
            // The surface moved by at most about a pixel's width at its distance (the
            // level's error bound); near the outline the surface turns away.
            if (off > 3.0) {
                const double depth = (distance - std::sqrt(disc)) / r2;
                EXPECT_NEAR(lod.depth[i], depth, depth / focalPixels) << x << "," << y;
                maxDepthError = std::max(maxDepthError, std::fabs(lod.depth[i] - depth) * focalPixels / depth);
            }
        }
    EXPECT_GT(covered, 1000);
    EXPECT_LT(mismatched, covered / 20);
    RecordProperty("max_depth_error_pixels", std::to_string(maxDepthError));
    std::printf("LOD: %llu of %u triangles; %d pixels, %d off the true outline (all within 1.5 px); depth within %.2f px\n",
                (unsigned long long)lod.triangles, meshTriangles, covered, mismatched, maxDepthError);
}

TEST(Lod, ACloseBallGetsTheFullMeshAndTheSameBits) {
    const Scene scene = ballScene(128, 64);
    SerialScheduler serial;
    const Frame full = render(scene, cameraAt(1.6f), 0.0f, serial);
    const Frame lod = render(scene, cameraAt(1.6f), 1.0f, serial);
    EXPECT_EQ(lod.triangles, full.triangles);
    EXPECT_EQ(lod.image, full.image);
}

TEST(Lod, SameBitsOnEveryThreadCount) {
    const Scene scene = ballScene(256, 128);
    SerialScheduler serial;
    test::ThreadPool pool(3);
    const Frame one = render(scene, cameraAt(8.0f), 1.0f, serial);
    const Frame three = render(scene, cameraAt(8.0f), 1.0f, pool);
    EXPECT_LT(one.triangles, scene.meshes[0].numTriangles());
    EXPECT_EQ(one.image, three.image);
    EXPECT_EQ(one.prim, three.prim);
}

}  // namespace
}  // namespace obscura
