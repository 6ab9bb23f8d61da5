#include "edge_coverage.h"

#include <algorithm>
#include <bit>
#include <cstring>

#include "obscura/edge_coverage.h"

namespace obscura::detail {
namespace {

constexpr int kSamples = kCoverageSamples;
constexpr int32_t kNotEdge = -1;
constexpr int kPixels = kTile * kTile;
// Scratch: plane 0 maps tile pixels to batch slots, plane 1 lists the edge
// pixels, the other planes hold a batch's sample depths and triangles.
constexpr int kBatch = 2048;  // 32 values and a flag per pixel fit the five planes left

// Sample i + 4 j of a pixel sits at ((i + 0.5) / 4, (j + 0.5) / 4).
constexpr int64_t kFirstSample = kSubpixelScale / 8;
constexpr int64_t kSampleStep = kSubpixelScale / 4;

struct Batch {
    SamplePixelFn samplePixel;
    const uint64_t (*rowMask)[2];  // per tile row, bit x: pixel x is in the batch
    const uint16_t* blockMask;     // per row of 8 x 8 blocks, bit b: block b holds a batch pixel
    int32_t* slotOf;      // per tile pixel, its slot in the batch or kNotEdge
    const uint32_t* pixels;  // tile-local indices of the batch's pixels
    int count;
    float* depth;         // kSamples per slot: nearest inverse depth, 0 = none
    uint32_t* prim;       // kSamples per slot: its triangle
    uint8_t* masked;      // per slot: an alpha-masked triangle covers a sample
};

// A triangle's vertices (1/256 pixel), rebuilt from its set-up record: vertex 0
// and the edge coefficients give the other two.
struct Vertices {
    int64_t X[3], Y[3];
};

Vertices verticesOf(const SetupTri& t) {
    Vertices v;
    v.X[0] = int64_t(t.x0 * float(kSubpixelScale));
    v.Y[0] = int64_t(t.y0 * float(kSubpixelScale));
    // Edge k runs from vertex k+1 to k+2: A = y(k+1) - y(k+2), B = x(k+2) - x(k+1).
    v.X[1] = v.X[0] + t.edgeB[2], v.Y[1] = v.Y[0] - t.edgeA[2];
    v.X[2] = v.X[0] - t.edgeB[1], v.Y[2] = v.Y[0] + t.edgeA[1];
    return v;
}

SampleTriangle sampleTriangle(const SetupTri& t, const Vertices& v) {
    SampleTriangle s;
    const int64_t fromX[3] = {v.X[1], v.X[2], v.X[0]}, fromY[3] = {v.Y[1], v.Y[2], v.Y[0]};
    for (int k = 0; k < 3; ++k) {
        s.A[k] = t.edgeA[k];
        s.B[k] = t.edgeB[k];
        // Top-left rule as set-up's: a sample on a shared edge goes to one triangle.
        const bool topLeft = s.A[k] > 0 || (s.A[k] == 0 && s.B[k] > 0);
        s.C[k] = -(s.A[k] * fromX[k] + s.B[k] * fromY[k]) - (topLeft ? 0 : 1);
    }
    s.planeA = t.invW.a;
    s.planeB = t.invW.b;
    s.planeC = t.invW.c;
    s.x0 = t.x0;
    s.y0 = t.y0;
    s.primId = t.primId;
    return s;
}

// The first and last pixel whose samples, at [p + 1/8, p + 7/8], a span [lo, hi] (1/256 pixel) can reach.
int firstSamplePixel(int64_t lo) { return int((lo - (kSubpixelScale - kFirstSample) + kSubpixelScale - 1) >> kSubpixelBits); }
int lastSamplePixel(int64_t hi) { return int((hi - kFirstSample) >> kSubpixelBits); }

uint32_t drawOf(const CoverageFrame& f, uint32_t prim) {
    const uint32_t* end = f.drawFirstPrim + f.numDraws;
    return uint32_t(std::upper_bound(f.drawFirstPrim, end, prim) - f.drawFirstPrim);
}

// The coverage word of a batch pixel from its samples' triangles.
uint32_t coverageWord(const CoverageFrame& f, int px, int py, const float* depth, const uint32_t* prim) {
    const GBufferView& g = f.target;
    const size_t stride = size_t(g.stride);
    // The pixel's own triangle first, then its neighbours': a triangle seen at
    // several centres counts for the first.
    uint32_t candidates[kSampleCandidates];
    const uint32_t self = candidates[0] = g.primId[size_t(py) * stride + size_t(px)];
    const uint32_t* around = candidates + 1;
    int backgroundDir = -1;
    for (int d = 0; d < 8; ++d) {
        const int x = px + kCoverageDx[d], y = py + kCoverageDy[d];
        candidates[1 + d] = (x < 0 || y < 0 || x >= g.width || y >= g.height) ? self : g.primId[size_t(y) * stride + size_t(x)];
        if (around[d] == kNoPrimitive && backgroundDir < 0) backgroundDir = d;
    }
    const int emptyDir = self == kNoPrimitive || backgroundDir < 0 ? 8 : backgroundDir;
    uint32_t masks[1 + kSampleCandidates];
    f.matchSamples(depth, prim, candidates, masks);
    int count[9] = {};
    count[emptyDir] += std::popcount(~masks[0] & 0xFFFFu);
    uint32_t left = masks[0];
    for (int c = 0; c < kSampleCandidates; ++c) {
        const uint32_t m = left & masks[1 + c];
        count[c == 0 ? 8 : c - 1] += std::popcount(m);
        left &= ~m;
    }
    if (left) {
        // Triangles no centre around shows (thinner than a pixel): the colour of
        // the same mesh instance nearby stands in for each. Mostly the pixel's
        // own instance, told by its range of triangle ids.
        const uint32_t selfDraw = self == kNoPrimitive ? ~0u : drawOf(f, self);
        const uint32_t selfFirst = selfDraw == ~0u || selfDraw == 0 ? 0 : f.drawFirstPrim[selfDraw - 1];
        const uint32_t selfEnd = selfDraw == ~0u ? 0 : selfDraw < f.numDraws ? f.drawFirstPrim[selfDraw] : ~0u;
        uint32_t aroundDraw[8];
        bool aroundKnown = false;
        while (left) {
            const uint32_t p = prim[std::countr_zero(left)];
            uint32_t same = 0;
            for (int s = 0; s < kSamples; ++s) same |= uint32_t(prim[s] == p) << s;
            same &= left;
            int dir = 8;
            if (p < selfFirst || p >= selfEnd) {
                if (!aroundKnown) {
                    for (int d = 0; d < 8; ++d) aroundDraw[d] = around[d] == kNoPrimitive ? ~0u : drawOf(f, around[d]);
                    aroundKnown = true;
                }
                const uint32_t draw = drawOf(f, p);
                for (int d = 0; d < 8; ++d)
                    if (aroundDraw[d] == draw) {
                        dir = d;
                        break;
                    }
            }
            count[dir] += std::popcount(same);
            left &= ~same;
        }
    }
    uint32_t word = 0;
    for (int k = 0; k < kCoverageEntries; ++k) {
        int best = -1;
        for (int d = 0; d < 8; ++d)
            if (count[d] > 0 && (best < 0 || count[d] > count[best])) best = d;
        if (best < 0) break;
        word |= coverageEntry(best, count[best]) << (9 * k);
        count[best] = 0;
    }
    return word;
}

// The bits of pixels [x0, x1] within the 64-pixel word starting at `base`.
uint64_t spanBits(int x0, int x1, int base) {
    const int a = std::max(x0 - base, 0), b = std::min(x1 - base, 63);
    if (a > b) return 0;
    const uint64_t upTo = b == 63 ? ~uint64_t(0) : (uint64_t(1) << (b + 1)) - 1;
    return upTo & ~((uint64_t(1) << a) - 1);
}

// Rasterizes the tile's triangles at the batch pixels' samples.
void sampleBatch(int tileX, int tileY, const TileRange* ranges, uint32_t numRanges, const Batch& b) {
    std::fill(b.depth, b.depth + size_t(b.count) * kSamples, 0.0f);
    std::fill(b.masked, b.masked + b.count, uint8_t(0));
    int minX = kTile, minY = kTile, maxX = -1, maxY = -1;  // the batch's box, tile-local
    for (int i = 0; i < b.count; ++i) {
        const int x = int(b.pixels[i] % kTile), y = int(b.pixels[i] / kTile);
        minX = std::min(minX, x), maxX = std::max(maxX, x), minY = std::min(minY, y), maxY = std::max(maxY, y);
    }
    for (uint32_t r = 0; r < numRanges; ++r) {
        const TileRange& range = ranges[r];
        for (uint32_t k = 0; k < range.numRuns; ++k) {
            const uint32_t first = range.runs[k].first & kBinIndexMask;
            for (uint32_t n = 0; n < range.runs[k].count; ++n) {
                const SetupTri& t = range.tris[first + n];
                // Its box (of pixel centres) a pixel beyond, against the batch's
                // box, then against the blocks that hold batch pixels.
                const int cx0 = int(t.minX) - 1 - tileX, cx1 = int(t.maxX) + 1 - tileX;
                const int cy0 = int(t.minY) - 1 - tileY, cy1 = int(t.maxY) + 1 - tileY;
                if (cx0 > maxX || cx1 < minX || cy0 > maxY || cy1 < minY) continue;
                const int kb0 = std::max(cx0, 0) / kBlock, kb1 = std::min(cx1, kTile - 1) / kBlock;
                const uint16_t columns = uint16_t(((2u << kb1) - 1u) & ~((1u << kb0) - 1u));
                bool inBlocks = false;
                for (int row = std::max(cy0, 0) / kBlock; row <= std::min(cy1, kTile - 1) / kBlock && !inBlocks; ++row)
                    inBlocks = (b.blockMask[row] & columns) != 0;
                if (!inBlocks) continue;
                const Vertices v = verticesOf(t);
                // Then the pixels whose samples its vertices' box reaches.
                const int bx0 = std::max(firstSamplePixel(std::min({v.X[0], v.X[1], v.X[2]})) - tileX, minX);
                const int bx1 = std::min(lastSamplePixel(std::max({v.X[0], v.X[1], v.X[2]})) - tileX, maxX);
                const int by0 = std::max(firstSamplePixel(std::min({v.Y[0], v.Y[1], v.Y[2]})) - tileY, minY);
                const int by1 = std::min(lastSamplePixel(std::max({v.Y[0], v.Y[1], v.Y[2]})) - tileY, maxY);
                if (bx0 > bx1 || by0 > by1) continue;
                // Most triangles touch no pixel of the batch: one test per row of their box.
                const uint64_t lo = spanBits(bx0, bx1, 0), hi = spanBits(bx0, bx1, 64);
                bool touches = false;
                for (int y = by0; y <= by1 && !touches; ++y) touches = ((b.rowMask[y][0] & lo) | (b.rowMask[y][1] & hi)) != 0;
                if (!touches) continue;
                const bool alphaMasked = t.tex != kNoTexture && range.texs[t.tex].shading->alphaCutoff >= 0.0f;
                const SampleTriangle st = sampleTriangle(t, v);
                // Per edge, the sample of a pixel where it is largest: if it is
                // negative there, the triangle misses the whole pixel.
                int64_t reach[3];
                for (int e = 0; e < 3; ++e)
                    reach[e] = st.C[e] + st.A[e] * (kFirstSample + (st.A[e] > 0 ? 3 * kSampleStep : 0)) +
                               st.B[e] * (kFirstSample + (st.B[e] > 0 ? 3 * kSampleStep : 0));
                // The batch's pixels in the box, by their row bits.
                for (int y = by0; y <= by1; ++y)
                    for (int word = 0; word < 2; ++word)
                        for (uint64_t bits = b.rowMask[y][word] & (word ? hi : lo); bits; bits &= bits - 1) {
                            const int x = 64 * word + std::countr_zero(bits);
                            const int64_t px = int64_t(tileX + x) * kSubpixelScale, py = int64_t(tileY + y) * kSubpixelScale;
                            if (reach[0] + st.A[0] * px + st.B[0] * py < 0 || reach[1] + st.A[1] * px + st.B[1] * py < 0 ||
                                reach[2] + st.A[2] * px + st.B[2] * py < 0)
                                continue;
                            const int slot = b.slotOf[y * kTile + x];
                            const size_t at = size_t(slot) * kSamples;
                            if (b.samplePixel(st, tileX + x, tileY + y, alphaMasked, b.depth + at, b.prim + at) && alphaMasked)
                                b.masked[slot] = 1;
                        }
            }
        }
    }
}

}  // namespace

uint64_t coverageTile(const CoverageFrame& f, int tileX, int tileY, const TileRange* ranges, uint32_t numRanges,
                      const TileBuffer& scratch) {
    const GBufferView& g = f.target;
    const size_t stride = size_t(g.stride);
    const int w = std::min(kTile, g.width - tileX), h = std::min(kTile, g.height - tileY);
    int32_t* slotOf = reinterpret_cast<int32_t*>(scratch.invW);
    uint32_t* edgeList = scratch.winner;
    uint32_t numEdges = 0;
    for (int y = 0; y < h; ++y) {
        const size_t row = size_t(tileY + y) * stride;
        const size_t up = tileY + y > 0 ? row - stride : row, down = tileY + y + 1 < g.height ? row + stride : row;
        std::memset(g.coverage + row + size_t(tileX), 0, sizeof(uint32_t) * size_t(w));
        uint32_t* xs = edgeList + numEdges;
        const uint32_t n = f.edgePixels(g.depth + up, g.depth + row, g.depth + down, g.normal + up, g.normal + row, g.normal + down,
                                        tileX, tileX + w, g.width, f.affineDepth, xs);
        for (uint32_t i = 0; i < n; ++i) xs[i] = uint32_t(y * kTile) + (xs[i] - uint32_t(tileX));
        numEdges += n;
    }
    if (numEdges == 0) return 0;
    std::fill(slotOf, slotOf + kPixels, kNotEdge);
    float* depth = reinterpret_cast<float*>(scratch.primId);
    uint32_t* prim = reinterpret_cast<uint32_t*>(depth + size_t(kBatch) * kSamples);
    uint8_t* masked = reinterpret_cast<uint8_t*>(prim + size_t(kBatch) * kSamples);
    uint64_t rowMask[kTile][2];
    uint16_t blockMask[kBlocksPerTile];
    for (uint32_t start = 0; start < numEdges; start += uint32_t(kBatch)) {
        const Batch b{f.samplePixel, rowMask, blockMask, slotOf, edgeList + start, int(std::min<uint32_t>(uint32_t(kBatch), numEdges - start)), depth, prim, masked};
        std::memset(rowMask, 0, sizeof(rowMask));
        std::memset(blockMask, 0, sizeof(blockMask));
        for (int i = 0; i < b.count; ++i) {
            slotOf[b.pixels[i]] = i;
            const uint32_t x = b.pixels[i] % kTile, y = b.pixels[i] / kTile;
            rowMask[y][x / 64] |= uint64_t(1) << (x % 64);
            blockMask[y / kBlock] |= uint16_t(1u << (x / kBlock));
        }
        sampleBatch(tileX, tileY, ranges, numRanges, b);
        for (int i = 0; i < b.count; ++i) {
            const int x = tileX + int(b.pixels[i] % kTile), y = tileY + int(b.pixels[i] / kTile);
            // An alpha-masked triangle's coverage is its texels', which samples do not see: point-sampled.
            g.coverage[size_t(y) * stride + size_t(x)] =
                b.masked[i] ? 0u : coverageWord(f, x, y, depth + size_t(i) * kSamples, prim + size_t(i) * kSamples);
            slotOf[b.pixels[i]] = kNotEdge;
        }
    }
    return numEdges;
}

}  // namespace obscura::detail
