// Composite: every SIMD target against the scalar one bit for bit, and the
// scalar one against the shading formula evaluated here independently.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include <glm/geometric.hpp>

#include "obscura/color.h"
#include "obscura/composite.h"
#include "obscura/gbuffer.h"

namespace obscura {
namespace {

struct Inputs {
    GBuffer gb;
    std::vector<float> ao;
    Inputs(int w, int h) : gb(w, h), ao(size_t(w) * size_t(h)) {}
};

// Random normals, albedos and AO, with runs of equal and of nearby values (the
// composite's shortcuts for uniform vectors and for indices within one table
// window) as well as scattered ones, flat rows (the reuse of the last uniform
// vector's colour, and runs that must not reuse it), and background pixels,
// scattered and in whole rows.
Inputs randomInputs(int w, int h, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    Inputs in(w, h);
    const GBufferView v = in.gb.view();
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t i = size_t(y) * size_t(v.stride) + size_t(x);
            const int band = (x / 24 + y / 5) % 4;  // 0: smooth, 1: constant, 2: scattered, 3: mixed
            const float fx = float(x) / float(w);
            glm::vec3 n = band == 2 ? glm::vec3(u(rng) * 2 - 1, u(rng) * 2 - 1, u(rng) * 2 - 1)
                                    : glm::vec3(0.3f * std::sin(fx * 3.0f), 0.2f, 1.0f);
            if (glm::length(n) < 1e-3f) n = {0, 0, 1};
            v.normal[i] = encodeOctahedral(glm::normalize(n));
            v.albedo[i] = band == 1 ? 0xFF6080A0u : band == 0 ? 0xFF000000u | uint32_t(x % 256) * 0x010101u : uint32_t(rng()) | 0xFF000000u;
            in.ao[size_t(y) * size_t(w) + size_t(x)] = band == 1 ? 0.75f : band == 0 ? 0.5f + 0.5f * fx : u(rng);
            if (y % 8 == 3 || y % 8 == 5) {
                // Flat rows: one normal, albedo and AO over runs of 32 pixels (the
                // composite reuses the colour of the last uniform vector), then a run
                // where only the AO (row 3) or only the normal (row 5) differs.
                const bool odd = (x / 32) % 2 == 1;
                v.normal[i] = encodeOctahedral(glm::normalize(glm::vec3(0.2f, (y % 8 == 5 && odd) ? 0.6f : 0.4f, 1.0f)));
                v.albedo[i] = 0xFF4080C0u;
                in.ao[size_t(y) * size_t(w) + size_t(x)] = (y % 8 == 3 && odd) ? 0.625f : 0.875f;
            }
            const bool background = y % 8 == 7 || (y % 8 != 3 && y % 8 != 5 && rng() % 13 == 0);  // whole rows too: background-only vectors
            v.depth[i] = background ? 0.0f : 1.0f + u(rng);
            v.primId[i] = background ? kNoPrimitive : 7u;
        }
    return in;
}

std::vector<uint32_t> run(const Inputs& in, const CompositeSettings& s, SimdTarget target) {
    SerialScheduler sched;
    std::vector<uint32_t> out(size_t(in.gb.width()) * size_t(in.gb.height()));
    composite(in.gb.view(), in.ao.data(), in.gb.width(), s, out.data(), in.gb.width(), sched, target);
    return out;
}

TEST(Composite, EveryTargetMatchesScalarBitForBit) {
    // 157 = 9*16 + 13: every vector width leaves a different tail.
    const Inputs in = randomInputs(157, 41, 3);
    for (bool aoOnly : {false, true}) {
        CompositeSettings s;
        s.aoOnly = aoOnly;
        const std::vector<uint32_t> scalar = run(in, s, SimdTarget::kScalar);
        for (SimdTarget t : kAllSimdTargets) {
            if (!simdTargetSupported(t)) continue;
            EXPECT_EQ(scalar, run(in, s, t)) << simdTargetName(t) << (aoOnly ? " ao only" : " lit");
        }
    }
}

// sRGB code of a linear value, from the transfer function itself.
int srgbCode(double linear) {
    linear = std::clamp(linear, 0.0, 1.0);
    const double e = linear <= 0.0031308 ? linear * 12.92 : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
    return int(std::lround(e * 255.0));
}

TEST(Composite, MatchesTheShadingFormula) {
    const Inputs in = randomInputs(64, 16, 9);
    const CompositeSettings s;
    const std::vector<uint32_t> out = run(in, s, SimdTarget::kScalar);
    const GBufferConstView v = in.gb.view();
    const glm::vec3 l = glm::normalize(s.lightDirView);
    int worst = 0;
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 64; ++x) {
            const size_t i = size_t(y) * size_t(v.stride) + size_t(x);
            const uint32_t got = out[size_t(y) * 64 + size_t(x)];
            if (v.primId[i] == kNoPrimitive) {
                EXPECT_EQ(got, s.background);
                continue;
            }
            const glm::vec3 n = decodeOctahedral(v.normal[i]);
            const double diffuse = std::max(0.0, double(glm::dot(n, l)));
            const double ao = in.ao[size_t(y) * 64 + size_t(x)];
            for (int c = 0; c < 3; ++c) {
                const double albedoLinear = double(srgbToLinear(float((v.albedo[i] >> (8 * c)) & 0xFFu) / 255.0f));
                const double lit = albedoLinear * (double(s.ambientColor[c]) * ao + double(s.lightColor[c]) * diffuse);
                const int expected = srgbCode(lit);
                const int actual = int((got >> (8 * c)) & 0xFFu);
                worst = std::max(worst, std::abs(actual - expected));
            }
            EXPECT_EQ(got >> 24, 0xFFu);
        }
    // The lighting in float against this double evaluation, and the encode's
    // 0.004 (below): within one code.
    EXPECT_LE(worst, 1);
}

// The sRGB encode alone, through the AO-only view (the code of the AO value in
// every channel), against the transfer function: the nearest code except where
// the exact code value lies within 0.004 of a half (the encode is a polynomial
// within 0.0036 of it), and never further off than one code.
TEST(Composite, EncodesTheNearestSrgbCode) {
    const int w = 256, h = 64;
    Inputs in(w, h);
    const GBufferView v = in.gb.view();
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<float> values;
    for (int i = 0; i < w * h; ++i) {
        // Evenly spread, log-spread down to 2^-20 (the linear segment and every
        // octave of the power one), the segment's end and the ends of [0, 1].
        float value = i % 3 == 0 ? u(rng) : i % 3 == 1 ? std::exp2(-20.0f * u(rng)) : 0.0031308f * (0.99f + 0.02f * u(rng));
        if (i < 4) value = std::array<float, 4>{0.0f, 1.0f, 1e-30f, 0.99999994f}[size_t(i)];
        values.push_back(value);
    }
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t i = size_t(y) * size_t(v.stride) + size_t(x);
            v.normal[i] = encodeOctahedral({0.0f, 0.0f, 1.0f});
            v.albedo[i] = 0xFFFFFFFFu;
            v.depth[i] = 1.0f;
            v.primId[i] = 1u;
            in.ao[size_t(y) * size_t(w) + size_t(x)] = values[size_t(y) * size_t(w) + size_t(x)];
        }
    CompositeSettings s;
    s.aoOnly = true;
    for (SimdTarget t : {SimdTarget::kScalar, SimdTarget::kBest}) {
        const std::vector<uint32_t> out = run(in, s, t);
        int offByOne = 0;
        for (size_t i = 0; i < values.size(); ++i) {
            const double linear = values[i];
            const double exact = 255.0 * (linear <= 0.0031308 ? linear * 12.92 : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055);
            const int expected = int(std::lround(exact));
            const int actual = int(out[i] & 0xFFu);
            EXPECT_EQ(out[i], 0xFF000000u | uint32_t(actual) * 0x010101u) << "value " << values[i];
            if (actual == expected) continue;
            ++offByOne;
            EXPECT_EQ(std::abs(actual - expected), 1) << "value " << values[i];
            EXPECT_LT(std::fabs(exact - std::floor(exact) - 0.5), 0.004) << "value " << values[i] << " code " << actual;
        }
        EXPECT_LT(offByOne, int(values.size()) / 100) << simdTargetName(t);
    }
}

// The hemisphere ambient and the exposure: a normal along up sees the sky's
// colour, one against it the ground's, one across the mean, each scaled by the
// exposure; on every target alike (random inputs, the general path).
TEST(Composite, HemisphereAmbientAndExposure) {
    Inputs in(3, 1);
    const GBufferView v = in.gb.view();
    const glm::vec3 normals[3] = {{0, 1, 0}, {0, -1, 0}, {1, 0, 0}};
    for (int x = 0; x < 3; ++x) {
        v.normal[x] = encodeOctahedral(normals[x]);
        v.albedo[x] = 0xFFFFFFFFu;
        v.depth[x] = 2.0f;
        v.primId[x] = 0;
        in.ao[size_t(x)] = 1.0f;
    }
    CompositeSettings s;
    s.lightColor = glm::vec3(0.0f);
    s.ambientColor = glm::vec3(0.2f, 0.3f, 0.4f);
    s.groundAmbientColor = glm::vec3(0.1f, 0.05f, 0.0f);
    s.exposure = 1.5f;
    auto code = [](double linear) {
        const double c = std::min(linear, 1.0);
        return int(std::lround(255.0 * (c <= 0.0031308 ? c * 12.92 : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055)));
    };
    const std::vector<uint32_t> out = run(in, s, SimdTarget::kScalar);
    for (int c = 0; c < 3; ++c) {
        const double sky = s.ambientColor[c] * 1.5, ground = s.groundAmbientColor[c] * 1.5;
        EXPECT_NEAR(int(out[0] >> (8 * c) & 0xFF), code(sky), 1) << c;
        EXPECT_NEAR(int(out[1] >> (8 * c) & 0xFF), code(ground), 1) << c;
        EXPECT_NEAR(int(out[2] >> (8 * c) & 0xFF), code(0.5 * (sky + ground)), 1) << c;
    }
    const Inputs random = randomInputs(157, 41, 5);
    const std::vector<uint32_t> reference = run(random, s, SimdTarget::kScalar);
    for (SimdTarget t : kAllSimdTargets) {
        if (simdTargetSupported(t)) {
            EXPECT_EQ(run(random, s, t), reference) << simdTargetName(t);
        }
    }
}

}  // namespace
}  // namespace obscura
