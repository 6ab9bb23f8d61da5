#pragma once
// The sRGB transfer functions (IEC 61966-2-1) as exact float formulas: the one
// definition that every stage's tables and conversions are built from.
namespace obscura {

//! sRGB-encoded value in [0, 1] -> linear.
float srgbToLinear(float encoded);
//! Linear value, clamped to [0, 1] -> sRGB-encoded.
float linearToSrgb(float linear);

}  // namespace obscura
