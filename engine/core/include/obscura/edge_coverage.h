#pragma once
// Edge coverage: how much of a pixel at a geometric edge belongs to the
// surfaces seen at its neighbours' centres. The rasterizer writes one word per
// pixel (GBufferView::coverage); the anti-aliasing resolve (postfx/antialias.h)
// blends the final image with it. Every other plane stays point-sampled at the
// pixel centre.
//
// A pixel's 16 coverage samples sit on a 4 x 4 grid at ((i + 0.5) / 4,
// (j + 0.5) / 4). Each sample goes to the frontmost triangle among those seen
// at the centres of the pixel and its 8 neighbours, and counts for the
// neighbour that shows that triangle (a sample no such triangle covers counts
// for a background neighbour, if there is one). The word keeps the three
// neighbours with the most samples; the rest count for the pixel itself.
#include <cstdint>

namespace obscura {

//! Coverage samples per pixel.
inline constexpr int kCoverageSamples = 16;

//! Neighbour directions of a coverage word, in the order ties are broken.
enum class CoverageDir : uint8_t { kLeft, kRight, kUp, kDown, kUpLeft, kUpRight, kDownLeft, kDownRight };

//! Pixel offsets of the CoverageDir values (image rows grow downwards).
inline constexpr int kCoverageDx[8] = {-1, 1, 0, 0, -1, 1, -1, 1};
inline constexpr int kCoverageDy[8] = {0, 0, -1, 1, -1, -1, 1, 1};

//! Up to three (direction, samples) entries: entry k in bits [9k, 9k + 9),
//! direction in the low 4 bits, samples (0..16) in the next 5. Zero: the whole
//! pixel is its own surface (no edge, or the edge could not be resolved).
inline constexpr int kCoverageEntries = 3;

inline uint32_t coverageEntry(int dir, int samples) { return uint32_t(dir) | (uint32_t(samples) << 4); }
inline int coverageDir(uint32_t word, int entry) { return int((word >> (9 * entry)) & 0xFu); }
inline int coverageSamples(uint32_t word, int entry) { return int((word >> (9 * entry + 4)) & 0x1Fu); }

}  // namespace obscura
