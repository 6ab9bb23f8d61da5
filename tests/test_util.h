#pragma once
// Helpers shared by the tests: a clip-space-exact projection and a one-draw frame.
#include <cstdint>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

#include "obscura/rasterizer.h"

namespace obscura::test {

//! A "projection" whose clip coordinates reproduce view-space input exactly:
//! clip = (x, y, a*z + b, -z). With view = identity, a vertex at
//! (x, y, -w) reaches clip space as (x, y, ., w) with no rounding.
inline glm::mat4 exactProjection(float nearPlane = 0.1f, float farPlane = 1000.0f) {
    glm::mat4 p(0.0f);
    p[0][0] = 1.0f;
    p[1][1] = 1.0f;
    p[2][2] = -(farPlane + nearPlane) / (farPlane - nearPlane);
    p[2][3] = -1.0f;
    p[3][2] = -2.0f * farPlane * nearPlane / (farPlane - nearPlane);
    return p;
}

struct Geometry {
    std::vector<float> positions;
    std::vector<float> normals;
    std::vector<uint32_t> indices;
    uint32_t vertex(float x, float y, float z) {
        positions.insert(positions.end(), {x, y, z});
        return uint32_t(positions.size() / 3 - 1);
    }
    void tri(uint32_t a, uint32_t b, uint32_t c) { indices.insert(indices.end(), {a, b, c}); }
    DrawCall draw(CullMode cull = CullMode::kNone) const {
        DrawCall d;
        d.positions = positions.data();
        d.normals = normals.empty() ? nullptr : normals.data();
        d.indices = indices.data();
        d.numVertices = uint32_t(positions.size() / 3);
        d.numIndices = uint32_t(indices.size());
        d.cull = cull;
        return d;
    }
};

//! Renders `draws` with view = identity and the given projection (and the
//! coverage plane with `coverage`).
inline GBuffer renderDraws(const std::vector<DrawCall>& draws, int width, int height, const glm::mat4& projection,
                           Scheduler& scheduler, SimdTarget simd = SimdTarget::kBest, bool coverage = false) {
    Rasterizer r(RasterSettings{simd});
    GBuffer gb(width, height);
    if (coverage) gb.withCoverage();
    RasterFrame frame;
    frame.draws = draws.data();
    frame.numDraws = uint32_t(draws.size());
    frame.projection = projection;
    (void)r.render(frame, gb.view(), scheduler);
    return gb;
}

}  // namespace obscura::test
