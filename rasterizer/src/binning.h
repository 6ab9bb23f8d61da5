#pragma once
// Binning: one set-up chunk's triangles sorted into the screen tiles they touch,
// each tile's list in submission order (a counting sort), as runs of
// consecutive triangles (detail::BinRun).
#include <cstdint>
#include <vector>

#include "fixed_point.h"
#include "setup.h"

namespace obscura::detail {

//! One chunk's bins: tile t's runs are bins[tileStart[t], tileStart[t + 1]).
struct ChunkBins {
    std::vector<uint32_t> tileStart;  //!< numTiles + 1 offsets into bins
    std::vector<BinRun> bins;         //!< runs of chunk-local triangle indices, grouped by tile
    std::vector<uint32_t> usedTiles;  //!< the tiles with runs, ascending
    uint64_t entries = 0;             //!< triangle-tile pairs
};

//! Binning's scratch, kept per chunk across frames (its capacity is reused).
struct BinScratch {
    struct TiledRun {
        uint32_t tile;
        BinRun run;
    };
    std::vector<uint32_t> tileExpect;   // per tile, the entry that would extend its last run
    std::vector<uint32_t> tileLastRun;  // per tile, its last run in `runs`
    std::vector<TiledRun> runs;         // the runs in the order they start
};

//! Bins `numTris` set-up triangles of a tilesX x tilesY grid of kTile tiles;
//! binCodes are set-up's per-triangle codes (binCode in setup.h). Inlined
//! into the set-up task.
// One function on purpose: the current run lives in locals across the loop
// over the triangles (in memory, every triangle waited on the previous store).
__attribute__((always_inline)) inline void binTriangles(const SetupTri* tris, const uint32_t* binCodes, uint32_t numTris, int tilesX, int tilesY,
                  BinScratch& scratch, ChunkBins* out) {
    const uint32_t numTiles = uint32_t(tilesX * tilesY);
    out->tileStart.assign(numTiles + 1, 0);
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
    const uint32_t* codes = binCodes;
    uint32_t* tileStart = out->tileStart.data();  // run counts at [tile + 1] first
    constexpr uint32_t kNone = ~0u;
    scratch.tileExpect.assign(numTiles, kNone);
    scratch.tileLastRun.resize(numTiles);
    uint32_t* expect = scratch.tileExpect.data();
    uint32_t* lastRun = scratch.tileLastRun.data();  // read only where expect[tile] != kNone
    std::vector<BinScratch::TiledRun>& runs = scratch.runs;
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
    for (uint32_t local = 0; local < numTris; ++local) {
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
        forEachTile(tris[local], [&](uint32_t covered) {
            addToTile(covered, entry);
            ++multiEntries;
        });
        ++multiTris;
    }
    endRun();
    out->entries = (numTris - multiTris) + multiEntries;
    // The non-empty tiles, listed here in parallel: the serial tile-range build
    // then visits a chunk's few tiles, not all of them, nor its runs.
    out->usedTiles.resize(numTiles);
    uint32_t* used = out->usedTiles.data();
    uint32_t numUsed = 0;
    for (uint32_t i = 0; i < numTiles; ++i) {
        used[numUsed] = i;
        numUsed += tileStart[i + 1] != 0 ? 1u : 0u;
        tileStart[i + 1] += tileStart[i];
    }
    out->usedTiles.resize(numUsed);
    out->bins.resize(tileStart[numTiles]);
    // The start offsets serve as cursors, restored below.
    for (const BinScratch::TiledRun& tiled : runs) out->bins[tileStart[tiled.tile]++] = tiled.run;
    for (uint32_t i = numTiles; i > 0; --i) out->tileStart[i] = out->tileStart[i - 1];
    out->tileStart[0] = 0;
}


}  // namespace obscura::detail
