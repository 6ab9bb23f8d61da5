#include "obscura/rasterizer.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <type_traits>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <hwy/aligned_allocator.h>

#include "binning.h"
#include "clusters.h"
#include "edge_coverage.h"
#include "core/api_guard.h"
#include "core/matrix_checks.h"
#include "core/parallel.h"
#include "core/timing.h"
#include "obscura/color.h"
#include "setup.h"
#include "setup_kernel.h"
#include "tile_scratch.h"
#include "tile_kernel.h"
#include "vertex_kernel.h"

namespace obscura {
namespace {

using detail::PostVertex;
using detail::kTile;
using detail::SetupTri;
using detail::TileRange;

constexpr uint32_t kVerticesPerTask = 8192;
// Set-up chunks: kChunksPerWorker per worker thread, for load balance, but no
// smaller than kMinTrianglesPerChunk. Each chunk costs set-up and binning work
// per screen tile (its bin offsets) and every tile a range per chunk.
constexpr uint32_t kMinTrianglesPerChunk = 2048;
constexpr uint32_t kChunksPerWorker = 32;
constexpr uint32_t kMaxChunks = 4096;  // bounds the per-tile loop over chunks
constexpr uint32_t kClustersPerTask = 1024;
// Vertex ranges of surviving clusters closer than this merge into one (fewer,
// longer vertex tasks; the vertices between are transformed for nothing).
constexpr uint32_t kVertexGap = 64;

// Appends [v.begin, v.end) to a list of vertex ranges, merged into its last
// range while they overlap or lie within kVertexGap of each other.
template <class RangeT>
void mergeVertexRange(std::vector<RangeT>* ranges, RangeT v) {
    if (!ranges->empty()) {
        RangeT& last = ranges->back();
        if (v.begin <= last.end + kVertexGap && v.end + kVertexGap >= last.begin) {
            last.begin = std::min(last.begin, v.begin);
            last.end = std::max(last.end, v.end);
            return;
        }
    }
    ranges->push_back(v);
}

struct DrawInfo {
    bool valid = false;
    bool textured = false;
    bool coloured = false;      // vertex colours
    bool normalMapped = false;  // a normal texture
    bool occluded = false;      // an occlusion texture
    bool emissive = false;      // an emissive texture
    bool metallicRoughness = false;  // a metallic-roughness texture
    // Every triangle through the scalar set-up: the vector one carries no
    // colour, tangent or further uv planes, and such draws are rare.
    bool scalarSetup() const { return coloured || normalMapped || occluded || emissive || metallicRoughness; }
    bool shaded() const { return textured || scalarSetup(); }  // it needs a DrawShading
    glm::mat3 viewFromObject3{1.0f};  // for tangents
    detail::DrawShading shading{};
    uint32_t firstVertex = 0;   // into the post-transform vertex array
    uint32_t firstPrim = 0;     // global triangle index of the draw's first triangle
    glm::mat4 clipFromObject{1.0f};
    glm::mat3 viewNormalFromObject{1.0f};
    bool clustered = false;     // it has clusters, culled by Impl::clusterTasks[firstTask, endTask)
    uint32_t firstCluster = 0;  // into Impl::clusterCulled
    uint32_t firstTask = 0, endTask = 0;
};

// [begin, end) of one draw's clusters, vertices or triangles (the list's name says which).
struct DrawSpan {
    uint32_t draw, begin, end;
};

// A set-up task: runs Impl::chunkRuns[firstRun, endRun) of one draw, written
// to the set-up arena from arenaOffset on.
struct SetupChunkTask {
    uint32_t draw, firstRun, endRun, arenaOffset;
};

struct TriangleRun {
    uint32_t begin, end;
};

// What a cluster task leaves for the serial step: its draw's surviving
// clusters as triangle runs (consecutive clusters merged) and vertex ranges
// (merged while they overlap or nearly touch), in cluster order.
// The task also checks its clusters, in parallel: each is non-empty, follows
// the previous one and stays inside the draw's triangles and vertices; the
// serial step checks that the tasks' spans [firstTriangle, endTriangle) join
// up from triangle 0 to the last. A draw whose clusters fail is drawn
// unclustered (tests/engine/cluster_test.cpp, Cluster.InvalidClustersAreIgnored).
struct ClusterTaskOut {
    std::vector<TriangleRun> runs;
    std::vector<TriangleRun> vertexRanges;
    uint64_t clustersCulled = 0, trianglesCulled = 0, trianglesKept = 0;
    uint32_t firstTriangle = 0, endTriangle = 0;
    bool valid = false;
};

struct Chunk {
    const SetupTri* tris = nullptr;  // numTris set-up triangles, in the arena or in overflow
    uint32_t numTris = 0;
    std::vector<SetupTri> overflow;  // only when clipping emits more triangles than came in
    std::vector<detail::SetupTex> texs;
    detail::ChunkBins bins;
    detail::BinScratch binScratch;
    std::vector<uint32_t> binCodes;   // per triangle, from set-up: its single tile and shading bit (detail::binCode)
    uint32_t rejected = 0;
};

}  // namespace

struct Rasterizer::Impl {
    detail::TileKernels kernels{};
    detail::TransformVerticesFn transform = nullptr;
    detail::SetupTrianglesFn setupTriangles = nullptr;
    detail::CullClustersFn cullClusterKernel = nullptr;
    detail::EdgePixelsFn edgePixels = nullptr;
    detail::SamplePixelFn samplePixel = nullptr;
    detail::MatchSamplesFn matchSamples = nullptr;

    // Per-frame inputs, valid during render().
    const RasterFrame* frame = nullptr;
    detail::DepthKey depthKey;
    GBufferView target;
    detail::ViewportParams viewport{};
    int tilesX = 0, tilesY = 0;

    // Scratch, grown to the largest frame seen and reused.
    std::vector<DrawInfo> draws;
    std::vector<DrawSpan> clusterTasks;  // clusters of one draw per task
    std::vector<uint8_t> clusterCulled;  // per cluster of the clustered draws
    std::vector<ClusterTaskOut> clusterOut;  // per cluster task (capacities kept across frames)
    std::vector<TriangleRun> vertexRanges;   // one draw's merged vertex ranges (serial step)
    std::vector<DrawSpan> drawRanges;    // per valid draw, its runs of triangles to set up
    std::vector<TriangleRun> chunkRuns;  // the set-up chunks' runs, chunk by chunk
    std::vector<DrawSpan> vertexTasks;   // vertices of one draw per task
    std::vector<SetupChunkTask> triangleTasks;
    std::vector<PostVertex, detail::LargeAllocator<PostVertex>> vertices;
    std::vector<float, detail::LargeAllocator<float>> vertexUv;  // texcoords / w, 2 per vertex (textured draws only)
    std::vector<SetupTri, detail::LargeAllocator<SetupTri>> triArena;  // one slot per input triangle
    std::vector<Chunk> chunks;
    std::vector<uint32_t> tileRangeStart;  // numTiles + 1 offsets into tileRanges
    std::vector<TileRange> tileRanges;
    detail::TileScratchPool tileScratch;
    std::vector<uint32_t> coverageFirstPrim;  // per draw, for the coverage pass
    std::vector<uint64_t> coverageEdges;      // per tile

    // The frame's stages, in order; each parallel one runs the task below it.
    struct DrawTotals {
        uint32_t vertices = 0, clusters = 0;
        bool anyTextured = false;
    };
    DrawTotals prepareDraws(RasterStats& stats);
    uint64_t cullClustersStage(uint32_t numClusters, Scheduler& scheduler, RasterStats& stats);
    void transformStage(const DrawTotals& totals, Scheduler& scheduler);
    void setupStage(uint64_t survivingTriangles, Scheduler& scheduler);
    void buildTileRanges(RasterStats& stats);
    void rasterStage(Scheduler& scheduler);
    uint64_t coverageStage(Scheduler& scheduler);
    void coverageTile(uint32_t tile);

    void cullClusters(uint32_t task);
    void transformVertices(uint32_t task);
    void setupChunk(uint32_t chunk);
    void rasterTile(uint32_t tile);
    static Status render(Impl& m, const RasterFrame& frame, const GBufferView& target, Scheduler& scheduler,
                         RasterStats* statsOut);
};

Rasterizer::Rasterizer(const RasterSettings& settings) : mImpl(std::make_unique<Impl>()) {
    const SimdTarget target = resolveSimdTarget(settings.simd);
    mImpl->kernels = detail::tileKernels(target);
    mImpl->transform = detail::vertexKernel(target);
    mImpl->setupTriangles = detail::setupKernel(target);
    mImpl->cullClusterKernel = detail::clusterKernel(target);
    mImpl->edgePixels = detail::edgePixelsKernel(target);
    mImpl->samplePixel = detail::samplePixelKernel(target);
    mImpl->matchSamples = detail::matchSamplesKernel(target);
}

Rasterizer::~Rasterizer() = default;

void Rasterizer::Impl::cullClusters(uint32_t task) {
    const DrawSpan& r = clusterTasks[task];
    const DrawCall& d = frame->draws[r.draw];
    const DrawInfo& info = draws[r.draw];
    const detail::ClusterCullParams params = detail::makeClusterCullParams(info.clipFromObject, frame->view * d.world, frame->projection, d.cull);
    cullClusterKernel(params, d.clusters + r.begin, r.end - r.begin, clusterCulled.data() + info.firstCluster + r.begin);
    const uint8_t* culled = clusterCulled.data() + info.firstCluster;
    // The survivors' runs and vertex ranges, here rather than in the serial step.
    ClusterTaskOut& out = clusterOut[task];
    out.runs.clear();
    out.vertexRanges.clear();
    out.clustersCulled = out.trianglesCulled = out.trianglesKept = 0;
    const uint32_t numTris = d.numIndices / 3, numVerts = d.numVertices;
    uint32_t next = d.clusters[r.begin].firstTriangle;
    bool valid = true;
    out.firstTriangle = next;
    for (uint32_t c = r.begin; c < r.end; ++c) {
        const TriangleCluster& cl = d.clusters[c];
        // Without branches (nothing below reads memory through these fields, and
        // the serial step drops an invalid draw's lists).
        valid &= (cl.firstTriangle == next) & (cl.numTriangles != 0) & (cl.firstTriangle <= numTris) &
                 (cl.numTriangles <= numTris - cl.firstTriangle) & (cl.firstVertex <= numVerts) &
                 (cl.numVertices <= numVerts - cl.firstVertex);
        next = cl.firstTriangle + cl.numTriangles;
        if (culled[c]) {
            ++out.clustersCulled;
            out.trianglesCulled += cl.numTriangles;
            continue;
        }
        out.trianglesKept += cl.numTriangles;
        if (!out.runs.empty() && cl.firstTriangle == out.runs.back().end) {
            out.runs.back().end += cl.numTriangles;
        } else {
            out.runs.push_back({cl.firstTriangle, cl.firstTriangle + cl.numTriangles});
        }
        mergeVertexRange(&out.vertexRanges, {cl.firstVertex, cl.firstVertex + cl.numVertices});
    }
    out.endTriangle = next;
    out.valid = valid;
}

void Rasterizer::Impl::transformVertices(uint32_t task) {
    const DrawSpan& r = vertexTasks[task];
    const DrawCall& d = frame->draws[r.draw];
    const DrawInfo& info = draws[r.draw];
    detail::VertexBatch batch;
    std::memcpy(batch.clipFromObject, glm::value_ptr(info.clipFromObject), sizeof(batch.clipFromObject));
    std::memcpy(batch.viewNormalFromObject, glm::value_ptr(info.viewNormalFromObject), sizeof(batch.viewNormalFromObject));
    batch.positions = d.positions + 3 * size_t(r.begin);
    batch.normals = d.normals ? d.normals + 3 * size_t(r.begin) : nullptr;
    batch.texcoords = info.textured ? d.texcoords + 2 * size_t(r.begin) : nullptr;
    batch.count = r.end - r.begin;
    batch.uvOut = info.textured ? &vertexUv[2 * (size_t(info.firstVertex) + r.begin)] : nullptr;
    transform(batch, viewport, &vertices[info.firstVertex + r.begin]);
}

// One set-up task. One function on purpose: the cull loop is compiled per
// vertex-normal and texturing kind, and its lambdas share the chunk's state.
void Rasterizer::Impl::setupChunk(uint32_t chunkIndex) {
    const SetupChunkTask& r = triangleTasks[chunkIndex];
    const DrawCall& d = frame->draws[r.draw];
    const DrawInfo& info = draws[r.draw];
    Chunk& chunk = chunks[chunkIndex];
    chunk.texs.clear();
    chunk.rejected = 0;
    chunk.binCodes.clear();
    uint32_t chunkTris = 0;
    for (uint32_t k = r.firstRun; k < r.endRun; ++k) chunkTris += chunkRuns[k].end - chunkRuns[k].begin;
    detail::SetupSink sink{triArena.data() + r.arenaOffset, chunkTris, &chunk.overflow, &chunk.texs, &chunk.binCodes};
    const PostVertex* base = vertices.data() + info.firstVertex;
    const detail::DrawShading* shading = info.shaded() ? &info.shading : nullptr;
    // The G-buffer's alpha is the material's occlusion (none for an untextured
    // triangle), or for a blended layer its alpha.
    const uint32_t albedo = d.alphaToAlbedo ? d.albedo : (d.albedo & 0x00FFFFFFu) | 0xFF000000u;
    // The clip-space vertex, recomputed for the few triangles that need clipping
    // with the operations of the vertex kernel (glm's products).
    auto clipVertex = [&](uint32_t i) {
        detail::ClipVertex c;
        c.pos = info.clipFromObject * glm::vec4(d.positions[3 * i], d.positions[3 * i + 1], d.positions[3 * i + 2], 1.0f);
        c.normal = d.normals ? info.viewNormalFromObject * glm::vec3(d.normals[3 * i], d.normals[3 * i + 1], d.normals[3 * i + 2])
                             : glm::vec3(0.0f);
        c.uv = info.textured ? glm::vec2(d.texcoords[2 * i], d.texcoords[2 * i + 1]) : glm::vec2(0.0f);
        if (info.coloured) c.color = glm::vec4(d.colors[4 * i], d.colors[4 * i + 1], d.colors[4 * i + 2], d.colors[4 * i + 3]);
        if (info.normalMapped) {
            const float* t = d.tangents + 4 * size_t(i);
            c.tangent = glm::vec4(info.viewFromObject3 * glm::vec3(t[0], t[1], t[2]), t[3]);
            c.uv2 = glm::vec2(d.normalTexcoords[2 * i], d.normalTexcoords[2 * i + 1]);
        }
        if (info.occluded) c.uv3 = glm::vec2(d.occlusionTexcoords[2 * i], d.occlusionTexcoords[2 * i + 1]);
        if (info.emissive) c.uv4 = glm::vec2(d.emissiveTexcoords[2 * i], d.emissiveTexcoords[2 * i + 1]);
        if (info.metallicRoughness) c.uv5 = glm::vec2(d.metallicRoughnessTexcoords[2 * i], d.metallicRoughnessTexcoords[2 * i + 1]);
        return c;
    };
    // Triangles that need no clipping are staged and set up a vector at a time
    // (setup_kernel.h); clipped ones go through emitFacing, after the staged
    // ones so that the order stays the submission order. The culls stay
    // scalar and branchy: their branches predict well, and an 8-lane 64-bit
    // gather saves no loads over scalar ones.
    detail::SetupBatch batch;
    auto flush = [&] {
        if (batch.count) setupTriangles(batch, albedo, shading, viewport, sink);
    };
    const float* uvs = info.textured ? vertexUv.data() + 2 * size_t(info.firstVertex) : nullptr;
    const bool keepCentreless = viewport.keepCentreless;
    uint32_t rejected = 0;
    // Culls (frustum first) and sets up one triangle unless it needs clipping
    // (returns false: the caller clips its clip-space vertices). Everything the
    // loop reads per triangle reaches it by value, and the loop is compiled per
    // vertex-normal and texturing kind: the vector stores into the batch may
    // alias anything, so the draw's fields and variables the lambdas capture by
    // reference were reloaded for every triangle, and both kinds tested.
    auto setUp = [&](auto texturedTag, const PostVertex& v0, const PostVertex& v1, const PostVertex& v2, uint32_t i0, uint32_t i1,
                     uint32_t i2, CullMode cullMode, const float* uv, uint32_t prim) __attribute__((always_inline)) {
        if (v0.outcode & v1.outcode & v2.outcode) return true;  // all outside one frustum plane
        // The clipping path's emitFacing sets up what the vector set-up cannot (DrawInfo::scalarSetup).
        if (v0.needsClip | v1.needsClip | v2.needsClip | uint32_t(info.scalarSetup())) return false;
        auto emit = [&](const auto& a, const auto& b, const auto& c, bool back, int64_t area) {
            // A dense mesh far away is mostly such triangles: dropped before they are staged.
            if (!keepCentreless && !detail::boxHoldsACentre(a, b, c)) return;
            batch.add(a, b, c, back, area, prim);
            if (batch.count == detail::kSetupBatch) flush();
        };
        if constexpr (decltype(texturedTag)::value) {
            auto uvAt = [uv](uint32_t i) { return glm::vec2(uv[2 * size_t(i)], uv[2 * size_t(i) + 1]); };
            detail::cullTriangle(v0.withUv(uvAt(i0)), v1.withUv(uvAt(i1)), v2.withUv(uvAt(i2)), cullMode, emit);
        } else {
            detail::cullTriangle(v0, v1, v2, cullMode, emit);
        }
        return true;
    };
    auto clip = [&](const detail::ClipVertex& c0, const detail::ClipVertex& c1, const detail::ClipVertex& c2, uint32_t primId) {
        flush();
        detail::setupClippedTriangle(c0, c1, c2, d.cull, primId, albedo, shading, viewport, sink);
    };
    auto cullLoop = [&](auto normalsTag, auto texturedTag) {
        const uint32_t* const idx = d.indices;
        const uint32_t nv = d.numVertices, prim0 = info.firstPrim;
        const uint32_t* const triangleIds = d.triangleIds;
        const PostVertex* const vb = base;
        const CullMode cullMode = d.cull;
        const float* const uv = uvs;
        for (uint32_t k = r.firstRun; k < r.endRun; ++k) {
            const uint32_t runEnd = chunkRuns[k].end;
            for (uint32_t tri = chunkRuns[k].begin; tri < runEnd; ++tri) {
                const uint32_t i0 = idx[3 * size_t(tri)], i1 = idx[3 * size_t(tri) + 1], i2 = idx[3 * size_t(tri) + 2];
                if (i0 >= nv || i1 >= nv || i2 >= nv) {
                    ++rejected;
                    continue;
                }
                const uint32_t prim = prim0 + (triangleIds ? triangleIds[tri] : tri);
                if constexpr (decltype(normalsTag)::value) {
                    if (setUp(texturedTag, vb[i0], vb[i1], vb[i2], i0, i1, i2, cullMode, uv, prim)) continue;
                    clip(clipVertex(i0), clipVertex(i1), clipVertex(i2), prim);
                } else {
                    // Flat shading: the face normal, CCW front, in view space.
                    const glm::vec3 p0(d.positions[3 * i0], d.positions[3 * i0 + 1], d.positions[3 * i0 + 2]);
                    const glm::vec3 p1(d.positions[3 * i1], d.positions[3 * i1 + 1], d.positions[3 * i1 + 2]);
                    const glm::vec3 p2(d.positions[3 * i2], d.positions[3 * i2 + 1], d.positions[3 * i2 + 2]);
                    const glm::vec3 n = info.viewNormalFromObject * glm::cross(p1 - p0, p2 - p0);
                    PostVertex v0 = vb[i0], v1 = vb[i1], v2 = vb[i2];
                    for (PostVertex* v : {&v0, &v1, &v2}) detail::setFlatNormal(v, n);
                    if (setUp(texturedTag, v0, v1, v2, i0, i1, i2, cullMode, uv, prim)) continue;
                    detail::ClipVertex c[3] = {clipVertex(i0), clipVertex(i1), clipVertex(i2)};
                    for (detail::ClipVertex& v : c) v.normal = n;
                    clip(c[0], c[1], c[2], prim);
                }
            }
        }
    };
    using Yes = std::true_type;
    using No = std::false_type;
    if (d.normals) {
        if (shading) cullLoop(Yes(), Yes());
        else cullLoop(Yes(), No());
    } else {
        if (shading) cullLoop(No(), Yes());
        else cullLoop(No(), No());
    }
    chunk.rejected = rejected;
    flush();

    chunk.tris = sink.data();
    chunk.numTris = sink.count;

    detail::binTriangles(chunk.tris, chunk.binCodes.data(), chunk.numTris, tilesX, tilesY, chunk.binScratch, &chunk.bins);
}

void Rasterizer::Impl::rasterTile(uint32_t tile) {
    const int tileX = int(tile % uint32_t(tilesX)) * kTile, tileY = int(tile / uint32_t(tilesX)) * kTile;
    constexpr size_t kPixels = size_t(kTile) * kTile;
    const uint32_t slot = tileScratch.acquire();
    const detail::TileBuffer buf = tileScratch.buffer(slot);
    std::fill(buf.invW, buf.invW + kPixels, 0.0f);
    // Visibility first, then shading of the winners only, so overdrawn fragments
    // cost a depth test, not a normal encode (fill rate 1.9x on layered scenes).
    // Triangles under 64 pixels are shaded at raster time; tiles with only those
    // skip the winner tracking and the shading pass altogether.
    const TileRange* ranges = tileRanges.data() + tileRangeStart[tile];
    const uint32_t numRanges = tileRangeStart[tile + 1] - tileRangeStart[tile];
    bool anyDeferred = false;
    for (uint32_t r = 0; r < numRanges && !anyDeferred; ++r)
        anyDeferred = std::any_of(ranges[r].runs, ranges[r].runs + ranges[r].numRuns,
                                  [](const detail::BinRun& run) { return (run.first & detail::kDeferredShading) != 0; });
    // Cleared also because it brings the lines into cache before the masked stores.
    if (anyDeferred) std::fill(buf.winner, buf.winner + kPixels, ~0u);
    uint32_t seq = 0;
    for (uint32_t r = 0; r < numRanges; ++r) {
        if (r + 1 < numRanges) {
            // The kernel prefetches ahead within its range; the next range's first
            // triangles would otherwise start cold.
            const TileRange& next = ranges[r + 1];
            const SetupTri* first = next.tris + (next.runs[0].first & detail::kBinIndexMask);
            for (uint32_t i = 0; i < std::min<uint32_t>(next.runs[0].count, 4); ++i) {
                __builtin_prefetch(first + i);
                __builtin_prefetch(reinterpret_cast<const char*>(first + i) + 64);
            }
        }
        seq += kernels.rasterTris(ranges[r].tris, ranges[r].texs, ranges[r].runs, ranges[r].numRuns, seq, anyDeferred, tileX, tileY, buf);
    }
    if (anyDeferred) {
        seq = 0;
        for (uint32_t r = 0; r < numRanges; ++r)
            seq += kernels.shadeTris(ranges[r].tris, ranges[r].texs, ranges[r].runs, ranges[r].numRuns, seq, tileX, tileY, buf);
    }
    const int w = std::min(kTile, target.width - tileX), h = std::min(kTile, target.height - tileY);
    const size_t origin = size_t(tileY) * size_t(target.stride) + size_t(tileX);
    kernels.resolveTile(buf, depthKey, w, h, target.depth + origin, target.primId + origin, target.normal + origin,
                        target.albedo + origin, size_t(target.stride));
    if (target.emissive) detail::copyTilePlane(buf.emissive, w, h, target.emissive + origin, size_t(target.stride));
    if (target.metallicRoughness) detail::copyTilePlane(buf.metallicRoughness, w, h, target.metallicRoughness + origin, size_t(target.stride));
    tileScratch.release(slot);
}

Status Rasterizer::render(const RasterFrame& frame, const GBufferView& target, Scheduler& scheduler,
                          RasterStats* statsOut) {
    return detail::guardStatus("Rasterizer::render", LogSink{},
                               [&] { return Impl::render(*mImpl, frame, target, scheduler, statsOut); });
}

namespace {

Status validateFrame(const RasterFrame& frame, const GBufferView& target) {
    if (target.width < 1 || target.height < 1 || target.width > kMaxImageSize || target.height > kMaxImageSize)
        return Status::error(StatusCode::kInvalidArgument,
                             "G-buffer size " + std::to_string(target.width) + "x" + std::to_string(target.height) +
                                 " is outside 1x1 .. 16384x16384");
    if (target.stride < target.width || !target.depth || !target.normal || !target.albedo || !target.primId)
        return Status::error(StatusCode::kInvalidArgument, "G-buffer view has a null plane or stride < width");
    if (frame.numDraws > 0 && !frame.draws)
        return Status::error(StatusCode::kInvalidArgument, "frame.draws is null with numDraws > 0");
    const glm::mat4& P = frame.projection;
    if (!detail::isFinite(frame.view) || !detail::isFinite(P))
        return Status::error(StatusCode::kInvalidArgument, "view or projection matrix is not finite");
    const bool perspective = P[2][3] == -1.0f && P[3][3] == 0.0f;
    const bool orthographic = P[2][3] == 0.0f && P[3][3] == 1.0f && P[2][2] < 0.0f;
    if (P[0][3] != 0.0f || P[1][3] != 0.0f || !(perspective || orthographic))
        return Status::error(StatusCode::kUnsupported,
                             "projection must be perspective with w_clip = -z_view, or orthographic with w_clip = 1 looking down -z");
    return Status::success();
}

}  // namespace

Status Rasterizer::Impl::render(Impl& m, const RasterFrame& frame, const GBufferView& target, Scheduler& scheduler,
                                RasterStats* statsOut) {
    if (Status s = validateFrame(frame, target); !s.ok()) return s;
    RasterStats stats;
    m.frame = &frame;
    m.target = target;
    m.viewport = detail::makeViewport(target.width, target.height, target.coverage != nullptr);
    m.viewport.orthographic = frame.projection[3][3] == 1.0f;
    m.depthKey = m.viewport.orthographic ? detail::DepthKey{true, 2.0f / frame.projection[2][2], (frame.projection[3][2] - 3.0f) / frame.projection[2][2]}
                                         : detail::DepthKey{};
    m.tilesX = (target.width + kTile - 1) / kTile;
    m.tilesY = (target.height + kTile - 1) / kTile;

    const DrawTotals totals = m.prepareDraws(stats);
    auto t0 = std::chrono::steady_clock::now();
    const uint64_t survivingTriangles = m.cullClustersStage(totals.clusters, scheduler, stats);
    m.transformStage(totals, scheduler);
    stats.vertexMs = detail::msSince(t0);
    t0 = std::chrono::steady_clock::now();
    m.setupStage(survivingTriangles, scheduler);
    stats.setupMs = detail::msSince(t0);
    t0 = std::chrono::steady_clock::now();
    m.buildTileRanges(stats);
    m.rasterStage(scheduler);
    stats.rasterMs = detail::msSince(t0);
    if (target.coverage) {
        t0 = std::chrono::steady_clock::now();
        stats.edgePixels = m.coverageStage(scheduler);
        stats.coverageMs = detail::msSince(t0);
    }

    m.frame = nullptr;
    if (statsOut) *statsOut = stats;
    return Status::success();
}

// Per draw (serial): validity, shading constants, transforms, and the cluster
// tasks of the clustered ones.
Rasterizer::Impl::DrawTotals Rasterizer::Impl::prepareDraws(RasterStats& stats) {
    const glm::mat4& P = frame->projection;
    draws.resize(frame->numDraws);
    vertexTasks.clear();
    clusterTasks.clear();
    DrawTotals totals;
    uint32_t numPrims = 0;
    for (uint32_t i = 0; i < frame->numDraws; ++i) {
        const DrawCall& d = frame->draws[i];
        DrawInfo& info = draws[i];
        info.valid = d.positions && d.indices && d.numIndices % 3 == 0 && detail::isFinite(d.world) && (!d.triangleIds || d.idCount > 0);
        info.firstVertex = totals.vertices;
        info.firstPrim = numPrims;
        numPrims += d.idCount ? d.idCount : d.numIndices / 3;  // primitive ids stay stable even for rejected draws
        if (!info.valid) {
            ++stats.rejectedDraws;
            continue;
        }
        auto usable = [](const TextureView* t) { return t && t->texels && t->numLevels > 0 && t->numLevels <= TextureView::kMaxLevels; };
        info.textured = usable(d.baseColorTexture) && d.texcoords;
        info.coloured = d.colors != nullptr;
        info.normalMapped = usable(d.normalTexture) && d.normalTexcoords && d.tangents && std::isfinite(d.normalScale);
        info.shading.normalTexture = info.normalMapped ? d.normalTexture : nullptr;
        info.shading.normalScale = d.normalScale;
        info.occluded = usable(d.occlusionTexture) && d.occlusionTexcoords && std::isfinite(d.occlusionStrength);
        info.shading.occlusionTexture = info.occluded ? d.occlusionTexture : nullptr;
        info.shading.occlusionStrength = d.occlusionStrength;
        // Drawn only into a G-buffer with the planes their texels go to.
        info.emissive = target.emissive && usable(d.emissiveTexture) && d.emissiveTexcoords;
        info.shading.emissiveTexture = info.emissive ? d.emissiveTexture : nullptr;
        info.metallicRoughness = target.metallicRoughness && usable(d.metallicRoughnessTexture) && d.metallicRoughnessTexcoords;
        info.shading.metallicRoughnessTexture = info.metallicRoughness ? d.metallicRoughnessTexture : nullptr;
        if (info.shaded()) {
            info.shading.texture = info.textured ? d.baseColorTexture : nullptr;
            info.shading.vertexColors = info.coloured;
            info.shading.affine = viewport.orthographic;
            // The albedo factor is sRGB-encoded; the texture multiplies in linear space.
            for (int c = 0; c < 3; ++c) info.shading.factor[c] = srgbToLinear(float((d.albedo >> (8 * c)) & 0xFF) / 255.0f);
            info.shading.factor[3] = float(d.albedo >> 24) / 255.0f;
        }
        totals.anyTextured = totals.anyTextured || info.textured;
        info.shading.alphaCutoff = d.alphaCutoff;
        info.shading.alphaToAlbedo = d.alphaToAlbedo;
        if (!info.textured && !info.coloured && d.alphaCutoff >= 0.0f && float(d.albedo >> 24) / 255.0f < d.alphaCutoff) {
            info.valid = false;  // alpha-masked away entirely
            continue;
        }
        const glm::mat4 viewFromObject = frame->view * d.world;
        info.clipFromObject = P * viewFromObject;
        info.viewNormalFromObject = glm::transpose(glm::inverse(glm::mat3(viewFromObject)));
        info.viewFromObject3 = glm::mat3(viewFromObject);
        // Checked by the cull tasks (ClusterTaskOut), in parallel.
        info.clustered = d.clusters && d.numClusters > 0 && d.numIndices >= 3;
        if (info.clustered) {
            info.firstCluster = totals.clusters;
            info.firstTask = uint32_t(clusterTasks.size());
            for (uint32_t c = 0; c < d.numClusters; c += kClustersPerTask)
                clusterTasks.push_back({i, c, std::min(d.numClusters, c + kClustersPerTask)});
            info.endTask = uint32_t(clusterTasks.size());
            totals.clusters += d.numClusters;
        }
        totals.vertices += d.numVertices;
        stats.trianglesIn += d.numIndices / 3;
    }
    return totals;
}

// Cluster culling, then per draw the runs of triangles of its surviving
// clusters and the merged vertex ranges they use (only those are transformed).
// Returns the triangles left to set up.
uint64_t Rasterizer::Impl::cullClustersStage(uint32_t numClusters, Scheduler& scheduler, RasterStats& stats) {
    if (clusterCulled.size() < numClusters) clusterCulled.resize(numClusters);
    if (clusterOut.size() < clusterTasks.size()) clusterOut.resize(clusterTasks.size());
    // The cull and set-up tasks grow their output vectors: they may throw.
    detail::parallelForRethrow(scheduler, uint32_t(clusterTasks.size()), [this](uint32_t i) { cullClusters(i); });
    drawRanges.clear();
    uint64_t survivingTris = 0;
    for (uint32_t i = 0; i < frame->numDraws; ++i) {
        const DrawInfo& info = draws[i];
        const DrawCall& d = frame->draws[i];
        if (!info.valid) continue;
        auto addVertices = [&](uint32_t begin, uint32_t end) {
            for (uint32_t v = begin; v < end; v += kVerticesPerTask) vertexTasks.push_back({i, v, std::min(end, v + kVerticesPerTask)});
            stats.verticesIn += end - begin;
        };
        bool clustered = info.clustered;
        if (clustered) {
            uint32_t next = 0;
            for (uint32_t k = info.firstTask; k < info.endTask; ++k) {
                const ClusterTaskOut& out = clusterOut[k];
                clustered = clustered && out.valid && out.firstTriangle == next;
                next = out.endTriangle;
            }
            clustered = clustered && next == d.numIndices / 3;
        }
        if (!clustered) {
            addVertices(0, d.numVertices);
            drawRanges.push_back({i, 0, d.numIndices / 3});
            survivingTris += d.numIndices / 3;
            continue;
        }
        stats.clustersIn += d.numClusters;
        // The draw's tasks in order: runs and vertex ranges that meet across a
        // task boundary merge as within a task.
        const size_t firstRange = drawRanges.size();
        vertexRanges.clear();
        for (uint32_t k = info.firstTask; k < info.endTask; ++k) {
            const ClusterTaskOut& out = clusterOut[k];
            stats.clustersCulled += out.clustersCulled;
            stats.trianglesInCulledClusters += out.trianglesCulled;
            survivingTris += out.trianglesKept;
            for (const TriangleRun& run : out.runs) {
                if (drawRanges.size() > firstRange && drawRanges.back().end == run.begin) {
                    drawRanges.back().end = run.end;
                } else {
                    drawRanges.push_back({i, run.begin, run.end});
                }
            }
            for (const TriangleRun& v : out.vertexRanges) mergeVertexRange(&vertexRanges, v);
        }
        for (const TriangleRun& v : vertexRanges) addVertices(v.begin, v.end);
    }
    return survivingTris;
}

// A stage of its own: set-up chunks' vertex ranges overlap, so transforming
// per chunk would repeat work.
void Rasterizer::Impl::transformStage(const DrawTotals& totals, Scheduler& scheduler) {
    if (vertices.size() < totals.vertices) vertices.resize(totals.vertices);
    if (totals.anyTextured && vertexUv.size() < 2 * size_t(totals.vertices)) vertexUv.resize(2 * size_t(totals.vertices));
    scheduler.parallelFor(uint32_t(vertexTasks.size()), [](void* ctx, uint32_t i) { static_cast<Impl*>(ctx)->transformVertices(i); },
                          this);
}

// Set-up chunks (see kChunksPerWorker) of up to perChunk triangles of one
// draw, from one or more runs (clusters culled between them), in submission
// order; the chunking does not change any result.
void Rasterizer::Impl::setupStage(uint64_t survivingTris, Scheduler& scheduler) {
    const uint64_t workers = std::max<uint32_t>(1, scheduler.concurrency());
    const uint32_t perChunk = uint32_t(std::max<uint64_t>({kMinTrianglesPerChunk, survivingTris / (kChunksPerWorker * workers),
                                                           (survivingTris + kMaxChunks - 1) / kMaxChunks}));
    triangleTasks.clear();
    chunkRuns.clear();
    uint32_t arenaSize = 0, chunkTris = 0;
    for (const DrawSpan& run : drawRanges) {
        for (uint32_t b = run.begin; b < run.end;) {
            if (triangleTasks.empty() || triangleTasks.back().draw != run.draw || chunkTris == perChunk) {
                const uint32_t firstRun = uint32_t(chunkRuns.size());
                triangleTasks.push_back({run.draw, firstRun, firstRun, arenaSize});
                chunkTris = 0;
            }
            const uint32_t e = std::min(run.end, b + (perChunk - chunkTris));
            chunkRuns.push_back({b, e});
            ++triangleTasks.back().endRun;
            chunkTris += e - b;
            arenaSize += e - b;
            b = e;
        }
    }
    if (triArena.size() < arenaSize) triArena.resize(arenaSize);  // no zeroing: SetupTri() is empty
    if (chunks.size() < triangleTasks.size()) chunks.resize(triangleTasks.size());
    detail::parallelForRethrow(scheduler, uint32_t(triangleTasks.size()), [this](uint32_t i) { setupChunk(i); });
}

// Each tile's non-empty chunk ranges, in chunk (submission) order, built from
// each chunk's used tiles, so that no tile task walks every chunk's bins.
void Rasterizer::Impl::buildTileRanges(RasterStats& stats) {
    const uint32_t numTiles = uint32_t(tilesX * tilesY);
    tileRangeStart.assign(numTiles + 1, 0);
    for (uint32_t c = 0; c < triangleTasks.size(); ++c) {
        const Chunk& chunk = chunks[c];
        stats.trianglesSetUp += chunk.numTris;
        stats.binEntries += chunk.bins.entries;
        stats.rejectedTriangles += chunk.rejected;
        for (const uint32_t t : chunk.bins.usedTiles) ++tileRangeStart[t + 1];
    }
    for (uint32_t t = 0; t < numTiles; ++t) tileRangeStart[t + 1] += tileRangeStart[t];
    tileRanges.resize(tileRangeStart[numTiles]);
    for (uint32_t c = 0; c < triangleTasks.size(); ++c) {  // the start offsets serve as cursors, restored below
        const Chunk& chunk = chunks[c];
        const uint32_t* start = chunk.bins.tileStart.data();
        for (const uint32_t t : chunk.bins.usedTiles)
            tileRanges[tileRangeStart[t]++] = {chunk.tris, chunk.texs.data(), chunk.bins.bins.data() + start[t], start[t + 1] - start[t]};
    }
    for (uint32_t t = numTiles; t > 0; --t) tileRangeStart[t] = tileRangeStart[t - 1];
    tileRangeStart[0] = 0;
}

// Raster + resolve, tiles in row-major order (results do not depend on the
// order). The scheduler hands each worker contiguous runs of tiles, so
// consecutive tiles of a worker copy out neighbouring pieces of the same
// G-buffer rows.
void Rasterizer::Impl::rasterStage(Scheduler& scheduler) {
    tileScratch.reset(std::max<uint32_t>(1, scheduler.concurrency()), target.emissive || target.metallicRoughness);
    scheduler.parallelFor(uint32_t(tilesX * tilesY), [](void* ctx, uint32_t i) { static_cast<Impl*>(ctx)->rasterTile(i); }, this);
}

// Edge coverage per tile, once every tile is resolved (an edge pixel's
// neighbours may lie in other tiles), with the tile's triangle ranges.
uint64_t Rasterizer::Impl::coverageStage(Scheduler& scheduler) {
    coverageFirstPrim.resize(frame->numDraws);
    for (uint32_t i = 0; i < frame->numDraws; ++i) coverageFirstPrim[i] = draws[i].firstPrim;
    const uint32_t numTiles = uint32_t(tilesX * tilesY);
    coverageEdges.assign(numTiles, 0);
    tileScratch.reset(std::max<uint32_t>(1, scheduler.concurrency()));
    scheduler.parallelFor(numTiles, [](void* ctx, uint32_t i) { static_cast<Impl*>(ctx)->coverageTile(i); }, this);
    uint64_t total = 0;
    for (const uint64_t e : coverageEdges) total += e;
    return total;
}

void Rasterizer::Impl::coverageTile(uint32_t tile) {
    const detail::CoverageFrame f{coverageFirstPrim.data(), frame->numDraws, target, edgePixels, samplePixel, matchSamples, viewport.orthographic};
    const uint32_t slot = tileScratch.acquire();
    coverageEdges[tile] = detail::coverageTile(f, int(tile % uint32_t(tilesX)) * kTile, int(tile / uint32_t(tilesX)) * kTile,
                                               tileRanges.data() + tileRangeStart[tile], tileRangeStart[tile + 1] - tileRangeStart[tile],
                                               tileScratch.buffer(slot));
    tileScratch.release(slot);
}

}  // namespace obscura
