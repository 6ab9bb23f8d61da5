// Settings -> constants (postfx/src/ao_constants.h), against the formulas
// written out here in double: sizes and strides, the resolved radius and bias,
// the blur's tap comb and weights, the normal power's squarings.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "ao_constants.h"

namespace obscura::detail {
namespace {

AoCamera camera(float sceneRadius = 0.0f) {
    AoCamera c;
    c.focalX = 1.2f;
    c.focalY = 2.0f;
    c.sceneRadius = sceneRadius;
    return c;
}

TEST(AoConstants, SizesAndStrides) {
    AoSettings s;
    for (auto [res, factor] : {std::pair{AoResolution::kFull, 1}, {AoResolution::kHalf, 2}, {AoResolution::kQuarter, 4}}) {
        s.resolution = res;
        const AoConstants c = makeAoConstants(s, 1921, 1081, camera(), 0);
        EXPECT_EQ(c.factor, factor);
        EXPECT_EQ(c.w, (1921 + factor - 1) / factor);
        EXPECT_EQ(c.h, (1081 + factor - 1) / factor);
        // Margins of 64 each side and the row padded to 16 floats.
        EXPECT_EQ(c.stride, 64 + int(std::ceil(c.w / 16.0)) * 16 + 64);
        EXPECT_EQ(c.fullW, 1921);
        EXPECT_EQ(c.fullH, 1081);
    }
    const AoConstants one = makeAoConstants(s, 1, 1, camera(), 0);
    EXPECT_EQ(one.w, 1);
    EXPECT_EQ(one.h, 1);
}

TEST(AoConstants, RadiusBiasAndCamera) {
    AoSettings s;
    s.radius = 0.0f;
    s.bias = 0.25f;
    AoConstants c = makeAoConstants(s, 64, 64, camera(10.0f), 7);
    EXPECT_FLOAT_EQ(c.radius, 0.3f) << "radius 0: 3% of the scene's bounding radius";
    EXPECT_FLOAT_EQ(c.biasWorld, 0.075f);
    EXPECT_FLOAT_EQ(makeAoConstants(s, 64, 64, camera(0.0f), 0).radius, 0.03f) << "unknown scene size counts as 1";
    s.radius = 2.0f;
    c = makeAoConstants(s, 64, 64, camera(10.0f), 7);
    EXPECT_EQ(c.radius, 2.0f) << "an explicit radius wins";
    EXPECT_EQ(c.biasWorld, 0.5f);
    EXPECT_EQ(c.focalX, 1.2f);
    EXPECT_FLOAT_EQ(c.invFocalX, 1.0f / 1.2f);
    EXPECT_EQ(c.invFocalY, 0.5f);
    EXPECT_EQ(c.frameIndex, 7u);
    EXPECT_EQ(c.numSamples, s.sampleCount);
    ASSERT_NE(c.kernel, nullptr);
}

TEST(AoConstants, UniformTapComb) {
    AoSettings s;
    s.blurTaps = 9;
    s.blurStride = 3;
    const AoConstants c = makeAoConstants(s, 64, 64, camera(), 0);
    ASSERT_EQ(c.numTaps, 9);
    const double sigma = 0.5 * 12.0;  // half the comb's reach (4 taps x stride 3)
    for (int k = 0; k < 9; ++k) {
        EXPECT_EQ(c.tapOffset[k], (k - 4) * 3);
        const double p = (k - 4) * 3.0;
        EXPECT_NEAR(c.tapWeight[k], std::exp(-p * p / (2 * sigma * sigma)), 1e-6) << k;
    }
}

TEST(AoConstants, ImportanceSampledTapsCrowdTheCentre) {
    AoSettings s;
    s.blurTaps = 9;
    s.blurStride = 4;
    s.blurImportance = true;
    const AoConstants c = makeAoConstants(s, 64, 64, camera(), 0);
    const double reach = 16.0;
    for (int k = 0; k < 9; ++k) {
        const double t = (k - 4) / 4.0;
        EXPECT_EQ(c.tapOffset[k], int(std::round(t * std::fabs(t) * reach))) << k;
        EXPECT_EQ(c.tapOffset[k], -c.tapOffset[8 - k]) << "symmetric";
    }
    for (int k = 4; k < 7; ++k)
        EXPECT_LE(c.tapOffset[k + 1] - c.tapOffset[k], c.tapOffset[k + 2] - c.tapOffset[k + 1]) << "spacing grows outwards";
    // Each weight is the Gaussian times its spacing, so the outer taps weigh more than a uniform comb's.
    const double sigma = 8.0, p = c.tapOffset[8], spacing = c.tapOffset[8] - c.tapOffset[7];
    EXPECT_NEAR(c.tapWeight[8], std::exp(-p * p / (2 * sigma * sigma)) * spacing, 1e-6);
}

TEST(AoConstants, JitterNeedsAStrideAndNormalPowerIsSquarings) {
    AoSettings s;
    s.blurJitter = true;
    s.blurStride = 1;
    EXPECT_FALSE(makeAoConstants(s, 64, 64, camera(), 0).blurJitter) << "stride 1 leaves no interleave to break";
    s.blurStride = 2;
    EXPECT_TRUE(makeAoConstants(s, 64, 64, camera(), 0).blurJitter);
    for (auto [power, squarings] : {std::pair{1.0f, 0}, {2.0f, 1}, {5.0f, 2}, {8.0f, 3}, {16.0f, 4}}) {
        s.blurNormalPower = power;
        EXPECT_EQ(makeAoConstants(s, 64, 64, camera(), 0).normalSquarings, squarings) << power;
    }
}

}  // namespace
}  // namespace obscura::detail
