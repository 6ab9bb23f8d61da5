#pragma once
// Settings -> constants -> passes. AoConstants is everything the passes read
// that follows from the settings, the frame size, the camera and the frame
// index, and nothing else: no buffers, no state. makeAoConstants is a pure
// function (tests/postfx/ao_constants_test.cpp checks it against the formulas).
#include <cstdint>

#include "obscura/ao.h"

namespace obscura::detail {

inline constexpr int kMaxTaps = 31;
//! Low-resolution planes carry kMargin zero floats (+inf for occluders) left and
//! right of every row (background for the blur's taps, and for the AO pass's
//! rejected samples, which read x = -1 of row 0) and a row length padded to kPad lanes.
inline constexpr int kMargin = 64;
inline constexpr int kPad = 16;
inline constexpr int kMaxHorizonSlices = 8;

struct AoConstants {
    int fullW = 0, fullH = 0;  //!< the G-buffer's size
    int factor = 1;            //!< G-buffer pixels per AO pixel along each axis
    int w = 0, h = 0;          //!< AO resolution
    int stride = 0;            //!< AO planes' row pitch, margins and padding included
    float focalX = 1, focalY = 1, invFocalX = 1, invFocalY = 1;
    //! Where the view axis meets the AO image, in its pixels (the centre without a lens shift).
    float centreX = 0, centreY = 0;
    float shiftX = 0, shiftY = 0;  //!< the lens shift, normalized device units
    bool orthographic = false;     //!< parallel view rays (AoCamera::orthographic)
    float radius = 0;          //!< world units, radius 0 resolved against the scene
    float biasWorld = 0;       //!< bias x radius
    float intensity = 1, power = 1;
    int numSamples = 0;
    const float* kernel = nullptr;  //!< numSamples xyz points, the built-in table
    bool flip = true;
    AoMethod method = AoMethod::kHemisphere;
    int horizonSlices = 1, horizonSteps = 1;  //!< slices per pixel, depth taps per side of a slice
    //! Slice j of a pixel whose 4x4 tile rank is b: direction angle pi (j + (b + 1/2) / 16) / slices
    //! (the 16 ranks spread each slice's directions evenly).
    float sliceCos[kMaxHorizonSlices * 16] = {}, sliceSin[kMaxHorizonSlices * 16] = {};
    //! Tap i of a pixel of rank b lies at (i + stepJitter[b]) / steps of the radius (plus a pixel).
    float stepJitter[16] = {};
    AoNoise noise = AoNoise::kTile4;
    AoBlurMode blurMode = AoBlurMode::kBilateral;
    int numTaps = 1;
    int tapOffset[kMaxTaps] = {};  //!< pixels, relative to the centre, before jitter
    float tapWeight[kMaxTaps] = {};
    int blurStride = 1;
    bool blurJitter = false;   //!< only with a stride above 1 (there is nothing to break up otherwise)
    float depthSigma = 0;
    int normalSquarings = 0;   //!< normal weight = dot^(2^n)
    AoUpsample upsample = AoUpsample::kJoint;
    uint32_t frameIndex = 0;   //!< rotates the kernel per frame (temporal accumulation)
};

//! The constants of one frame of `width` x `height` pixels. `settings` must
//! pass validateAoSettings and the camera's focal lengths be positive.
AoConstants makeAoConstants(const AoSettings& settings, int width, int height, const AoCamera& camera,
                            uint32_t frameIndex);

}  // namespace obscura::detail
