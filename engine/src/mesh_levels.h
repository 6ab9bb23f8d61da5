#pragma once
// Levels of detail: coarser versions of a mesh (meshoptimizer's edge-collapse
// simplification, on the mesh's own vertices), and the choice of one per draw
// from how far, on screen, the simplification moves the surface.
#include <cstdint>
#include <vector>

#include <glm/mat4x4.hpp>

#include "obscura/rasterizer.h"
#include "obscura/scene.h"

namespace obscura::detail {

//! One simplified version of a mesh: its triangles on the vertices they use,
//! with every attribute stream of the full mesh.
struct MeshLevel {
    Mesh mesh;
    //! Per triangle, a triangle of the full mesh that shares its first vertex:
    //! the id it is drawn with, so that primitive ids keep naming the full mesh's triangles.
    std::vector<uint32_t> triangleIds;
    std::vector<TriangleCluster> clusters;  //!< empty without cluster culling
    float error = 0.0f;  //!< object units: meshoptimizer's estimate of how far the surface moved, summed over the levels
};

struct MeshLevels {
    //! Object-space spheres around the full mesh's clusters of triangles: a mesh
    //! of several parts (six balls in one mesh) is as near as its nearest part,
    //! and covers what its parts cover.
    std::vector<BoundingSphere> parts;
    float area = 0.0f;              //!< object-space surface area of the full mesh
    std::vector<MeshLevel> levels;  //!< each with about half the triangles of the one before
};

//! The levels of a mesh of at least kMinLevelTriangles triangles (none for a
//! smaller one). fullClusters: the full mesh's clusters, if the caller has them
//! (built here otherwise); withClusters: each level gets its own.
MeshLevels buildMeshLevels(const Mesh& mesh, const std::vector<TriangleCluster>& fullClusters, bool withClusters);
inline constexpr uint32_t kMinLevelTriangles = 256;
inline constexpr float kMaxLevelTrianglePixels = 256.0f;

//! The coarsest level whose error, drawn with `world` and seen by `camera` at
//! the mesh's nearest part, spans at most maxPixels on screen, and whose
//! triangles, as near as that part, cover at most kMaxLevelTrianglePixels each
//! on average; -1: the
//! full mesh. pixelsPerUnit is the projection's P[1][1] times half the image
//! height: pixels per world unit at unit distance (perspective) or anywhere
//! (orthographic). A camera within a part's sphere gets the full mesh.
int chooseMeshLevel(const MeshLevels& levels, const glm::mat4& world, const Camera& camera, float pixelsPerUnit, float maxPixels);

}  // namespace obscura::detail
