#pragma once
// Transcendental functions from + - * / alone, in a fixed order: the same bits on every
// IEEE-754 machine (no FMA contraction, no fast-math), unlike the C library's, which may
// differ between libm builds and architectures. Everything that reaches a pixel uses these.
// Accuracy: within a few units in the last place of double for the stated domains, so
// float results match the correctly rounded value almost always (docs/determinism.md).
namespace obscura::portable {

double exp(double x);
double log(double x);   //!< x > 0; 0 gives -inf, x < 0 NaN
double log2(double x);  //!< exact for powers of two
double pow(double x, double y);  //!< x >= 0 (0^y = 0 for y > 0, x^0 = 1)
double sin(double x);   //!< argument reduction exact for |x| < 1e6
double cos(double x);
double tan(double x);
double atan(double x);
double atan2(double y, double x);
double asin(double x);  //!< |x| <= 1
double acos(double x);  //!< |x| <= 1

// Float arguments: computed in double, rounded once (the correctly rounded float almost always).
inline float exp(float x) { return float(exp(double(x))); }
inline float log2(float x) { return float(log2(double(x))); }
inline float pow(float x, float y) { return float(pow(double(x), double(y))); }
inline float sin(float x) { return float(sin(double(x))); }
inline float cos(float x) { return float(cos(double(x))); }
inline float tan(float x) { return float(tan(double(x))); }
inline float atan(float x) { return float(atan(double(x))); }
inline float atan2(float y, float x) { return float(atan2(double(y), double(x))); }
inline float asin(float x) { return float(asin(double(x))); }

}  // namespace obscura::portable
