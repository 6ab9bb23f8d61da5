#include "clusters.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "core/portable_math.h"

namespace obscura {

// The margin widening every normal cone: a triangle culled as back-facing
// here is at least this angle (radians) past edge-on, so snapping its
// vertices to 1/256 pixel cannot turn it front-facing unless it is under
// ~0.1 pixel across (and then it covers no pixel centre but by a fluke of
// well under one in a thousand).
constexpr double kConeMargin = 0.05;

std::vector<TriangleCluster> buildTriangleClusters(const float* positions, uint32_t numVertices, const uint32_t* indices,
                                                   uint32_t numIndices) {
    std::vector<TriangleCluster> out;
    const uint32_t numTriangles = numIndices / 3;
    out.reserve((numTriangles + kClusterTriangles - 1) / kClusterTriangles);
    auto position = [&](uint32_t i) {
        return glm::dvec3(positions[3 * size_t(i)], positions[3 * size_t(i) + 1], positions[3 * size_t(i) + 2]);
    };
    for (uint32_t first = 0; first < numTriangles; first += kClusterTriangles) {
        TriangleCluster c;
        c.firstTriangle = first;
        c.numTriangles = std::min(kClusterTriangles, numTriangles - first);
        uint32_t lo = ~0u, hi = 0;
        glm::dvec3 boxLo(INFINITY), boxHi(-INFINITY), normalSum(0.0);
        bool cone = true, inRange = true;
        glm::dvec3 normals[kClusterTriangles];
        for (uint32_t t = 0; t < c.numTriangles; ++t) {
            const uint32_t* tri = indices + 3 * size_t(first + t);
            for (int k = 0; k < 3; ++k) {
                inRange = inRange && tri[k] < numVertices;
                if (!inRange) break;
                lo = std::min(lo, tri[k]);
                hi = std::max(hi, tri[k]);
                boxLo = glm::min(boxLo, position(tri[k]));
                boxHi = glm::max(boxHi, position(tri[k]));
            }
            if (!inRange) break;
            const glm::dvec3 n = glm::cross(position(tri[1]) - position(tri[0]), position(tri[2]) - position(tri[0]));
            const double length = glm::length(n);
            cone = cone && length > 0.0 && std::isfinite(length);
            normals[t] = cone ? n / length : glm::dvec3(0.0);
            normalSum += normals[t];
        }
        if (!inRange || !(glm::all(glm::lessThanEqual(boxLo, boxHi)))) {
            // An index out of range (set-up rejects that triangle) or a non-finite
            // position: a box that is never culled, over every vertex.
            c.firstVertex = 0;
            c.numVertices = numVertices;
            c.halfExtent = glm::vec3(INFINITY);
            out.push_back(c);
            continue;
        }
        c.firstVertex = lo;
        c.numVertices = hi - lo + 1;
        const glm::dvec3 centre = 0.5 * (boxLo + boxHi), half = 0.5 * (boxHi - boxLo);
        c.center = glm::vec3(centre);
        // Rounded outwards: the float box must hold every vertex.
        c.halfExtent = glm::vec3(half * (1.0 + 1e-6) + glm::abs(centre) * 1e-6);
        const double sumLength = glm::length(normalSum);
        if (cone && sumLength > 0.0) {
            const glm::dvec3 axis = normalSum / sumLength;
            double minDot = 1.0;
            for (uint32_t t = 0; t < c.numTriangles; ++t) minDot = std::min(minDot, glm::dot(normals[t], axis));
            const double halfAngle = portable::acos(std::clamp(minDot, -1.0, 1.0)) + kConeMargin;
            if (halfAngle < 1.5) {  // comfortably below a right angle, or no cone
                c.coneAxis = glm::vec3(axis);
                c.coneSinHalfAngle = float(portable::sin(halfAngle) + 1e-6);  // rounded up: the test stays conservative
            }
        }
        out.push_back(c);
    }
    return out;
}

namespace detail {

ClusterCullParams makeClusterCullParams(const glm::mat4& clipFromObject, const glm::mat4& viewFromObject, const glm::mat4& projection,
                                        CullMode cull) {
    ClusterCullParams p{};
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) {
            p.row[r][c] = clipFromObject[c][r];
            p.absRow[r][c] = std::fabs(clipFromObject[c][r]);
        }
    for (int k = 0; k < 7; ++k)
        for (int c = 0; c < 3; ++c) {
            const float w = p.row[3][c], other = k < 6 ? p.row[k / 2][c] : 0.0f;
            p.absPlane[k][c] = std::fabs(k % 2 == 0 ? w - other : w + other);
        }
    // Cones need viewFromObject to keep angles and orientation (a rotation
    // times a positive scale: the test below is scale-invariant), and a
    // perspective projection that does not mirror the image (an orthographic
    // one sees every face from the same direction, not from an eye point).
    const glm::vec3 c0(viewFromObject[0]), c1(viewFromObject[1]), c2(viewFromObject[2]);
    const float l0 = glm::length(c0), l1 = glm::length(c1), l2 = glm::length(c2);
    const float tolerance = 1e-4f * l0;
    const bool similarity = l0 > 0.0f && std::fabs(l1 - l0) < tolerance && std::fabs(l2 - l0) < tolerance &&
                            std::fabs(glm::dot(c0, c1)) < tolerance * l0 && std::fabs(glm::dot(c0, c2)) < tolerance * l0 &&
                            std::fabs(glm::dot(c1, c2)) < tolerance * l0 && glm::dot(glm::cross(c0, c1), c2) > 0.0f;
    p.cones = cull == CullMode::kBack && similarity && projection[0][0] > 0.0f && projection[1][1] > 0.0f && projection[3][3] == 0.0f;
    if (p.cones) {
        const glm::vec3 eye(glm::inverse(viewFromObject) * glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
        for (int k = 0; k < 3; ++k) p.eye[k] = eye[k];
    }
    return p;
}

// The kernel (cluster_kernel.cpp) repeats these operations in this order.
bool clusterCulled(const ClusterCullParams& p, const TriangleCluster& cl) {
    const float cx = cl.center.x, cy = cl.center.y, cz = cl.center.z;
    const float ex = cl.halfExtent.x, ey = cl.halfExtent.y, ez = cl.halfExtent.z;
    if (!std::isfinite((ex + ey) + ez)) return false;
    // Per clip row: the value at the centre, and the sum of the magnitudes of
    // its terms over the box (the vertex kernel's rounding is a few ulp of
    // that; the margin is 1e-4 of it).
    float centre[4], size[4];
    for (int r = 0; r < 4; ++r) {
        const float* m = p.row[r];
        const float* a = p.absRow[r];
        centre[r] = ((m[0] * cx + m[1] * cy) + m[2] * cz) + m[3];
        const float reach = (a[0] * ex + a[1] * ey) + a[2] * ez;
        size[r] = (((a[0] * std::fabs(cx) + a[1] * std::fabs(cy)) + a[2] * std::fabs(cz)) + a[3]) + reach;
    }
    // Outside plane w - x >= 0 (say) when its largest value over the box,
    // (centre_w - centre_x) + |row_w - row_x| . e, is below 0.
    bool outside = false;
    for (int k = 0; k < 7; ++k) {
        const float* a = p.absPlane[k];
        const float span = (a[0] * ex + a[1] * ey) + a[2] * ez;
        const int r = k / 2;
        const float value = k == 6 ? centre[3] : k % 2 == 0 ? centre[3] - centre[r] : centre[3] + centre[r];
        const float magnitude = k == 6 ? size[3] : size[3] + size[r];
        const float limit = k == 6 ? 1e-6f : 0.0f;  // plane 6: behind the eye (w < 1e-6)
        outside = outside || (value + span) + 1e-4f * magnitude < limit;
    }
    if (outside) return true;
    const float ax = cl.coneAxis.x, ay = cl.coneAxis.y, az = cl.coneAxis.z, s = cl.coneSinHalfAngle;
    if (!p.cones || !(s < 1.0f) || !((ax * ax + ay * ay) + az * az > 0.5f)) return false;
    // Every face normal n is within the cone's half angle a of its axis; every
    // point of the box within its bounding sphere (centre q, radius r). All
    // faces are back faces (dot(n, x - eye) > 0) when the axis makes at most
    // 90 degrees - a with every x - eye, which holds if
    // dot(axis, q - eye) - r >= sin(a) (|q - eye| + r).
    const float vx = cx - p.eye[0], vy = cy - p.eye[1], vz = cz - p.eye[2];
    const float radius = std::sqrt((ex * ex + ey * ey) + ez * ez) * 1.0001f;
    const float distance = std::sqrt((vx * vx + vy * vy) + vz * vz);
    return ((ax * vx + ay * vy) + az * vz) - radius >= s * (distance + radius);
}

}  // namespace detail
}  // namespace obscura
