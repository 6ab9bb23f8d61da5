#include "ao_constants.h"

#include <algorithm>
#include <cmath>

#include "ao_kernel.h"
#include "core/portable_math.h"

namespace obscura::detail {
namespace {

constexpr float kHemisphereOcclusionScale = 1.2f, kHorizonOcclusionScale = 1.7f;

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
        c.tapWeight[i] = portable::exp(-p * p / (2.0f * sigma * sigma)) * spacing;
    }
}

// Per frame the ranks shift by an odd step, so 16 frames visit every direction
// and jitter at each pixel (as the hemisphere kernel's tile does).
void makeHorizonTables(AoConstants& c) {
    const uint32_t shift = c.frameIndex * 7u;
    for (int b = 0; b < 16; ++b) {
        const uint32_t rank = (uint32_t(b) + shift) & 15u;
        for (int j = 0; j < c.horizonSlices; ++j) {
            const double angle = 3.14159265358979323846 * (double(j) + (double(rank) + 0.5) / 16.0) / double(c.horizonSlices);
            c.sliceCos[j * 16 + b] = float(portable::cos(angle));
            c.sliceSin[j * 16 + b] = float(portable::sin(angle));
        }
        // An odd multiple of the rank: a pixel's tap jitter is not its slice's order.
        c.stepJitter[b] = (float((rank * 7u) & 15u) + 0.5f) / 16.0f;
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
    c.shiftX = camera.shiftX;
    c.shiftY = camera.shiftY;
    c.orthographic = camera.orthographic;
    c.centreX = 0.5f * float(c.w) * (1.0f + camera.shiftX);
    c.centreY = 0.5f * float(c.h) * (1.0f - camera.shiftY);
    c.radius = resolveAoRadius(s, camera.sceneRadius);
    c.biasWorld = s.bias * c.radius;
    // Neither estimate is cosine-weighted occlusion as it stands (the hemisphere's
    // is a fraction of kernel points, the horizon's is damped where slices are
    // unreliable): these scales fit each to the ray-traced reference, so that
    // intensity 1 is calibrated (mean bias over the tuning views -0.010 and +0.002).
    c.intensity = s.intensity * (s.method == AoMethod::kHemisphere && !camera.orthographic ? kHemisphereOcclusionScale : kHorizonOcclusionScale);
    c.power = s.power;
    const AoKernelView kernel = builtinAoKernel(s.sampleCount);
    c.numSamples = kernel.numSamples;
    c.kernel = kernel.xyz;
    c.flip = s.debug.flipKernel;
    c.method = camera.orthographic ? AoMethod::kHorizon : s.method;
    // Up to 4 taps per side, then more slices (2 slices of 2 taps beat 1 of 4).
    c.horizonSteps = std::clamp(s.sampleCount / 2, 1, 4);
    c.horizonSlices = std::clamp(s.sampleCount / (2 * c.horizonSteps), 1, kMaxHorizonSlices);
    c.noise = s.noise;
    c.blurMode = s.blurMode;
    c.blurStride = s.blurStride;
    c.blurJitter = s.blurJitter && s.blurStride > 1;
    c.depthSigma = s.blurDepthSigma;
    c.normalSquarings = int(std::lround(portable::log2(double(std::clamp(s.blurNormalPower, 1.0f, 16.0f)))));
    c.upsample = s.upsample;
    c.frameIndex = frameIndex;
    makeHorizonTables(c);
    makeTaps(s, c);
    return c;
}

}  // namespace obscura::detail
