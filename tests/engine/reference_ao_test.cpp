// Reference AO against closed-form expectations (cosine-weighted, binary
// visibility within R), each within Monte-Carlo error for the ray count.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "obscura/reference_ao.h"

namespace obscura {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// Adds an axis-aligned quad (two triangles) to `scene` as its own mesh.
void quad(Scene& s, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d) {
    Mesh m;
    m.positions = {a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z, d.x, d.y, d.z};
    m.indices = {0, 1, 2, 0, 2, 3};
    s.meshes.push_back(m);
    s.instances.push_back({uint32_t(s.meshes.size() - 1), 0, glm::mat4(1.0f)});
}

Scene floorScene() {
    Scene s;
    s.materials.push_back({});
    const float L = 1e4f;
    quad(s, {-L, 0, -L}, {-L, 0, L}, {L, 0, L}, {L, 0, -L});
    return s;
}

float aoAt(const Scene& scene, glm::vec3 p, float radius, int rays = 4096) {
    ReferenceAoTracer tracer;
    EXPECT_TRUE(tracer.build(scene).ok());
    ReferenceAoSettings s;
    s.radius = radius;
    s.rays = rays;
    return tracer.ambientOcclusion(p, {0, 1, 0}, s, 12345);
}

// Stratified estimates converge faster than 1/sqrt(N); 4 binomial sigmas is generous.
float tolerance(float ao, int rays) { return 4.0f * std::sqrt(std::max(ao * (1 - ao), 0.01f) / float(rays)) + 1e-3f; }

class ReferenceAo : public ::testing::Test {
protected:
    void SetUp() override {
        if (!referenceAoAvailable()) GTEST_SKIP() << "built without Embree";
    }
};

TEST_F(ReferenceAo, OpenPlaneIsOne) { EXPECT_EQ(aoAt(floorScene(), {0, 0, 0}, 2.0f), 1.0f); }

TEST_F(ReferenceAo, WallOfHeightHAtDistanceD) {
    for (auto [d, h] : {std::pair{1.0f, 1.0f}, std::pair{0.5f, 2.0f}, std::pair{2.0f, 0.5f}}) {
        Scene s = floorScene();
        quad(s, {d, 0, -1e4f}, {d, h, -1e4f}, {d, h, 1e4f}, {d, 0, 1e4f});
        const float expected = 0.5f * (1.0f + d / std::sqrt(d * d + h * h));
        EXPECT_NEAR(aoAt(s, {0, 0, 0}, kInf), expected, tolerance(expected, 4096)) << "d " << d << " h " << h;
    }
}

TEST_F(ReferenceAo, InfinitelyTallWallWithFiniteRadius) {
    for (float c : {0.2f, 0.5f, 0.8f}) {
        const float R = 2.0f, d = c * R;
        Scene s = floorScene();
        quad(s, {d, 0, -1e4f}, {d, 1e4f, -1e4f}, {d, 1e4f, 1e4f}, {d, 0, 1e4f});
        const float expected = 1.0f - (std::acos(c) - c * std::sqrt(1.0f - c * c)) / 3.14159265f;
        EXPECT_NEAR(aoAt(s, {0, 0, 0}, R), expected, tolerance(expected, 4096)) << "c " << c;
    }
}

TEST_F(ReferenceAo, InsideAClosedBoxIsZero) {
    Scene s;
    s.materials.push_back({});
    const float k = 1.0f;
    quad(s, {-k, 0, -k}, {-k, 0, k}, {k, 0, k}, {k, 0, -k});              // floor
    quad(s, {-k, 2, -k}, {k, 2, -k}, {k, 2, k}, {-k, 2, k});              // ceiling
    quad(s, {-k, 0, -k}, {k, 0, -k}, {k, 2, -k}, {-k, 2, -k});            // walls
    quad(s, {-k, 0, k}, {-k, 2, k}, {k, 2, k}, {k, 0, k});
    quad(s, {-k, 0, -k}, {-k, 2, -k}, {-k, 2, k}, {-k, 0, k});
    quad(s, {k, 0, -k}, {k, 0, k}, {k, 2, k}, {k, 2, -k});
    EXPECT_EQ(aoAt(s, {0.1f, 0, 0.2f}, kInf), 0.0f);
}

}  // namespace
}  // namespace obscura
