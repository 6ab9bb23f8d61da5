#include "core/portable_math.h"

#include <cmath>
#include <cstdint>
#include <limits>

namespace obscura::portable {
namespace {

// ln 2 and pi/2 split so that k * hi is exact for the k these arguments reach (fdlibm's constants).
constexpr double kLn2Hi = 6.93147180369123816490e-01;
constexpr double kLn2Lo = 1.90821492927058770002e-10;
constexpr double kInvLn2 = 1.44269504088896338700e+00;
constexpr double kPio2Hi = 1.57079632673412561417e+00;
constexpr double kPio2Mid = 6.07710050630396597660e-11;
constexpr double kPio2Lo = 2.02226624871116645580e-21;
constexpr double kTwoOverPi = 6.36619772367581382433e-01;
constexpr double kPi = 3.14159265358979311600e+00;
constexpr double kSqrtHalf = 7.07106781186547524401e-01;

// Taylor polynomials by Horner, on |r| <= ln2 / 2 (exp) and |r| <= pi / 4 (sin, cos): the
// first omitted term is below 1e-17 relative. kInvFactorial[n] = 1/n! (constants folded by the
// compiler, correctly rounded).
constexpr double kInvFactorial[] = {1.0, 1.0, 1.0 / 2.0, 1.0 / 6.0, 1.0 / 24.0, 1.0 / 120.0, 1.0 / 720.0,
                                    1.0 / 5040.0, 1.0 / 40320.0, 1.0 / 362880.0, 1.0 / 3628800.0, 1.0 / 39916800.0,
                                    1.0 / 479001600.0, 1.0 / 6227020800.0, 1.0 / 87178291200.0, 1.0 / 1307674368000.0,
                                    1.0 / 20922789888000.0, 1.0 / 355687428096000.0, 1.0 / 6402373705728000.0,
                                    1.0 / 121645100408832000.0};

double expReduced(double r) {
    double p = kInvFactorial[13];
    for (int n = 12; n >= 0; --n) p = kInvFactorial[n] + r * p;
    return p;
}

// r (1 - r^2/3! + r^4/5! ...) and 1 - r^2/2! + r^4/4! ..., to r^19 and r^18.
double sinReduced(double r) {
    const double z = r * r;
    double p = -kInvFactorial[19];
    for (int k = 8; k >= 0; --k) p = (k % 2 ? -kInvFactorial[2 * k + 1] : kInvFactorial[2 * k + 1]) + z * p;
    return r * p;
}

double cosReduced(double r) {
    const double z = r * r;
    double p = -kInvFactorial[18];
    for (int k = 8; k >= 0; --k) p = (k % 2 ? -kInvFactorial[2 * k] : kInvFactorial[2 * k]) + z * p;
    return p;
}

// x = k * pi/2 + r with |r| <= pi/4 (about); returns r and k mod 4.
double reduceQuarterTurns(double x, int* quadrant) {
    const double k = std::floor(x * kTwoOverPi + 0.5);
    *quadrant = int(int64_t(k) & 3);
    return ((x - k * kPio2Hi) - k * kPio2Mid) - k * kPio2Lo;
}

// sin(q * pi/2 + r) for a quadrant q in 0..3.
double sinOfQuarterTurns(double r, int q) {
    switch (q) {
        case 0: return sinReduced(r);
        case 1: return cosReduced(r);
        case 2: return -sinReduced(r);
        default: return -cosReduced(r);
    }
}

// ln(m) for m in [sqrt(1/2), sqrt(2)): 2 atanh(s), s = (m - 1) / (m + 1), |s| <= 0.172.
double logReduced(double m) {
    const double s = (m - 1.0) / (m + 1.0), z = s * s;
    double p = 1.0 / 25.0;
    for (int k = 11; k >= 0; --k) p = p * z + 1.0 / double(2 * k + 1);
    return 2.0 * s * p;
}

// x = 2^e * m with m in [sqrt(1/2), sqrt(2)); frexp is exact.
double splitMantissa(double x, int* e) {
    double m = std::frexp(x, e);
    if (m < kSqrtHalf) {
        m *= 2.0;
        *e -= 1;
    }
    return m;
}

// The logarithms of NaN, negative numbers, zero and infinity; false for finite x > 0.
bool logSpecialCase(double x, double* result) {
    if (std::isnan(x) || x < 0.0) *result = std::numeric_limits<double>::quiet_NaN();
    else if (x == 0.0) *result = -std::numeric_limits<double>::infinity();
    else if (std::isinf(x)) *result = x;
    else return false;
    return true;
}

}  // namespace

double exp(double x) {
    if (std::isnan(x)) return x;
    if (x > 709.782712893384) return std::numeric_limits<double>::infinity();
    if (x < -745.1332191019412) return 0.0;
    const double k = std::floor(x * kInvLn2 + 0.5);
    const double r = (x - k * kLn2Hi) - k * kLn2Lo;
    return std::ldexp(expReduced(r), int(k));
}

double log(double x) {
    if (double special = 0.0; logSpecialCase(x, &special)) return special;
    int e = 0;
    const double m = splitMantissa(x, &e);
    return double(e) * kLn2Hi + (double(e) * kLn2Lo + logReduced(m));
}

double log2(double x) {
    if (double special = 0.0; logSpecialCase(x, &special)) return special;
    int e = 0;
    const double m = splitMantissa(x, &e);
    return double(e) + logReduced(m) * kInvLn2;
}

double pow(double x, double y) {
    if (y == 0.0 || x == 1.0) return 1.0;
    if (std::isnan(x) || std::isnan(y) || x < 0.0) return std::numeric_limits<double>::quiet_NaN();
    if (x == 0.0) return y > 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
    return exp(y * log(x));
}

double sin(double x) {
    if (!std::isfinite(x)) return std::numeric_limits<double>::quiet_NaN();
    int q = 0;
    const double r = reduceQuarterTurns(x, &q);
    return sinOfQuarterTurns(r, q);
}

double cos(double x) {
    if (!std::isfinite(x)) return std::numeric_limits<double>::quiet_NaN();
    int q = 0;
    const double r = reduceQuarterTurns(x, &q);
    return sinOfQuarterTurns(r, (q + 1) & 3);  // cos x = sin(x + pi/2)
}

double tan(double x) { return sin(x) / cos(x); }

double atan(double x) {
    if (std::isnan(x)) return x;
    const bool negative = x < 0.0;
    double a = negative ? -x : x;
    double offset = 0.0;
    if (a > 1.0) {  // atan(a) = pi/2 - atan(1/a)
        a = 1.0 / a;
        offset = kPi / 2.0;
    }
    // atan(a) = pi/6 + atan((a sqrt3 - 1) / (a + sqrt3)) brings a below tan(pi/12) = 0.268.
    constexpr double kSqrt3 = 1.73205080756887719318e+00, kTanPi12 = 2.67949192431122706473e-01;
    double base = 0.0;
    if (a > kTanPi12) {
        a = (a * kSqrt3 - 1.0) / (a + kSqrt3);
        base = kPi / 6.0;
    }
    const double z = a * a;
    double p = -1.0 / 27.0;  // a (1 - a^2/3 + a^4/5 ...) to a^27: the next term is below 1e-18 at 0.268
    for (int k = 12; k >= 0; --k) p = (k % 2 ? -1.0 : 1.0) / double(2 * k + 1) + z * p;
    double r = base + a * p;
    if (offset != 0.0) r = offset - r;
    return negative ? -r : r;
}

double atan2(double y, double x) {
    if (std::isnan(x) || std::isnan(y)) return std::numeric_limits<double>::quiet_NaN();
    if (x == 0.0) return y > 0.0 ? kPi / 2.0 : y < 0.0 ? -kPi / 2.0 : (std::signbit(x) ? (std::signbit(y) ? -kPi : kPi) : y);
    const double a = atan(y / x);
    if (x > 0.0) return a;
    return std::signbit(y) ? a - kPi : a + kPi;
}

// (1 - x)(1 + x) rather than 1 - x^2: exact near |x| = 1, where the angle is most sensitive.
double asin(double x) { return atan2(x, std::sqrt((1.0 - x) * (1.0 + x))); }
double acos(double x) { return atan2(std::sqrt((1.0 - x) * (1.0 + x)), x); }

}  // namespace obscura::portable
