#include "ao_constants.h"

#include <algorithm>
#include <cmath>

#include "ao_kernel.h"

namespace obscura::detail {
namespace {

// Blur taps: positions and weights. Uniform: (i - K/2) * stride. Importance
// sampled (after icastano's comment on the article): positions t|t|R with
// t in [-1, 1] and R the uniform comb's reach, so taps crowd the centre; each
// weight is the Gaussian times the spacing around its tap, so the sum still
// approximates the same Gaussian integral.
void makeTaps(const AoSettings& s, AoConstants& c) {
    const int k = s.blurTaps, halfTaps = k / 2;
    const float reach = float(halfTaps * s.blurStride);
    const float sigma = std::max(1.0f, reach) * 0.5f;
    c.numTaps = k;
    float pos[kMaxTaps];
    for (int i = 0; i < k; ++i) {
        if (s.blurImportance && halfTaps > 0) {
            const float t = float(i - halfTaps) / float(halfTaps);
            pos[i] = std::round(t * std::fabs(t) * reach);
        } else {
            pos[i] = float((i - halfTaps) * s.blurStride);
        }
    }
    for (int i = 0; i < k; ++i) {
        const float p = pos[i];
        float spacing = 1.0f;
        if (s.blurImportance && k > 1) {
            const float lo = i > 0 ? pos[i - 1] : p - (pos[1] - pos[0]);
            const float hi = i + 1 < k ? pos[i + 1] : p + (pos[k - 1] - pos[k - 2]);
            spacing = std::max(0.5f * (hi - lo), 1.0f);
        }
        c.tapOffset[i] = int(p);
        c.tapWeight[i] = std::exp(-p * p / (2.0f * sigma * sigma)) * spacing;
    }
}

}  // namespace

AoConstants makeAoConstants(const AoSettings& s, int width, int height, const AoCamera& camera, uint32_t frameIndex) {
    AoConstants c;
    c.fullW = width;
    c.fullH = height;
    c.factor = int(s.resolution);
    c.w = (width + c.factor - 1) / c.factor;
    c.h = (height + c.factor - 1) / c.factor;
    c.stride = kMargin + (c.w + kPad - 1) / kPad * kPad + kMargin;
    c.focalX = camera.focalX;
    c.focalY = camera.focalY;
    c.invFocalX = 1.0f / camera.focalX;
    c.invFocalY = 1.0f / camera.focalY;
    c.radius = resolveAoRadius(s, camera.sceneRadius);
    c.biasWorld = s.bias * c.radius;
    c.intensity = s.intensity;
    c.power = s.power;
    const AoKernelView kernel = builtinAoKernel(s.sampleCount);
    c.numSamples = kernel.numSamples;
    c.kernel = kernel.xyz;
    c.flip = s.debug.flipKernel;
    c.noise = s.noise;
    c.blurMode = s.blurMode;
    c.blurStride = s.blurStride;
    c.blurJitter = s.blurJitter && s.blurStride > 1;
    c.depthSigma = s.blurDepthSigma;
    c.normalSquarings = int(std::lround(std::log2(std::clamp(s.blurNormalPower, 1.0f, 16.0f))));
    c.upsample = s.upsample;
    c.frameIndex = frameIndex;
    makeTaps(s, c);
    return c;
}

}  // namespace obscura::detail
