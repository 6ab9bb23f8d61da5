#pragma once
// Binning: one set-up chunk's triangles sorted into the screen tiles they touch,
// each tile's list in submission order (a counting sort), as runs of
// consecutive triangles (detail::BinRun).
#include <cstdint>
#include <vector>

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
//! binCodes are set-up's per-triangle codes (binCode in setup.h).
void binTriangles(const SetupTri* tris, const uint32_t* binCodes, uint32_t numTris, int tilesX, int tilesY,
                  BinScratch& scratch, ChunkBins* out);

}  // namespace obscura::detail
