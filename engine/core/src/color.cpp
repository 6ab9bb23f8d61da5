#include "obscura/color.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/portable_math.h"

namespace obscura {

float srgbToLinear(float c) { return c <= 0.04045f ? c / 12.92f : float(portable::pow(double((c + 0.055f) / 1.055f), 2.4)); }

float linearToSrgb(float c) {
    c = std::clamp(c, 0.0f, 1.0f);
    return c <= 0.0031308f ? c * 12.92f : 1.055f * float(portable::pow(double(c), 1.0 / 2.4)) - 0.055f;
}

namespace {

struct Tables {
    std::array<float, 256> decode;
    std::array<float, 255> thresholds;
    Tables() {
        for (int i = 0; i < 256; ++i) decode[size_t(i)] = srgbToLinear(float(i) / 255.0f);
        for (int i = 0; i < 255; ++i) thresholds[size_t(i)] = srgbToLinear((float(i) + 0.5f) / 255.0f);
    }
};

const Tables& tables() {
    static const Tables t;
    return t;
}

}  // namespace

const float* srgbDecodeTable() { return tables().decode.data(); }
const float* srgbCodeThresholds() { return tables().thresholds.data(); }

}  // namespace obscura
