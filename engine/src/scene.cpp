#include "obscura/scene.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace obscura {

uint64_t Scene::numTriangles() const {
    uint64_t n = 0;
    for (const Instance& inst : instances)
        if (inst.mesh < meshes.size()) n += meshes[inst.mesh].numTriangles();
    return n;
}

BoundingSphere Scene::bounds() const {
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    bool any = false;
    auto forEachVertex = [&](auto&& fn) {
        for (const Instance& inst : instances) {
            if (inst.mesh >= meshes.size()) continue;
            const Mesh& m = meshes[inst.mesh];
            for (uint32_t v = 0; v < m.numVertices(); ++v) {
                const glm::vec4 p = inst.world * glm::vec4(m.positions[3 * v], m.positions[3 * v + 1],
                                                           m.positions[3 * v + 2], 1.0f);
                const glm::vec3 q(p);
                if (std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z)) fn(q);
            }
        }
    };
    forEachVertex([&](const glm::vec3& p) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
        any = true;
    });
    BoundingSphere s;
    if (!any) return s;
    s.center = 0.5f * (lo + hi);
    float r2 = 0.0f;
    forEachVertex([&](const glm::vec3& p) { r2 = std::max(r2, glm::dot(p - s.center, p - s.center)); });
    s.radius = std::sqrt(r2);
    return s;
}

Camera frameSphere(const BoundingSphere& sphere) {
    Camera c;
    const float radius = sphere.radius > 0.0f ? sphere.radius : 1.0f;
    c.fovYDegrees = 50.0f;
    const float halfFov = glm::radians(c.fovYDegrees * 0.5f);
    const float distance = radius / std::sin(halfFov);
    c.target = sphere.center;
    c.eye = sphere.center + glm::normalize(glm::vec3(1.0f, 0.6f, 1.4f)) * distance;
    c.up = glm::vec3(0, 1, 0);
    c.nearPlane = std::max(distance - radius, distance * 1e-3f) * 0.99f;
    c.farPlane = (distance + radius) * 1.01f;
    return c;
}

}  // namespace obscura
