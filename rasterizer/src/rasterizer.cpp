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

#include "clusters.h"
#include "core/api_guard.h"
#include "core/matrix_checks.h"
#include "core/timing.h"
#include "obscura/color.h"
#include "setup.h"
#include "setup_kernel.h"
#include "tile_kernel.h"
#include "vertex_kernel.h"

namespace obscura {
namespace {

using detail::PostVertex;
using detail::kTile;
using detail::SetupTri;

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
    detail::DrawShading shading{};
    uint32_t firstVertex = 0;   // into the post-transform vertex array
    uint32_t firstPrim = 0;     // global triangle index of the draw's first triangle
    glm::mat4 clipFromObject{1.0f};
    glm::mat3 viewNormalFromObject{1.0f};
    bool clustered = false;     // it has clusters, culled by Impl::clusterTasks[firstTask, endTask)
    uint32_t firstCluster = 0;  // into Impl::clusterCulled
    uint32_t firstTask = 0, endTask = 0;
};

struct Range {
    uint32_t draw, begin, end;
    uint32_t arena;  // triangle tasks: first slot of the chunk's slice of the set-up arena
    // Triangle tasks: the chunk's runs of triangles, Impl::chunkRuns[begin, end)
    // (begin and end above then count runs, not triangles).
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
// unclustered (tests/cluster_test.cpp, InvalidClustersAreIgnored).
struct ClusterTaskOut {
    std::vector<TriangleRun> runs;
    std::vector<TriangleRun> vertexRanges;
    uint64_t clustersCulled = 0, trianglesCulled = 0, trianglesKept = 0;
    uint32_t firstTriangle = 0, endTriangle = 0;
    bool valid = false;
};

// One chunk's triangles in one tile: the tile's list is its ranges in chunk
// order, so the tile task reads neither the chunks nor their empty bins.
struct TileRange {
    const SetupTri* tris;
    const detail::SetupTex* texs;
    const detail::BinRun* runs;
    uint32_t numRuns;
};

struct TiledRun {
    uint32_t tile;
    detail::BinRun run;
};

struct Chunk {
    const SetupTri* tris = nullptr;  // numTris set-up triangles, in the arena or in overflow
    uint32_t numTris = 0;
    std::vector<SetupTri> overflow;  // only when clipping emits more triangles than came in
    std::vector<detail::SetupTex> texs;
    std::vector<uint32_t> tileStart;  // numTiles + 1 offsets into bins
    std::vector<detail::BinRun> bins; // runs of local triangle indices, grouped by tile, in submission order
    std::vector<uint32_t> tileExpect; // binning scratch: per tile, the entry that would extend its last run
    std::vector<uint32_t> tileLastRun;// binning scratch: per tile, its last run in `runs`
    std::vector<TiledRun> runs;       // binning scratch: the runs in the order they start
    std::vector<uint32_t> binCodes;   // per triangle, from set-up: its single tile and shading bit (detail::binCode)
    std::vector<uint32_t> usedTiles;  // the tiles with bin entries, ascending
    uint64_t entries = 0;             // triangle-tile pairs
    uint32_t rejected = 0;
};

}  // namespace

struct Rasterizer::Impl {
    detail::TileKernels kernels{};
    detail::TransformVerticesFn transform = nullptr;
    detail::SetupTrianglesFn setupTriangles = nullptr;
    detail::CullClustersFn cullClusterKernel = nullptr;

    // Per-frame inputs, valid during render().
    const RasterFrame* frame = nullptr;
    GBufferView target;
    detail::ViewportParams viewport{};
    int tilesX = 0, tilesY = 0;

    // Scratch, grown to the largest frame seen and reused.
    std::vector<DrawInfo> draws;
    std::vector<Range> clusterTasks;     // draw, clusters [begin, end)
    std::vector<uint8_t> clusterCulled;  // per cluster of the clustered draws
    std::vector<ClusterTaskOut> clusterOut;  // per cluster task (capacities kept across frames)
    std::vector<TriangleRun> vertexRanges;   // one draw's merged vertex ranges (serial step)
    std::vector<Range> drawRanges;       // per valid draw, its runs of triangles to set up
    std::vector<TriangleRun> chunkRuns;  // the set-up chunks' runs, chunk by chunk
    std::vector<Range> vertexTasks;
    std::vector<Range> triangleTasks;
    std::vector<PostVertex, detail::LargeAllocator<PostVertex>> vertices;
    std::vector<float, detail::LargeAllocator<float>> vertexUv;  // texcoords / w, 2 per vertex (textured draws only)
    std::vector<SetupTri, detail::LargeAllocator<SetupTri>> triArena;  // one slot per input triangle
    std::vector<Chunk> chunks;
    std::vector<uint32_t> tileRangeStart;  // numTiles + 1 offsets into tileRanges
    std::vector<TileRange> tileRanges;
    // Tile scratch: one 448 KB buffer (invW, winner, primId, normal xyz, albedo planes)
    // per concurrently running tile task, taken from a free mask and given back,
    // so it stays in the worker's cache instead of streaming a frame-sized
    // scratch through memory. Which buffer a tile gets never changes its pixels.
    hwy::AlignedFreeUniquePtr<uint32_t[]> scratch;
    uint32_t numScratch = 0;
    std::atomic<uint64_t> freeScratch{0};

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
}

Rasterizer::~Rasterizer() = default;

void Rasterizer::Impl::cullClusters(uint32_t task) {
    const Range& r = clusterTasks[task];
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
    const Range& r = vertexTasks[task];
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

void Rasterizer::Impl::setupChunk(uint32_t chunkIndex) {
    const Range& r = triangleTasks[chunkIndex];
    const DrawCall& d = frame->draws[r.draw];
    const DrawInfo& info = draws[r.draw];
    Chunk& chunk = chunks[chunkIndex];
    chunk.texs.clear();
    chunk.rejected = 0;
    chunk.binCodes.clear();
    uint32_t chunkTris = 0;
    for (uint32_t k = r.begin; k < r.end; ++k) chunkTris += chunkRuns[k].end - chunkRuns[k].begin;
    detail::SetupSink sink{triArena.data() + r.arena, chunkTris, &chunk.overflow, &chunk.texs, &chunk.binCodes};
    const PostVertex* base = vertices.data() + info.firstVertex;
    const detail::DrawShading* shading = info.textured ? &info.shading : nullptr;
    // The clip-space vertex, recomputed for the few triangles that need clipping
    // with the operations of the vertex kernel (glm's products).
    auto clipVertex = [&](uint32_t i) {
        detail::ClipVertex c;
        c.pos = info.clipFromObject * glm::vec4(d.positions[3 * i], d.positions[3 * i + 1], d.positions[3 * i + 2], 1.0f);
        c.normal = d.normals ? info.viewNormalFromObject * glm::vec3(d.normals[3 * i], d.normals[3 * i + 1], d.normals[3 * i + 2])
                             : glm::vec3(0.0f);
        c.uv = info.textured ? glm::vec2(d.texcoords[2 * i], d.texcoords[2 * i + 1]) : glm::vec2(0.0f);
        return c;
    };
    // Triangles that need no clipping are staged and set up a vector at a time
    // (setup_kernel.h); clipped ones go through emitFacing, after the staged
    // ones so that the order stays the submission order. The culls stay
    // scalar and branchy: their branches predict well, and an 8-lane 64-bit
    // gather saves no loads over scalar ones.
    detail::SetupBatch batch;
    auto flush = [&] {
        if (batch.count) setupTriangles(batch, d.albedo, shading, viewport, sink);
    };
    const float* uvs = info.textured ? vertexUv.data() + 2 * size_t(info.firstVertex) : nullptr;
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
        if (v0.needsClip | v1.needsClip | v2.needsClip) return false;
        auto emit = [&](const auto& a, const auto& b, const auto& c, bool back, int64_t area) {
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
        detail::setupClippedTriangle(c0, c1, c2, d.cull, primId, d.albedo, shading, viewport, sink);
    };
    auto cullLoop = [&](auto normalsTag, auto texturedTag) {
        const uint32_t* const idx = d.indices;
        const uint32_t nv = d.numVertices, prim0 = info.firstPrim;
        const PostVertex* const vb = base;
        const CullMode cullMode = d.cull;
        const float* const uv = uvs;
        for (uint32_t k = r.begin; k < r.end; ++k) {
            const uint32_t runEnd = chunkRuns[k].end;
            for (uint32_t tri = chunkRuns[k].begin; tri < runEnd; ++tri) {
                const uint32_t i0 = idx[3 * size_t(tri)], i1 = idx[3 * size_t(tri) + 1], i2 = idx[3 * size_t(tri) + 2];
                if (i0 >= nv || i1 >= nv || i2 >= nv) {
                    ++rejected;
                    continue;
                }
                const uint32_t prim = prim0 + tri;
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

    // Binning: counting sort by tile keeps each tile's list in submission order.
    const uint32_t numTiles = uint32_t(tilesX * tilesY);
    chunk.tileStart.assign(numTiles + 1, 0);
    auto forEachTile = [&](const SetupTri& t, auto&& fn) {
        const int tx0 = t.minX / kTile, tx1 = t.maxX / kTile;
        const int ty0 = t.minY / kTile, ty1 = t.maxY / kTile;
        if (tx0 == tx1 && ty0 == ty1) {
            fn(uint32_t(ty0 * tilesX + tx0));
            return;
        }
        for (int ty = ty0; ty <= ty1; ++ty) {
            for (int tx = tx0; tx <= tx1; ++tx) {
                // Reject tiles the bounding box overlaps but the triangle misses.
                bool outside = false;
                for (int e = 0; e < 3 && !outside; ++e) {
                    const int64_t A = t.edgeA[e], B = t.edgeB[e];
                    const int64_t hi = t.edgeQ[e] + A * (A > 0 ? tx * kTile + kTile - 1 : tx * kTile) +
                                       B * (B > 0 ? ty * kTile + kTile - 1 : ty * kTile);
                    outside = hi < 0;
                }
                if (!outside) fn(uint32_t(ty * tilesX + tx));
            }
        }
    };
    // One pass over the triangles builds the runs (detail::BinRun) in the order
    // they start: a triangle extends its tile's last run when it is the next
    // triangle after it, with the same shading bit, which per tile is the test
    // entry == expect[tile]. A counting sort of the runs by tile (far fewer
    // than the triangles) then keeps every tile's list in submission order.
    // Most triangles touch one tile: set-up gave its tile with the shading bit
    // (binCode), so the pass does not read such a triangle, nor one whose box
    // touches 2 x 2 tiles or fewer (kMultiTile: walk the box, in the first
    // cache line of its record).
    // Consecutive triangles mostly share a tile, so the current run stays in
    // registers: a counter in memory made every triangle wait on the previous
    // one's store.
    const uint32_t* codes = chunk.binCodes.data();
    uint32_t* tileStart = chunk.tileStart.data();  // run counts at [tile + 1] first
    constexpr uint32_t kNone = ~0u;
    chunk.tileExpect.assign(numTiles, kNone);
    chunk.tileLastRun.resize(numTiles);
    uint32_t* expect = chunk.tileExpect.data();
    uint32_t* lastRun = chunk.tileLastRun.data();  // read only where expect[tile] != kNone
    std::vector<TiledRun>& runs = chunk.runs;
    runs.clear();
    uint32_t runTile = kNone, runExpect = kNone, runIndex = 0, runCount = 0;
    auto endRun = [&] {
        if (runTile == kNone) return;
        runs[runIndex].run.count = runCount;
        expect[runTile] = runExpect;
    };
    // Appends `entry` to the tile's last run or starts one; returns the run.
    auto addToTile = [&](uint32_t tile, uint32_t entry) {
        if (entry == expect[tile]) {
            ++runs[lastRun[tile]].run.count;
        } else {
            lastRun[tile] = uint32_t(runs.size());
            runs.push_back({tile, {entry, 1}});
            ++tileStart[tile + 1];
        }
        expect[tile] = entry + 1;
        return lastRun[tile];
    };
    uint32_t multiTris = 0;
    uint64_t multiEntries = 0;
    for (uint32_t local = 0; local < chunk.numTris; ++local) {
        const uint32_t code = codes[local];
        const uint32_t tile = code & detail::kBinIndexMask, entry = local | (code & detail::kDeferredShading);
        if (tile <= detail::kBinTileMask) {
            if (tile == runTile && entry == runExpect) {
                ++runCount;
            } else {
                endRun();
                runIndex = addToTile(tile, entry);
                runCount = runs[runIndex].run.count;
                runTile = tile;
            }
            runExpect = entry + 1;
            continue;
        }
        endRun();
        runTile = kNone;
        if (tile != detail::kMultiTile) {  // two or four tiles, each given the triangle
            const uint32_t first = tile & detail::kBinTileMask, right = (tile & detail::kSpansRight) ? 1u : 0u;
            const uint32_t down = (tile & detail::kSpansDown) ? 1u : 0u;
            for (uint32_t dy = 0; dy <= down; ++dy)
                for (uint32_t dx = 0; dx <= right; ++dx) addToTile(first + dy * uint32_t(tilesX) + dx, entry);
            multiEntries += (1 + right) * (1 + down);
            ++multiTris;
            continue;
        }
        forEachTile(chunk.tris[local], [&](uint32_t covered) {
            addToTile(covered, entry);
            ++multiEntries;
        });
        ++multiTris;
    }
    endRun();
    chunk.entries = (chunk.numTris - multiTris) + multiEntries;
    // The non-empty tiles, listed here in parallel: the serial tile-range build
    // then visits a chunk's few tiles, not all of them, nor its runs.
    chunk.usedTiles.resize(numTiles);
    uint32_t* used = chunk.usedTiles.data();
    uint32_t numUsed = 0;
    for (uint32_t i = 0; i < numTiles; ++i) {
        used[numUsed] = i;
        numUsed += tileStart[i + 1] != 0 ? 1u : 0u;
        tileStart[i + 1] += tileStart[i];
    }
    chunk.usedTiles.resize(numUsed);
    chunk.bins.resize(tileStart[numTiles]);
    // The start offsets serve as cursors, restored below.
    for (const TiledRun& tiled : runs) chunk.bins[tileStart[tiled.tile]++] = tiled.run;
    for (uint32_t i = numTiles; i > 0; --i) chunk.tileStart[i] = chunk.tileStart[i - 1];
    chunk.tileStart[0] = 0;
}

void Rasterizer::Impl::rasterTile(uint32_t tile) {
    const int tileX = int(tile % uint32_t(tilesX)) * kTile, tileY = int(tile / uint32_t(tilesX)) * kTile;
    constexpr size_t kPixels = size_t(kTile) * kTile;
    uint32_t slot = 0;
    for (;;) {  // at most concurrency() tasks run at once, so a slot is free (spin only if a scheduler lies)
        uint64_t mask = freeScratch.load(std::memory_order_acquire);
        if (mask == 0) continue;
        slot = uint32_t(std::countr_zero(mask));
        if (freeScratch.compare_exchange_weak(mask, mask & ~(uint64_t(1) << slot), std::memory_order_acq_rel)) break;
    }
    uint32_t* base = scratch.get() + size_t(slot) * kPixels * detail::kTilePlanes;
    auto plane = [&](size_t i) { return base + i * kPixels; };
    auto floatPlane = [&](size_t i) { return reinterpret_cast<float*>(plane(i)); };
    const detail::TileBuffer buf{floatPlane(0), plane(1), plane(2), floatPlane(3), floatPlane(4), floatPlane(5), plane(6)};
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
    kernels.resolveTile(buf, w, h, target.depth + origin, target.primId + origin, target.normal + origin,
                        target.albedo + origin, size_t(target.stride));
    freeScratch.fetch_or(uint64_t(1) << slot, std::memory_order_release);
}

Status Rasterizer::render(const RasterFrame& frame, const GBufferView& target, Scheduler& scheduler,
                          RasterStats* statsOut) {
    return detail::guardStatus("Rasterizer::render", LogSink{},
                               [&] { return Impl::render(*mImpl, frame, target, scheduler, statsOut); });
}

Status Rasterizer::Impl::render(Impl& m, const RasterFrame& frame, const GBufferView& target, Scheduler& scheduler,
                                RasterStats* statsOut) {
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
    if (P[2][3] != -1.0f || P[3][3] != 0.0f || P[0][3] != 0.0f || P[1][3] != 0.0f)
        return Status::error(StatusCode::kUnsupported, "projection must be perspective with w_clip = -z_view");

    RasterStats stats;
    m.frame = &frame;
    m.target = target;
    m.viewport = detail::makeViewport(target.width, target.height);
    m.tilesX = (target.width + kTile - 1) / kTile;
    m.tilesY = (target.height + kTile - 1) / kTile;
    const uint32_t numTiles = uint32_t(m.tilesX * m.tilesY);

    // Draw preparation (serial, per draw).
    m.draws.resize(frame.numDraws);
    m.vertexTasks.clear();
    m.clusterTasks.clear();
    uint32_t numVertices = 0, numPrims = 0, numClusters = 0;
    bool anyTextured = false;
    uint64_t totalTris = 0;
    for (uint32_t i = 0; i < frame.numDraws; ++i) {
        const DrawCall& d = frame.draws[i];
        DrawInfo& info = m.draws[i];
        info.valid = d.positions && d.indices && d.numIndices % 3 == 0 && detail::isFinite(d.world);
        info.firstVertex = numVertices;
        info.firstPrim = numPrims;
        numPrims += d.numIndices / 3;  // primitive ids stay stable even for rejected draws
        if (!info.valid) {
            ++stats.rejectedDraws;
            continue;
        }
        info.textured = d.baseColorTexture && d.texcoords && d.baseColorTexture->texels && d.baseColorTexture->numLevels > 0 &&
                        d.baseColorTexture->numLevels <= TextureView::kMaxLevels;
        if (info.textured) {
            info.shading.texture = d.baseColorTexture;
            for (int c = 0; c < 3; ++c) {
                // The albedo factor is sRGB-encoded; the texture multiplies in linear space.
                info.shading.factor[c] = srgbToLinear(float((d.albedo >> (8 * c)) & 0xFF) / 255.0f);
            }
            info.shading.factor[3] = float(d.albedo >> 24) / 255.0f;
        }
        anyTextured = anyTextured || info.textured;
        info.shading.alphaCutoff = d.alphaCutoff;
        if (!info.textured && d.alphaCutoff >= 0.0f && float(d.albedo >> 24) / 255.0f < d.alphaCutoff) {
            info.valid = false;  // alpha-masked away entirely
            continue;
        }
        const glm::mat4 viewFromObject = frame.view * d.world;
        info.clipFromObject = P * viewFromObject;
        info.viewNormalFromObject = glm::transpose(glm::inverse(glm::mat3(viewFromObject)));
        // Checked by the cull tasks (ClusterTaskOut), in parallel.
        info.clustered = d.clusters && d.numClusters > 0 && d.numIndices >= 3;
        if (info.clustered) {
            info.firstCluster = numClusters;
            info.firstTask = uint32_t(m.clusterTasks.size());
            for (uint32_t c = 0; c < d.numClusters; c += kClustersPerTask)
                m.clusterTasks.push_back({i, c, std::min(d.numClusters, c + kClustersPerTask), 0});
            info.endTask = uint32_t(m.clusterTasks.size());
            numClusters += d.numClusters;
        }
        numVertices += d.numVertices;
        totalTris += d.numIndices / 3;
    }
    stats.trianglesIn = totalTris;

    auto t0 = std::chrono::steady_clock::now();
    // Cluster culling, then per draw the runs of triangles of its surviving
    // clusters and the merged vertex ranges they use (only those are transformed).
    if (m.clusterCulled.size() < numClusters) m.clusterCulled.resize(numClusters);
    if (m.clusterOut.size() < m.clusterTasks.size()) m.clusterOut.resize(m.clusterTasks.size());
    scheduler.parallelFor(uint32_t(m.clusterTasks.size()),
                          [](void* ctx, uint32_t i) { static_cast<Impl*>(ctx)->cullClusters(i); }, &m);
    m.drawRanges.clear();
    uint64_t survivingTris = 0, transformed = 0;
    for (uint32_t i = 0; i < frame.numDraws; ++i) {
        const DrawInfo& info = m.draws[i];
        const DrawCall& d = frame.draws[i];
        if (!info.valid) continue;
        auto addVertices = [&](uint32_t begin, uint32_t end) {
            for (uint32_t v = begin; v < end; v += kVerticesPerTask)
                m.vertexTasks.push_back({i, v, std::min(end, v + kVerticesPerTask), 0});
            transformed += end - begin;
        };
        bool clustered = info.clustered;
        if (clustered) {
            uint32_t next = 0;
            for (uint32_t k = info.firstTask; k < info.endTask; ++k) {
                const ClusterTaskOut& out = m.clusterOut[k];
                clustered = clustered && out.valid && out.firstTriangle == next;
                next = out.endTriangle;
            }
            clustered = clustered && next == d.numIndices / 3;
        }
        if (!clustered) {
            addVertices(0, d.numVertices);
            m.drawRanges.push_back({i, 0, d.numIndices / 3, 0});
            survivingTris += d.numIndices / 3;
            continue;
        }
        stats.clustersIn += d.numClusters;
        // The draw's tasks in order: runs and vertex ranges that meet across a
        // task boundary merge as within a task.
        const size_t firstRange = m.drawRanges.size();
        m.vertexRanges.clear();
        for (uint32_t k = info.firstTask; k < info.endTask; ++k) {
            const ClusterTaskOut& out = m.clusterOut[k];
            stats.clustersCulled += out.clustersCulled;
            stats.trianglesInCulledClusters += out.trianglesCulled;
            survivingTris += out.trianglesKept;
            for (const TriangleRun& run : out.runs) {
                if (m.drawRanges.size() > firstRange && m.drawRanges.back().end == run.begin) {
                    m.drawRanges.back().end = run.end;
                } else {
                    m.drawRanges.push_back({i, run.begin, run.end, 0});
                }
            }
            for (const TriangleRun& v : out.vertexRanges) mergeVertexRange(&m.vertexRanges, v);
        }
        for (const TriangleRun& v : m.vertexRanges) addVertices(v.begin, v.end);
    }
    stats.verticesIn = transformed;

    if (m.vertices.size() < numVertices) m.vertices.resize(numVertices);
    if (anyTextured && m.vertexUv.size() < 2 * size_t(numVertices)) m.vertexUv.resize(2 * size_t(numVertices));
    // A stage of its own: set-up chunks' vertex ranges overlap, so
    // transforming per chunk would repeat work.
    scheduler.parallelFor(uint32_t(m.vertexTasks.size()),
                          [](void* ctx, uint32_t i) { static_cast<Impl*>(ctx)->transformVertices(i); }, &m);
    stats.vertexMs = detail::msSince(t0);

    // Set-up chunks (see kChunksPerWorker); the chunk does not change any result.
    t0 = std::chrono::steady_clock::now();
    const uint64_t workers = std::max<uint32_t>(1, scheduler.concurrency());
    const uint32_t perChunk = uint32_t(std::max<uint64_t>({kMinTrianglesPerChunk, survivingTris / (kChunksPerWorker * workers),
                                                           (survivingTris + kMaxChunks - 1) / kMaxChunks}));
    m.triangleTasks.clear();
    m.chunkRuns.clear();
    uint32_t arenaSize = 0;
    // Chunks of up to perChunk triangles of one draw, from one or more runs
    // (clusters culled between them), in submission order.
    uint32_t chunkTris = 0;
    for (const Range& run : m.drawRanges) {
        for (uint32_t b = run.begin; b < run.end;) {
            if (m.triangleTasks.empty() || m.triangleTasks.back().draw != run.draw || chunkTris == perChunk) {
                const uint32_t firstRun = uint32_t(m.chunkRuns.size());
                m.triangleTasks.push_back({run.draw, firstRun, firstRun, arenaSize});
                chunkTris = 0;
            }
            const uint32_t e = std::min(run.end, b + (perChunk - chunkTris));
            m.chunkRuns.push_back({b, e});
            ++m.triangleTasks.back().end;
            chunkTris += e - b;
            arenaSize += e - b;
            b = e;
        }
    }
    if (m.triArena.size() < arenaSize) m.triArena.resize(arenaSize);  // no zeroing: SetupTri() is empty
    if (m.chunks.size() < m.triangleTasks.size()) m.chunks.resize(m.triangleTasks.size());
    scheduler.parallelFor(uint32_t(m.triangleTasks.size()),
                          [](void* ctx, uint32_t i) { static_cast<Impl*>(ctx)->setupChunk(i); }, &m);
    stats.setupMs = detail::msSince(t0);

    // Raster + resolve, tiles in row-major order (results do not depend on the
    // order). The scheduler hands each worker contiguous runs of tiles, so
    // consecutive tiles of a worker copy out neighbouring pieces of the same
    // G-buffer rows.
    t0 = std::chrono::steady_clock::now();
    const uint32_t slots = std::min<uint32_t>(64, std::max<uint32_t>(1, scheduler.concurrency()));
    if (m.numScratch < slots) {
        const size_t n = size_t(slots) * kTile * kTile * detail::kTilePlanes;
        m.scratch = hwy::AllocateAligned<uint32_t>(n);
        // Attributes are not cleared per tile (the copy-out masks them by invW), but
        // the pages must be real: masked loads from never-written memory take
        // microcode assists on the zero page.
        std::fill(m.scratch.get(), m.scratch.get() + n, 0u);
        m.numScratch = slots;
    }
    m.freeScratch.store(slots == 64 ? ~uint64_t(0) : (uint64_t(1) << slots) - 1);
    // Each tile's non-empty chunk ranges, in chunk (submission) order, built
    // from each chunk's used tiles, so that no tile task walks every chunk's bins.
    m.tileRangeStart.assign(numTiles + 1, 0);
    for (uint32_t c = 0; c < m.triangleTasks.size(); ++c) {
        const Chunk& chunk = m.chunks[c];
        stats.trianglesSetUp += chunk.numTris;
        stats.binEntries += chunk.entries;
        stats.rejectedTriangles += chunk.rejected;
        for (const uint32_t t : chunk.usedTiles) ++m.tileRangeStart[t + 1];
    }
    for (uint32_t t = 0; t < numTiles; ++t) m.tileRangeStart[t + 1] += m.tileRangeStart[t];
    m.tileRanges.resize(m.tileRangeStart[numTiles]);
    for (uint32_t c = 0; c < m.triangleTasks.size(); ++c) {  // the start offsets serve as cursors, restored below
        const Chunk& chunk = m.chunks[c];
        const uint32_t* start = chunk.tileStart.data();
        for (const uint32_t t : chunk.usedTiles)
            m.tileRanges[m.tileRangeStart[t]++] = {chunk.tris, chunk.texs.data(), chunk.bins.data() + start[t], start[t + 1] - start[t]};
    }
    for (uint32_t t = numTiles; t > 0; --t) m.tileRangeStart[t] = m.tileRangeStart[t - 1];
    m.tileRangeStart[0] = 0;
    scheduler.parallelFor(numTiles, [](void* ctx, uint32_t i) { static_cast<Impl*>(ctx)->rasterTile(i); }, &m);
    stats.rasterMs = detail::msSince(t0);

    m.frame = nullptr;
    if (statsOut) *statsOut = stats;
    return Status::success();
}

}  // namespace obscura
