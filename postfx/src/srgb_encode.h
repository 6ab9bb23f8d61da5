#pragma once
// The nearest sRGB code of a linear value, exactly: how many of the code
// thresholds (obscura/color.h) lie below it, counted from a 4096-cell guess of
// the code at the cell's lower end (a few steps at most). For the scalar
// passes that blend finished colours; the composite's SIMD encode is its own.
#include <algorithm>
#include <cstdint>

#include "obscura/color.h"

namespace obscura::detail {

class SrgbEncoder {
public:
    SrgbEncoder() {
        int code = 0;
        for (int i = 0; i <= kCells; ++i) {
            const float low = float(i) / float(kCells);
            while (code < 255 && low > mThresholds[code]) ++code;
            mGuess[i] = uint8_t(code);
        }
    }
    uint32_t operator()(float linear) const {
        const float v = std::clamp(linear, 0.0f, 1.0f);
        uint32_t code = mGuess[int(v * float(kCells))];
        while (code < 255 && v > mThresholds[code]) ++code;
        return code;
    }

private:
    static constexpr int kCells = 4096;
    const float* mThresholds = srgbCodeThresholds();
    uint8_t mGuess[kCells + 1];
};

//! Built once, immutable afterwards.
inline const SrgbEncoder& srgbEncoder() {
    static const SrgbEncoder e;
    return e;
}

}  // namespace obscura::detail
