#pragma once
// Cluster culling before vertex processing: a cluster whose box lies outside
// one of the planes set-up culls against, or whose triangles all face away
// from the eye, is dropped whole. Both tests are conservative with margins
// far above float rounding, so only triangles set-up would have culled one by
// one are dropped, and no pixel changes (tests/engine/cluster_test.cpp).
//
// The test is written twice, operation for operation: clusterCulled (scalar,
// the reference) and the Highway kernel (cluster_kernel.cpp), 16 clusters per
// AVX-512 vector, whose decisions a test compares with it on every target.
// What it costs and gains: docs/performance.md.
#include <cstdint>

#include <glm/mat4x4.hpp>

#include "obscura/rasterizer.h"
#include "obscura/simd.h"

namespace obscura::detail {

//! One draw's cluster test, as plain data.
struct ClusterCullParams {
    // Rows x, y, z, w of clipFromObject and their absolute values: the box's
    // clip coordinates are intervals centre +- reach per row, and the vertex
    // kernel's outcode planes (x > w, x < -w, ...) are sums of two rows.
    float row[4][4];
    float absRow[4][4];
    float absPlane[7][3];  // |w - x|, |w + x|, |w - y|, |w + y|, |w - z|, |w + z|, |w|: each plane's reach over a box
    int32_t cones;         // back faces culled and viewFromObject a rotation times a positive scale
    float eye[3];          // the eye in object space (cones keep their angles there)
};

//! clipFromObject = projection * viewFromObject.
ClusterCullParams makeClusterCullParams(const glm::mat4& clipFromObject, const glm::mat4& viewFromObject, const glm::mat4& projection,
                                        CullMode cull);
bool clusterCulled(const ClusterCullParams& p, const TriangleCluster& c);

//! culled[i] = clusterCulled(p, clusters[i]) ? 1 : 0 for i < count.
using CullClustersFn = void (*)(const ClusterCullParams& p, const TriangleCluster* clusters, uint32_t count, uint8_t* culled);
//! The kernel for `target` (already resolved: not kBest, and supported).
CullClustersFn clusterKernel(SimdTarget target);


}  // namespace obscura::detail
