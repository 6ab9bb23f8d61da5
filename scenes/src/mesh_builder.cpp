#include "mesh_builder.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "core/portable_math.h"

namespace obscura::scenes {

uint32_t MeshBuilder::vertex(glm::vec3 p, glm::vec3 n) {
    const uint32_t index = mMesh.numVertices();
    mMesh.positions.insert(mMesh.positions.end(), {p.x, p.y, p.z});
    mMesh.normals.insert(mMesh.normals.end(), {n.x, n.y, n.z});
    return index;
}

uint32_t addMaterial(Scene& s, glm::vec3 color, bool doubleSided) {
    Material m;
    m.baseColor = glm::vec4(color, 1.0f);
    m.doubleSided = doubleSided;
    s.materials.push_back(m);
    return uint32_t(s.materials.size() - 1);
}

void MeshBuilder::triangle(uint32_t a, uint32_t b, uint32_t c) { mMesh.indices.insert(mMesh.indices.end(), {a, b, c}); }

// Cells are emitted row by row (patches of cells cull more clusters but gain
// nothing: docs/performance.md).
void MeshBuilder::grid(glm::vec3 origin, glm::vec3 u, glm::vec3 v, int nu, int nv) {
    nu = std::max(nu, 1);
    nv = std::max(nv, 1);
    const glm::vec3 n = glm::normalize(glm::cross(u, v));
    const uint32_t first = mMesh.numVertices();
    for (int j = 0; j <= nv; ++j)
        for (int i = 0; i <= nu; ++i) vertex(origin + u * (float(i) / float(nu)) + v * (float(j) / float(nv)), n);
    const auto at = [&](int i, int j) { return first + uint32_t(j * (nu + 1) + i); };
    for (int j = 0; j < nv; ++j) {
        for (int i = 0; i < nu; ++i) {
            triangle(at(i, j), at(i + 1, j), at(i + 1, j + 1));
            triangle(at(i, j), at(i + 1, j + 1), at(i, j + 1));
        }
    }
}

void MeshBuilder::overlappingGrid(glm::vec3 origin, glm::vec3 u, glm::vec3 v, int nu, int nv, float overlap) {
    const glm::vec3 du = glm::normalize(u) * overlap, dv = glm::normalize(v) * overlap;
    grid(origin - du - dv, u + 2.0f * du, v + 2.0f * dv, nu, nv);
}

namespace {
int cells(float length, float perUnit) { return std::max(1, int(std::lround(length * perUnit))); }
}  // namespace

void MeshBuilder::box(glm::vec3 lo, glm::vec3 hi, float perUnit) {
    openBox(lo, hi, perUnit);
    const glm::vec3 d = hi - lo;
    grid({lo.x, hi.y, hi.z}, {d.x, 0, 0}, {0, 0, -d.z}, cells(d.x, perUnit), cells(d.z, perUnit));  // +Y
}

void MeshBuilder::openBox(glm::vec3 lo, glm::vec3 hi, float perUnit) {
    const glm::vec3 d = hi - lo;
    const int cx = cells(d.x, perUnit), cy = cells(d.y, perUnit), cz = cells(d.z, perUnit);
    grid({lo.x, lo.y, hi.z}, {d.x, 0, 0}, {0, d.y, 0}, cx, cy);   // +Z
    grid({hi.x, lo.y, lo.z}, {-d.x, 0, 0}, {0, d.y, 0}, cx, cy);  // -Z
    grid({hi.x, lo.y, hi.z}, {0, 0, -d.z}, {0, d.y, 0}, cz, cy);  // +X
    grid({lo.x, lo.y, lo.z}, {0, 0, d.z}, {0, d.y, 0}, cz, cy);   // -X
    grid({lo.x, lo.y, lo.z}, {d.x, 0, 0}, {0, 0, d.z}, cx, cz);   // -Y
}

void MeshBuilder::sphere(glm::vec3 center, float radius, int segments, int rings) {
    const uint32_t first = mMesh.numVertices();
    constexpr float kPi = 3.14159265358979f;
    for (int j = 0; j <= rings; ++j) {
        const float theta = kPi * float(j) / float(rings);
        for (int i = 0; i <= segments; ++i) {
            const float phi = 2.0f * kPi * float(i) / float(segments);
            const glm::vec3 n(portable::sin(theta) * portable::cos(phi), portable::cos(theta), -portable::sin(theta) * portable::sin(phi));
            vertex(center + radius * n, n);
        }
    }
    const auto at = [&](int i, int j) { return first + uint32_t(j * (segments + 1) + i); };
    for (int j = 0; j < rings; ++j) {
        for (int i = 0; i < segments; ++i) {
            if (j > 0) triangle(at(i, j), at(i, j + 1), at(i + 1, j));
            if (j + 1 < rings) triangle(at(i + 1, j), at(i, j + 1), at(i + 1, j + 1));
        }
    }
}

void MeshBuilder::cylinder(glm::vec3 base, float height, float r0, float r1, int segments, int stacks) {
    constexpr float kPi = 3.14159265358979f;
    const uint32_t first = mMesh.numVertices();
    const float slope = (r0 - r1) / height;  // normal tilt of a cone
    for (int j = 0; j <= stacks; ++j) {
        const float t = float(j) / float(stacks);
        const float r = r0 + (r1 - r0) * t;
        for (int i = 0; i <= segments; ++i) {
            const float phi = 2.0f * kPi * float(i) / float(segments);
            const glm::vec3 dir(portable::cos(phi), 0.0f, -portable::sin(phi));
            vertex(base + glm::vec3(0, height * t, 0) + r * dir, glm::normalize(dir + glm::vec3(0, slope, 0)));
        }
    }
    const auto at = [&](int i, int j) { return first + uint32_t(j * (segments + 1) + i); };
    for (int j = 0; j < stacks; ++j) {
        for (int i = 0; i < segments; ++i) {
            triangle(at(i, j), at(i + 1, j), at(i + 1, j + 1));
            triangle(at(i, j), at(i + 1, j + 1), at(i, j + 1));
        }
    }
    // Caps: fans around a centre vertex.
    for (int cap = 0; cap < 2; ++cap) {
        const float y = cap ? height : 0.0f, r = cap ? r1 : r0;
        const glm::vec3 n(0, cap ? 1.0f : -1.0f, 0);
        const uint32_t centre = vertex(base + glm::vec3(0, y, 0), n);
        const uint32_t ring = mMesh.numVertices();
        for (int i = 0; i <= segments; ++i) {
            const float phi = 2.0f * kPi * float(i) / float(segments);
            vertex(base + glm::vec3(r * portable::cos(phi), y, -r * portable::sin(phi)), n);
        }
        for (int i = 0; i < segments; ++i) {
            if (cap) triangle(centre, ring + i, ring + i + 1);
            else triangle(centre, ring + i + 1, ring + i);
        }
    }
}

void MeshBuilder::tube(glm::vec3 base, float height, float rOuter, float rInner, int segments) {
    constexpr float kPi = 3.14159265358979f;
    const auto dir = [&](int i) {
        const float phi = 2.0f * kPi * float(i) / float(segments);
        return glm::vec3(portable::cos(phi), 0.0f, -portable::sin(phi));
    };
    const glm::vec3 up(0, height, 0);
    for (int i = 0; i < segments; ++i) {
        const glm::vec3 d0 = dir(i), d1 = dir(i + 1);
        // Outer wall faces out, inner wall faces the axis.
        uint32_t a = vertex(base + rOuter * d0, d0), b = vertex(base + rOuter * d1, d1);
        uint32_t c = vertex(base + up + rOuter * d1, d1), d = vertex(base + up + rOuter * d0, d0);
        triangle(a, b, c);
        triangle(a, c, d);
        a = vertex(base + rInner * d0, -d0), b = vertex(base + rInner * d1, -d1);
        c = vertex(base + up + rInner * d1, -d1), d = vertex(base + up + rInner * d0, -d0);
        triangle(a, c, b);
        triangle(a, d, c);
        for (int cap = 0; cap < 2; ++cap) {
            const glm::vec3 n(0, cap ? 1.0f : -1.0f, 0), y = cap ? up : glm::vec3(0.0f);
            const uint32_t o0 = vertex(base + y + rOuter * d0, n), o1 = vertex(base + y + rOuter * d1, n);
            const uint32_t i0 = vertex(base + y + rInner * d0, n), i1 = vertex(base + y + rInner * d1, n);
            if (cap) {
                triangle(i0, o0, o1);
                triangle(i0, o1, i1);
            } else {
                triangle(i0, o1, o0);
                triangle(i0, i1, o1);
            }
        }
    }
}

}  // namespace obscura::scenes
