#pragma once
// Anti-aliasing resolve: each pixel the G-buffer's coverage plane marks
// (obscura/edge_coverage.h) becomes the blend, in linear light, of its own
// colour and those of the neighbours whose surfaces cover its samples. Runs on
// the final image, after lighting and AO; the G-buffer's data planes stay
// point-sampled.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "obscura/scheduler.h"

namespace obscura {

//! Owns the resolve's scratch (kept across frames, so steady-state frames do
//! not allocate). Not thread-safe on one instance.
class EdgeResolver {
public:
    //! Blends the marked pixels of `image` (RGBA8 sRGB, R in the low byte, alpha
    //! blended linearly) in place. Deterministic: every pixel reads only the
    //! image as it was before the call. Returns the number of pixels changed.
    uint64_t resolve(const uint32_t* coverage, int coverageStride, int width, int height, uint32_t* image, int imageStride,
                     Scheduler& scheduler);

private:
    struct Band {
        std::vector<size_t> index;     // pixel offsets into the image
        std::vector<uint32_t> colour;  // their blended colours
    };
    std::vector<Band> mBands;
};

}  // namespace obscura
