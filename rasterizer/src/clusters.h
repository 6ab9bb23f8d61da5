#pragma once
// Cluster culling before vertex processing: a cluster whose box lies outside
// one of the planes set-up culls against, or whose triangles all face away
// from the eye, is dropped whole. Both tests are conservative with margins
// far above float rounding, so only triangles set-up would have culled one by
// one are dropped, and no pixel changes (tests/cluster_test.cpp).
//
// The test is written twice, operation for operation: clusterCulled (scalar,
// the reference) and the Highway kernel (cluster_kernel.cpp), 16 clusters per
// AVX-512 vector, whose decisions a test compares with it on every target.
//
// Cost and gain (1080p, 2 threads): the default view culls 5364 of
// 13173 clusters (172k of 421k triangles, 40k of 224k vertices). The cull took
// 0.13 ms scalar, 0.05-0.07 ms with the kernel, plus 0.03 ms for the serial
// pass that merges the survivors into triangle runs and vertex ranges; the
// vertex transform gets 0.05 ms and set-up 0.16-0.39 ms faster. G-buffer:
// faster in 6 of 8 alternated runs (11.59 -> 11.25 ms, the VM in a slow state),
// level with the scalar cull in a fast state (7.49 vs 7.52); the tiny-triangles
// mesh (31250 clusters, 1374 culled) 17.9 -> 18.3 ms. Hence off, then.
// Frames with and without culling alternated in one process (so
// the VM's drift cancels), 20-30 pairs each: before the prefetch below, the
// default view's G-buffer -1.7%, -1.0%, +0.4%, -0.4% in four sittings, the
// tiny-triangles mesh +0.9%, +1.4%. The kernel's gathers waited on memory
// (70% of its samples on the first gather of a group): prefetching the group
// two ahead took the cull from 1.0 to 0.55 ms at detail 8 (105k clusters) and
// from 0.14 to 0.08 ms on the default scene. Then: default view -1.3%, -0.9%,
// -1.2% (15-23 of 20-30 pairs), 720p -0.8%, detail 8 -6.0% (19 of 20), the
// tiny-triangles mesh +0.45% (nothing to cull there: 1374 of 31250 clusters).
// Hence on by default (FrameSettings::clusterCulling). The cull tasks also
// check the clusters and merge the survivors into runs and vertex ranges (the
// serial step only joins them at task boundaries): serially, the check took
// 0.26 ms per frame at detail 8 and the merge 0.03 ms on the default scene.
// Left to try: the clusters as structure of arrays (no gathers), bigger
// clusters where a mesh is flat, culling clusters of 32 x 8 first, culling
// and transforming in one stage.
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
