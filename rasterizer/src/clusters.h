#pragma once
// Cluster culling before vertex processing: a cluster whose box lies outside
// one of the planes set-up culls against, or whose triangles all face away
// from the eye, is dropped whole. Both tests are conservative with margins
// far above float rounding, so only triangles set-up would have culled one by
// one are dropped, and no pixel changes (tests/cluster_test.cpp).
//
// Cost: ~19 ns per cluster on one thread, scalar (box against 7 planes with
// its rounding margin, then the cone): 0.12 ms of the 1080p default frame on
// 2 threads for 13173 clusters, as much as set-up saves on the 172k triangles
// culled with them (session 9, alternated: set-up 2.63 -> 2.47 ms, vertex
// 0.39 -> 0.51, G-buffer level). Left to do: the same test on 16 clusters per
// vector (Highway, clusters in structure-of-arrays form); then on by default.
#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

#include "obscura/rasterizer.h"

namespace obscura::detail {

class ClusterCuller {
public:
    //! clipFromObject = projection * viewFromObject.
    ClusterCuller(const glm::mat4& clipFromObject, const glm::mat4& viewFromObject, const glm::mat4& projection, CullMode cull);
    bool culled(const TriangleCluster& c) const;

private:
    // Rows x, y, z, w of clipFromObject and their absolute values: the box's
    // clip coordinates are intervals centre +- reach per row, and the vertex
    // kernel's outcode planes (x > w, x < -w, ...) are sums of two rows.
    float mRow[4][4], mAbsRow[4][4];
    float mAbsPlane[7][3];  // |w - x|, |w + x|, ..., |w|: the exact reach of each plane over a box
    bool mCones = false;  // back faces culled and viewFromObject a rotation times a positive scale
    glm::vec3 mEye{0.0f};  // the eye in object space (cones keep their angles there)
};

//! Whether `clusters` cover triangles [0, numTriangles) in order with vertex
//! ranges inside [0, numVertices): otherwise the draw is drawn unclustered.
bool clustersValid(const TriangleCluster* clusters, uint32_t numClusters, uint32_t numTriangles, uint32_t numVertices);

}  // namespace obscura::detail
