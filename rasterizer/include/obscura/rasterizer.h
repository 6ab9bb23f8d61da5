#pragma once
// Tile-based, multithreaded CPU rasterizer that writes a G-buffer.
//
// Pipeline (one frame): vertex processing (each vertex transformed once) ->
// triangle set-up, clipping and binning in parallel chunks -> per-tile
// rasterization of a visibility buffer (inverse-w depth + triangle id),
// descending from 128x128-pixel tiles to 8x8 blocks with SIMD edge
// evaluation -> per-tile resolve of attributes into the caller's G-buffer.
//
// Conventions: right-handed, OpenGL clip space (as glm::perspective), pixel
// centres at (x + 0.5, y + 0.5), image row 0 at the top. Front faces are
// counter-clockwise in normalized device coordinates.
//
// Depth: the depth test compares interpolated 1/w (reversed, infinite-far
// semantics: larger is nearer, cleared to 0, test GREATER, float32). 1/w is
// affine in screen space and spreads float precision evenly over view
// distance, so it is both the depth key and the perspective-correction term.
// The G-buffer's depth plane holds the linear view depth w = 1/(1/w).
// Hence the projection must be perspective with w_clip = -z_view.
//
// Determinism: within a tile, triangles are rasterized in submission order and
// ties in depth keep the earlier triangle, so the planes never depend on the
// number of threads or on how the scheduler orders tasks.
#include <cstdint>
#include <memory>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "obscura/gbuffer.h"
#include "obscura/scheduler.h"
#include "obscura/simd.h"
#include "obscura/status.h"
#include "obscura/texture.h"

namespace obscura {

enum class CullMode : uint8_t {
    kNone,   //!< double-sided: both faces drawn, back faces get the flipped normal
    kBack,   //!< clockwise (in NDC) triangles are discarded
    kFront,  //!< counter-clockwise triangles are discarded
};

//! A run of consecutive triangles of a draw, with object-space bounds, so that
//! a run wholly outside the view, or wholly facing away from it, skips vertex
//! processing and set-up. Culling a cluster never changes a pixel: it drops
//! only triangles that set-up would have culled one by one.
struct TriangleCluster {
    uint32_t firstTriangle = 0;  //!< index into the draw's triangles (indices / 3)
    uint32_t numTriangles = 0;
    uint32_t firstVertex = 0;    //!< every index of these triangles is in [firstVertex, firstVertex + numVertices)
    uint32_t numVertices = 0;
    glm::vec3 center{0.0f};      //!< object-space box of their vertices: centre
    glm::vec3 halfExtent{0.0f};  //!< and half size (>= 0)
    glm::vec3 coneAxis{0.0f};    //!< unit axis of the cone holding every face normal (winding order,
                                 //!< counter-clockwise front); zero: no cone, never culled as back-facing
    float coneSinHalfAngle = 1.0f;  //!< sin of the cone's half angle, in [0, 1)
};

//! Clusters of consecutive triangles (kClusterTriangles each, the last one
//! shorter) of an indexed triangle list, with their boxes and normal cones.
//! A triangle of zero area (before snapping) leaves its cluster without a cone.
std::vector<TriangleCluster> buildTriangleClusters(const float* positions, uint32_t numVertices, const uint32_t* indices,
                                                   uint32_t numIndices);
//! Triangles per cluster of buildTriangleClusters.
inline constexpr uint32_t kClusterTriangles = 32;

//! One mesh instance. All pointers are borrowed for the duration of render().
struct DrawCall {
    const float* positions = nullptr;  //!< xyz per vertex, object space, numVertices * 3 floats
    const float* normals = nullptr;    //!< xyz per vertex, object space; nullptr = flat face normals
    const uint32_t* indices = nullptr; //!< three per triangle, each < numVertices
    uint32_t numVertices = 0;
    uint32_t numIndices = 0;           //!< multiple of 3
    glm::mat4 world{1.0f};             //!< object -> world
    CullMode cull = CullMode::kBack;
    uint32_t albedo = 0xFFFFFFFFu;     //!< RGBA8 base colour (RGB sRGB-encoded, A the alpha test's); the texture's factor
    const float* texcoords = nullptr;  //!< uv per vertex (texture space, transforms applied); needed for a texture
    const TextureView* baseColorTexture = nullptr;  //!< multiplied (in linear space) by albedo; nullptr = none
    //! Linear RGBA per vertex (glTF COLOR_0), multiplied with albedo and the
    //! texture, interpolated perspective-correct; nullptr = none.
    const float* colors = nullptr;
    //! Optional tangent-space normal map (a linear TextureView): its uv per
    //! vertex (transforms applied), tangents per vertex (object space xyz and
    //! the bitangent's sign w, 4 floats) and the scale of its x and y. Needs
    //! all three and vertex normals; the G-buffer normal is then the mapped one.
    const TextureView* normalTexture = nullptr;
    const float* normalTexcoords = nullptr;
    const float* tangents = nullptr;
    float normalScale = 1.0f;
    //! Optional baked ambient occlusion (a linear TextureView, its R channel)
    //! and its uv per vertex: 1 + strength (R - 1) goes to the G-buffer albedo's
    //! alpha (255 = no occlusion, what every other pixel gets).
    const TextureView* occlusionTexture = nullptr;
    const float* occlusionTexcoords = nullptr;
    float occlusionStrength = 1.0f;
    //! Optional emissive texture (sRGB) and metallic-roughness texture
    //! (linear), each with its uv per vertex: their texels go to the G-buffer's
    //! emissive and metallicRoughness planes, when the target has them.
    const TextureView* emissiveTexture = nullptr;
    const float* emissiveTexcoords = nullptr;
    const TextureView* metallicRoughnessTexture = nullptr;
    const float* metallicRoughnessTexcoords = nullptr;
    float alphaCutoff = -1.0f;         //!< fragments whose alpha (albedo x texture) is below it are discarded; < 0 = off
    //! The G-buffer albedo's A gets the fragment's alpha (albedo x texture x
    //! vertex colour) instead of the baked occlusion: a layer to blend.
    bool alphaToAlbedo = false;
    //! Optional: clusters covering the draw's triangles in order, contiguous, from
    //! triangle 0 to the last (a draw whose clusters do not is drawn unclustered).
    const TriangleCluster* clusters = nullptr;
    uint32_t numClusters = 0;
    //! Optional: per triangle, the id it takes within the draw (< idCount), for
    //! a simplified mesh drawn with its full mesh's triangle ids. Null: its
    //! position in indices. idCount: how many ids the draw spans (the next
    //! draw's ids start after them); 0 = numIndices / 3.
    const uint32_t* triangleIds = nullptr;
    uint32_t idCount = 0;
};

struct RasterFrame {
    const DrawCall* draws = nullptr;
    uint32_t numDraws = 0;
    glm::mat4 view{1.0f};        //!< world -> view (glm::lookAt)
    //! view -> clip: perspective (glm::perspective, w_clip = -z_view) or
    //! orthographic (glm::ortho, w_clip = 1)
    glm::mat4 projection{1.0f};
};

struct RasterSettings {
    SimdTarget simd = SimdTarget::kBest;  //!< kernel target; kScalar is the portable reference
};

//! Per-frame counters and stage times (milliseconds of wall time).
struct RasterStats {
    double vertexMs = 0;      //!< vertex transform
    double setupMs = 0;       //!< clip, cull, snap, set-up and binning
    double rasterMs = 0;      //!< tile rasterization and attribute resolve
    double coverageMs = 0;    //!< edge coverage (only with a coverage plane)
    uint64_t verticesIn = 0;      //!< vertices transformed
    uint64_t trianglesIn = 0;     //!< triangles submitted
    uint64_t trianglesSetUp = 0;  //!< triangles (after clipping) that reached binning
    uint64_t binEntries = 0;      //!< triangle-tile pairs (a box of up to 2 x 2 tiles counts each of them)
    uint32_t rejectedDraws = 0;   //!< draws refused (bad pointers, non-finite transform)
    uint64_t rejectedTriangles = 0;  //!< triangles with an out-of-range index
    uint64_t clustersIn = 0;         //!< clusters of the valid draws
    uint64_t clustersCulled = 0;     //!< of those, wholly outside the view or facing away
    uint64_t trianglesInCulledClusters = 0;  //!< triangles skipped with them (counted in trianglesIn)
    uint64_t edgePixels = 0;         //!< pixels given coverage samples (obscura/edge_coverage.h)
};

class Rasterizer {
public:
    explicit Rasterizer(const RasterSettings& settings = {});
    ~Rasterizer();
    Rasterizer(const Rasterizer&) = delete;
    Rasterizer& operator=(const Rasterizer&) = delete;

    //! Rasterizes `frame` into `target` (every pixel of every plane is written;
    //! the coverage plane, edge_coverage.h, only when target.coverage is set).
    //! target.width/height in [1, kMaxImageSize]. Scratch grows to the largest
    //! frame seen and is reused, so steady-state frames do not allocate.
    //! Bad draws are skipped and counted in `stats`; the frame still completes.
    //! Not thread-safe on one instance; distinct instances are independent.
    Status render(const RasterFrame& frame, const GBufferView& target, Scheduler& scheduler,
                  RasterStats* stats = nullptr);

private:
    struct Impl;
    std::unique_ptr<Impl> mImpl;
};

}  // namespace obscura
