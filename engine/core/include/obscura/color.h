#pragma once
// The sRGB transfer functions (IEC 61966-2-1) as exact float formulas: the one
// definition that every stage's tables and conversions are built from.
namespace obscura {

//! sRGB-encoded value in [0, 1] -> linear.
float srgbToLinear(float encoded);
//! Linear value, clamped to [0, 1] -> sRGB-encoded.
float linearToSrgb(float linear);

//! srgbToLinear(code / 255) for the 256 codes (built once, immutable).
const float* srgbDecodeTable();
//! The nearest sRGB code of a linear value: srgbToLinear((k + 0.5) / 255) for
//! k in [0, 255), ascending; the code is how many of them lie below the value.
const float* srgbCodeThresholds();

}  // namespace obscura
