#include "obscura/scene.h"


#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "core/portable_math.h"
#include "obscura/color.h"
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
    // Halves first: lo + hi overflows for coordinates beyond half the float range
    // (the same bits otherwise, halving being exact).
    s.center = 0.5f * lo + 0.5f * hi;
    float r2 = 0.0f;
    forEachVertex([&](const glm::vec3& p) { r2 = std::max(r2, glm::dot(p - s.center, p - s.center)); });
    if (std::isfinite(r2)) {
        s.radius = std::sqrt(r2);
    } else {
        // Coordinates beyond ~1e19 overflow the squared distance in float: again in
        // double, the radius capped at the largest float.
        double d2 = 0.0;
        forEachVertex([&](const glm::vec3& p) {
            const glm::dvec3 d = glm::dvec3(p) - glm::dvec3(s.center);
            d2 = std::max(d2, glm::dot(d, d));
        });
        s.radius = float(std::min(std::sqrt(d2), double(std::numeric_limits<float>::max())));
    }
    return s;
}

Texture makeTexture(std::vector<uint32_t> level0, int width, int height, bool linear) {
    Texture t;
    t.linear = linear;
    auto decode = [linear](uint32_t c) { return linear ? float(c) : srgbToLinear(float(c) / 255.0f); };
    auto encode = [linear](float l) {
        return linear ? uint32_t(std::lround(l)) : uint32_t(std::lround(std::clamp(linearToSrgb(l), 0.0f, 1.0f) * 255.0f));
    };
    t.texels = std::move(level0);
    t.levelOffset.push_back(0);
    t.levelWidth.push_back(width);
    t.levelHeight.push_back(height);
    while ((width > 1 || height > 1) && t.levelWidth.size() < 16) {
        const int w = std::max(1, width / 2), h = std::max(1, height / 2);
        const uint32_t src = t.levelOffset.back();
        const uint32_t dst = uint32_t(t.texels.size());
        t.texels.resize(t.texels.size() + size_t(w) * size_t(h));
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                float acc[4] = {0, 0, 0, 0};
                for (int j = 0; j < 2; ++j)
                    for (int i = 0; i < 2; ++i) {
                        const int sx = std::min(2 * x + i, width - 1), sy = std::min(2 * y + j, height - 1);
                        const uint32_t c = t.texels[src + size_t(sy) * size_t(width) + size_t(sx)];
                        for (int k = 0; k < 3; ++k) acc[k] += decode((c >> (8 * k)) & 0xFF);
                        acc[3] += float(c >> 24);
                    }
                uint32_t out = 0;
                for (int k = 0; k < 3; ++k) out |= encode(acc[k] * 0.25f) << (8 * k);
                out |= uint32_t(std::lround(acc[3] * 0.25f)) << 24;
                t.texels[dst + size_t(y) * size_t(w) + size_t(x)] = out;
            }
        t.levelOffset.push_back(dst);
        t.levelWidth.push_back(w);
        t.levelHeight.push_back(h);
        width = w;
        height = h;
    }
    return t;
}

float fovYFromFocal(float height, float fy) { return glm::degrees(2.0f * portable::atan(0.5f * height / fy)); }

Camera frameSphere(const BoundingSphere& sphere) {
    Camera c;
    const float radius = sphere.radius > 0.0f ? sphere.radius : 1.0f;
    c.fovYDegrees = 50.0f;
    const float halfFov = glm::radians(c.fovYDegrees * 0.5f);
    const float distance = radius / portable::sin(halfFov);
    c.target = sphere.center;
    c.eye = sphere.center + glm::normalize(glm::vec3(1.0f, 0.6f, 1.4f)) * distance;
    c.up = glm::vec3(0, 1, 0);
    c.nearPlane = std::max(distance - radius, distance * 1e-3f) * 0.99f;
    c.farPlane = (distance + radius) * 1.01f;
    return c;
}

InstanceIds::InstanceIds(const Scene& scene) {
    uint32_t total = 0;
    for (const Instance& inst : scene.instances) {
        mFirst.push_back(total);
        total += inst.mesh < scene.meshes.size() ? scene.meshes[inst.mesh].numTriangles() : 0u;
    }
    mFirst.push_back(total);
}

uint32_t InstanceIds::instanceOf(uint32_t primId, uint32_t hint) const {
    if (primId >= mFirst.back()) return 0xFFFFFFFFu;
    if (hint < mFirst.size() - 1 && primId >= mFirst[hint] && primId < mFirst[hint + 1]) return hint;
    return uint32_t(std::upper_bound(mFirst.begin(), mFirst.end(), primId) - mFirst.begin() - 1);
}

}  // namespace obscura
