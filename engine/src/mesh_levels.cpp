#include "mesh_levels.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <meshoptimizer.h>

namespace obscura::detail {
namespace {

constexpr int kMaxLevels = 8;

// The vertices `indices` uses, in the order first used, with every attribute
// stream of `full`: a level's draw then transforms only its own vertices, and
// the next level is simplified from these. source: the vertex of `full` each came from.
Mesh compactLevel(const Mesh& full, const std::vector<uint32_t>& indices, std::vector<uint32_t>& source) {
    constexpr uint32_t kUnused = ~0u;
    std::vector<uint32_t> remap(full.numVertices(), kUnused);
    source.clear();
    Mesh out;
    out.indices.resize(indices.size());
    for (size_t k = 0; k < indices.size(); ++k) {
        uint32_t& r = remap[indices[k]];
        if (r == kUnused) {
            r = uint32_t(source.size());
            source.push_back(indices[k]);
        }
        out.indices[k] = r;
    }
    auto stream = [&](const std::vector<float>& from, std::vector<float>& to) {
        const size_t n = full.numVertices() ? from.size() / full.numVertices() : 0;
        if (from.empty() || n * full.numVertices() != from.size()) return;
        to.resize(source.size() * n);
        for (size_t v = 0; v < source.size(); ++v) std::copy_n(from.begin() + std::ptrdiff_t(source[v] * n), n, to.begin() + std::ptrdiff_t(v * n));
    };
    stream(full.positions, out.positions);
    stream(full.normals, out.normals);
    stream(full.texcoords, out.texcoords);
    stream(full.colors, out.colors);
    stream(full.normalTexcoords, out.normalTexcoords);
    stream(full.tangents, out.tangents);
    stream(full.occlusionTexcoords, out.occlusionTexcoords);
    stream(full.emissiveTexcoords, out.emissiveTexcoords);
    stream(full.metallicRoughnessTexcoords, out.metallicRoughnessTexcoords);
    return out;
}

}  // namespace

MeshLevels buildMeshLevels(const Mesh& mesh, const std::vector<TriangleCluster>& fullClusters, bool withClusters) {
    MeshLevels out;
    const uint32_t numVertices = mesh.numVertices();
    const size_t numIndices = mesh.indices.size();
    if (numIndices / 3 < kMinLevelTriangles || numIndices % 3 != 0) return out;
    for (const uint32_t i : mesh.indices)
        if (i >= numVertices) return out;  // the rasterizer rejects such a draw: nothing to simplify
    for (size_t k = 0; k < numIndices; k += 3) {
        auto at = [&](size_t i) { return glm::vec3(mesh.positions[3 * i], mesh.positions[3 * i + 1], mesh.positions[3 * i + 2]); };
        const glm::vec3 a = at(mesh.indices[k]), b = at(mesh.indices[k + 1]), c = at(mesh.indices[k + 2]);
        out.area += 0.5f * glm::length(glm::cross(b - a, c - a));
    }
    const std::vector<TriangleCluster> built =
        fullClusters.empty() ? buildTriangleClusters(mesh.positions.data(), numVertices, mesh.indices.data(), uint32_t(numIndices))
                             : std::vector<TriangleCluster>{};
    for (const TriangleCluster& c : fullClusters.empty() ? built : fullClusters) out.parts.push_back({c.center, glm::length(c.halfExtent)});
    // The full mesh's first triangle at each vertex: a simplified triangle's id.
    std::vector<uint32_t> firstTriangle(numVertices, 0);
    std::vector<uint8_t> seen(numVertices, 0);
    for (size_t k = 0; k < numIndices; ++k)
        if (!seen[mesh.indices[k]]) {
            seen[mesh.indices[k]] = 1;
            firstTriangle[mesh.indices[k]] = uint32_t(k / 3);
        }
    const float scale = meshopt_simplifyScale(mesh.positions.data(), numVertices, 3 * sizeof(float));
    // Each level from the one before, on that one's own vertices; `original`
    // maps them back to the full mesh's.
    const Mesh* previous = &mesh;
    std::vector<uint32_t> original(numVertices), source, simplified;
    for (uint32_t v = 0; v < numVertices; ++v) original[v] = v;
    float error = 0.0f;
    out.levels.reserve(kMaxLevels);  // `previous` points into it
    for (int level = 0; level < kMaxLevels; ++level) {
        const size_t count = previous->indices.size();
        simplified.resize(count);
        float relativeError = 0.0f;
        // Borders stay where they are: where a mesh meets another, or splits its
        // vertices for a seam of normals or texture coordinates, no crack opens.
        const size_t kept = meshopt_simplify(simplified.data(), previous->indices.data(), count, previous->positions.data(),
                                             previous->numVertices(), 3 * sizeof(float), count / 2 / 3 * 3, 1.0f,
                                             meshopt_SimplifyLockBorder, &relativeError);
        // Stop where simplification stalls (the borders hold it) or little is left.
        if (kept == 0 || kept > count * 9 / 10) break;
        simplified.resize(kept);
        // meshoptimizer's error is relative to the extent of the mesh it was given,
        // which simplification keeps.
        error += relativeError * scale;
        MeshLevel l;
        l.mesh = compactLevel(*previous, simplified, source);
        for (uint32_t& v : source) v = original[v];
        original = source;
        l.triangleIds.resize(kept / 3);
        for (size_t t = 0; t < kept / 3; ++t) l.triangleIds[t] = firstTriangle[original[l.mesh.indices[3 * t]]];
        if (withClusters)
            l.clusters = buildTriangleClusters(l.mesh.positions.data(), l.mesh.numVertices(), l.mesh.indices.data(), uint32_t(kept));
        l.error = error;
        out.levels.push_back(std::move(l));
        previous = &out.levels.back().mesh;
        if (kept / 3 < kMinLevelTriangles / 4) break;
    }
    return out;
}

int chooseMeshLevel(const MeshLevels& m, const glm::mat4& world, const Camera& camera, float pixelsPerUnit, float maxPixels) {
    if (m.levels.empty()) return -1;
    const float scale = std::max({glm::length(glm::vec3(world[0])), glm::length(glm::vec3(world[1])), glm::length(glm::vec3(world[2]))});
    // Pixels per object unit at the nearest part.
    float nearestPixelsPerUnit = 0.0f;
    for (const BoundingSphere& part : m.parts) {
        const float radius = part.radius * scale;
        float perUnit = pixelsPerUnit;
        if (!camera.orthographic) {
            const float distance = glm::length(glm::vec3(world * glm::vec4(part.center, 1.0f)) - camera.eye) - radius;
            if (!(distance > camera.nearPlane)) return -1;
            perUnit /= distance;
        }
        nearestPixelsPerUnit = std::max(nearestPixelsPerUnit, perUnit * scale);
    }
    // A level whose triangles would grow past kMaxLevelTrianglePixels on average
    // (all as near as the nearest part, facing the camera) is not taken: big
    // triangles cost the raster its shading pass, more than set-up saves.
    const float surfacePixels = m.area * nearestPixelsPerUnit * nearestPixelsPerUnit;
    for (int k = int(m.levels.size()) - 1; k >= 0; --k) {
        const MeshLevel& level = m.levels[size_t(k)];
        const float trianglePixels = surfacePixels / float(level.mesh.numTriangles());
        if (trianglePixels <= kMaxLevelTrianglePixels && level.error * nearestPixelsPerUnit <= maxPixels) return k;
    }
    return -1;
}

}  // namespace obscura::detail
