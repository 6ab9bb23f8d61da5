// The libm-free transcendentals (core/portable_math.h) against the C library, which is
// the independent reference here, and their bits: a hash recorded on x86-64 that
// tools/scripts/test-aarch64.sh checks on aarch64.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/portable_math.h"
#include "hash_util.h"

namespace obscura {
namespace {

// Counter-based inputs in [lo, hi): the same on every platform.
double input(uint64_t i, double lo, double hi) {
    uint64_t x = (i + 1) * 0x9E3779B97F4A7C15ull;
    x ^= x >> 31;
    x *= 0xBF58476D1CE4E5B9ull;
    x ^= x >> 29;
    return lo + (hi - lo) * double(x >> 11) * 0x1p-53;
}

double ulpsApart(double got, double want) {
    if (got == want) return 0.0;
    return std::fabs(got - want) / std::fabs(std::nextafter(want, INFINITY) - want);
}

struct Function {
    const char* name;
    double (*portable)(double);
    double (*reference)(double);
    double lo, hi;
    double maxUlps;
};

const Function kFunctions[] = {
    {"exp", portable::exp, [](double x) { return std::exp(x); }, -700.0, 700.0, 2.0},
    {"log", portable::log, [](double x) { return std::log(x); }, 1e-300, 1e300, 2.0},
    {"log2", portable::log2, [](double x) { return std::log2(x); }, 1e-6, 1e6, 4.0},
    {"sin", portable::sin, [](double x) { return std::sin(x); }, -1000.0, 1000.0, 2.0},
    {"cos", portable::cos, [](double x) { return std::cos(x); }, -1000.0, 1000.0, 2.0},
    {"tan", portable::tan, [](double x) { return std::tan(x); }, -1.5, 1.5, 4.0},
    {"atan", portable::atan, [](double x) { return std::atan(x); }, -100.0, 100.0, 4.0},
    {"asin", portable::asin, [](double x) { return std::asin(x); }, -1.0, 1.0, 4.0},
    {"acos", portable::acos, [](double x) { return std::acos(x); }, -1.0, 1.0, 4.0},
    {"atan2", [](double x) { return portable::atan2(x - 0.5, 0.3 - x); }, [](double x) { return std::atan2(x - 0.5, 0.3 - x); },
     -3.0, 3.0, 4.0},
};

TEST(PortableMath, WithinAFewUlpsOfTheCLibrary) {
    for (const Function& f : kFunctions) {
        double worst = 0.0;
        for (uint64_t i = 0; i < 200000; ++i) {
            // log's inputs spread over exponents, not uniformly over the range.
            const double x = f.portable == portable::log ? std::exp(input(i, -690.0, 690.0)) : input(i, f.lo, f.hi);
            worst = std::max(worst, ulpsApart(f.portable(x), f.reference(x)));
        }
        EXPECT_LE(worst, f.maxUlps) << f.name;
    }
    // pow: the error grows with |y log x|; AO and sRGB use bases in [0, 1] and exponents below 4.
    double worstPow = 0.0;
    for (uint64_t i = 0; i < 200000; ++i) {
        const double x = input(i, 0.0, 1.0), y = input(i + 7, 0.0, 4.0);
        worstPow = std::max(worstPow, std::fabs(portable::pow(x, y) - std::pow(x, y)) / std::pow(x, y));
    }
    EXPECT_LE(worstPow, 1e-13);
}

TEST(PortableMath, FloatResultsAreTheCorrectlyRoundedOnes) {
    // The float overloads against the C library's double result rounded to float.
    int differing = 0;
    for (uint64_t i = 0; i < 100000; ++i) {
        const float a = float(input(i, -100.0, 100.0)), b = float(input(i, 0.0, 1.0)), e = float(input(i + 3, 0.0, 3.0));
        differing += portable::sin(a) != float(std::sin(double(a)));
        differing += portable::cos(a) != float(std::cos(double(a)));
        differing += portable::exp(a * 0.8f) != float(std::exp(double(a * 0.8f)));
        differing += portable::pow(b, e) != float(std::pow(double(b), double(e)));
        differing += portable::log2(b) != float(std::log2(double(b)));
    }
    EXPECT_LE(differing, 2);
}

TEST(PortableMath, ExactWhereTheValueIsExact) {
    EXPECT_EQ(portable::log2(1024.0), 10.0);
    EXPECT_EQ(portable::log2(0.125), -3.0);
    EXPECT_EQ(portable::exp(0.0), 1.0);
    EXPECT_EQ(portable::pow(0.0, 2.4), 0.0);
    EXPECT_EQ(portable::pow(0.7, 0.0), 1.0);
    EXPECT_EQ(portable::sin(0.0), 0.0);
    EXPECT_EQ(portable::cos(0.0), 1.0);
    EXPECT_EQ(portable::atan(0.0), 0.0);
    EXPECT_EQ(portable::acos(1.0), 0.0);
    EXPECT_EQ(portable::asin(0.0), 0.0);
    EXPECT_EQ(portable::atan2(0.0, 1.0), 0.0);
    EXPECT_EQ(portable::atan2(1.0, 0.0), portable::acos(0.0));
    EXPECT_TRUE(std::isnan(portable::log(-1.0)));
    EXPECT_EQ(portable::log(0.0), -INFINITY);
    EXPECT_EQ(portable::exp(1000.0), INFINITY);
    EXPECT_EQ(portable::exp(-1000.0), 0.0);
}

TEST(PortableMath, SameBitsOnEveryArchitecture) {
    uint64_t h = test::kFnvBasis;
    for (const Function& f : kFunctions)
        for (uint64_t i = 0; i < 20000; ++i) {
            const double y = f.portable(input(i, f.portable == portable::log ? 1e-3 : f.lo, f.portable == portable::log ? 1e3 : f.hi));
            h = test::fnv1a(h, &y, sizeof y);
        }
    for (uint64_t i = 0; i < 20000; ++i) {
        const double y = portable::pow(input(i, 0.0, 1.0), input(i + 7, 0.0, 4.0));
        h = test::fnv1a(h, &y, sizeof y);
    }
    EXPECT_EQ(h, 0x372c0e0fd444de4ull) << "not x86-64's recorded hash: 0x" << std::hex << h;
}

}  // namespace
}  // namespace obscura
