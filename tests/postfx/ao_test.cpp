// SSAO: expectations derived independently of the implementation (analytic
// G-buffers, flat planes, corners, impulses, constants).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec4.hpp>
#include <hwy/aligned_allocator.h>

#include "hash_util.h"
#include "ao_passes.h"  // white-box: the blur and upsample passes on planes we control
#include "obscura/ao.h"
#include "obscura/composite.h"
#include "ao_kernel.h"

namespace obscura {
namespace {

constexpr float kFocal = 1.7320508f;  // 60 degree vertical field of view, aspect 1

// A G-buffer ray-cast analytically against a set of planes n.p = c (view space).

GBuffer castPlanes(int w, int h, const std::vector<glm::vec4>& planes) {
    GBuffer gb(w, h);
    const auto v = gb.view();
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float ndcX = 2.0f * (float(x) + 0.5f) / float(w) - 1.0f, ndcY = 1.0f - 2.0f * (float(y) + 0.5f) / float(h);
            const glm::vec3 dir(ndcX / kFocal, ndcY / kFocal, -1.0f);  // depth 1 along -z
            float best = 0;
            glm::vec3 bestN(0);
            for (const glm::vec4& p : planes) {
                const float denom = glm::dot(glm::vec3(p), dir);
                if (std::fabs(denom) < 1e-9f) continue;
                const float t = p.w / denom;  // point = t * dir, depth = t
                if (t > 0.01f && (best == 0 || t < best)) { best = t; bestN = glm::vec3(p); }
            }
            const size_t i = size_t(y) * w + x;
            v.depth[i] = best;
            v.normal[i] = best > 0 ? encodeOctahedral(glm::normalize(bestN)) : 0;
            v.primId[i] = best > 0 ? 0 : kNoPrimitive;
            v.albedo[i] = 0xFFFFFFFF;
        }
    return gb;
}

double meanAo(const PlaneView& p, int x0, int y0, int x1, int y1) {
    double s = 0;
    int n = 0;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) { s += p.data[size_t(y) * p.stride + x]; ++n; }
    return s / n;
}

// The hemisphere estimator at full resolution, unblurred (the horizon's tests set
// their method).
AoSettings rawSettings() {
    AoSettings s;
    s.method = AoMethod::kHemisphere;
    s.resolution = AoResolution::kFull;
    s.blurMode = AoBlurMode::kOff;
    s.radius = 0.5f;
    return s;
}

TEST(Ao, FlatPlaneIsOpenWithFlippedKernelOnly) {
    // Plane z = -4 facing the camera: normal (0, 0, 1), plane equation n.p = -4.
    const GBuffer gb = castPlanes(96, 96, {{0, 0, 1, -4}});
    SerialScheduler sched;
    AoPipeline ao;
    AoSettings s = rawSettings();
    ASSERT_TRUE(ao.run(gb.view(), {kFocal, kFocal}, s, sched).ok());
    const PlaneView raw = ao.aoRaw();
    for (int y = 0; y < 96; ++y)
        for (int x = 0; x < 96; ++x) ASSERT_EQ(raw.data[size_t(y) * raw.stride + x], 1.0f) << x << "," << y;
    s.debug.flipKernel = false;
    ASSERT_TRUE(ao.run(gb.view(), {kFocal, kFocal}, s, sched).ok());
    EXPECT_LT(meanAo(ao.aoRaw(), 16, 16, 80, 80), 0.7) << "without the flip half the kernel lies behind the plane";
}

// The flat plane of the test above, cut at the image's middle column: beside it is
// sky (depth 0). Samples of the pixels near the cut land on the sky, which must
// never occlude: every plane pixel stays exactly open, at full and half resolution.
TEST(Ao, SkyBesideASurfaceNeverOccludes) {
    GBuffer gb = castPlanes(96, 96, {{0, 0, 1, -4}});
    const auto v = gb.view();
    for (int y = 0; y < 96; ++y)
        for (int x = 48; x < 96; ++x) {
            const size_t i = size_t(y) * 96 + x;
            v.depth[i] = 0.0f;
            v.normal[i] = 0;
            v.primId[i] = kNoPrimitive;
        }
    SerialScheduler sched;
    AoPipeline ao;
    for (const AoResolution res : {AoResolution::kFull, AoResolution::kHalf}) {
        AoSettings s = rawSettings();
        s.resolution = res;
        s.radius = 2.0f;  // reaches well across the cut
        ASSERT_TRUE(ao.run(gb.view(), {kFocal, kFocal}, s, sched).ok());
        const PlaneView raw = ao.aoRaw();
        const int planeColumns = 48 / int(res);
        for (int y = 0; y < raw.height; ++y)
            for (int x = 0; x < planeColumns; ++x)
                ASSERT_EQ(raw.data[size_t(y) * raw.stride + x], 1.0f) << "resolution " << int(res) << " at " << x << "," << y;
    }
}

// Floor y = -1 (normal +y) and a back wall z = -6 (normal +z): a 90 degree inside corner.
GBuffer cornerScene(int w, int h) { return castPlanes(w, h, {{0, 1, 0, -1}, {0, 0, 1, -6}}); }

TEST(Ao, InsideCornerDarkensTowardsTheCrease) {
    const int W = 128, H = 128;
    const GBuffer gb = cornerScene(W, H);
    SerialScheduler sched;
    AoPipeline ao;
    AoSettings s = rawSettings();
    s.sampleCount = 64;
    ASSERT_TRUE(ao.run(gb.view(), {kFocal, kFocal}, s, sched).ok());
    // The crease (y = -1, z = -6) projects to ndcY = -1/6 * 1.732 = -0.289: row 82.5.
    // Walking down the wall (rows above it) towards the crease, AO must fall.
    const PlaneView raw = ao.aoRaw();
    auto rowMean = [&](int y) { return meanAo(raw, 32, y, 96, y + 1); };
    const double high = rowMean(60), mid = rowMean(77), low = rowMean(81);
    EXPECT_GT(high, 0.99) << "wall far above the floor (1.2 units, radius 0.5) is open";
    EXPECT_LT(mid, high);
    EXPECT_LT(low, mid);
    EXPECT_LT(low, 0.8);
    EXPECT_GT(rowMean(120), 0.99) << "floor far from the wall is open";
}

// The horizon estimator on analytic planes: a plane is its own horizon, so it is
// exactly open (nothing rises above the lowest horizon), at full and half
// resolution, facing the camera, grazing and tilted.
TEST(Ao, HorizonFlatPlaneIsOpen) {
    for (const glm::vec4 plane : {glm::vec4(0, 0, 1, -4), glm::vec4(0, 1, 0, -1), glm::vec4(0.6f, 0, 0.8f, -3)}) {
        const GBuffer gb = castPlanes(96, 96, {plane});
        SerialScheduler sched;
        AoPipeline ao;
        AoSettings s = rawSettings();
        s.method = AoMethod::kHorizon;
        for (const AoResolution res : {AoResolution::kFull, AoResolution::kHalf}) {
            s.resolution = res;
            ASSERT_TRUE(ao.run(gb.view(), {kFocal, kFocal}, s, sched).ok());
            const PlaneView raw = ao.aoRaw();
            for (int y = 0; y < raw.height; ++y)
                for (int x = 0; x < raw.width; ++x)
                    ASSERT_EQ(raw.data[size_t(y) * raw.stride + x], 1.0f)
                        << "plane " << plane.x << "," << plane.y << "," << plane.z << " resolution " << int(res) << " at " << x << "," << y;
        }
    }
}

// Cosine-weighted visibility, within radius r, of a point on a wall at height h
// above a floor meeting it at a right angle: the floor hides the directions whose
// downward component exceeds h / r, a segment of the unit disc (cosine-weighted
// directions project uniformly onto it): V = 1 - (acos t - t sqrt(1 - t^2)) / pi.
double wallVisibility(double h, double r) {
    const double t = std::min(h / r, 1.0);
    return 1.0 - (std::acos(t) - t * std::sqrt(1.0 - t * t)) / 3.14159265358979;
}

TEST(Ao, HorizonMatchesTheAnalyticCornerOnTheWall) {
    const int W = 128, H = 128;
    const GBuffer gb = cornerScene(W, H);
    SerialScheduler sched;
    AoPipeline ao;
    AoSettings s = rawSettings();
    s.method = AoMethod::kHorizon;
    s.sampleCount = 64;
    s.power = 1.0f;
    ASSERT_TRUE(ao.run(gb.view(), {kFocal, kFocal}, s, sched).ok());
    const PlaneView raw = ao.aoRaw();
    // The wall z = -6 (rows above the crease at row 82.5): row y's centre lies
    // (82.5 - (y + 0.5)) pixels of 2 * 6 / (kFocal * H) world units above the floor.
    const double pixel = 2.0 * 6.0 / (kFocal * H);
    // Bands of 4 rows x 64 columns hold every slice rotation. The estimate's
    // occlusion follows the exact one down the wall within a factor (measured 0.42
    // to 0.65): the floor is seen at a grazing angle, so the part of it within the
    // radius spans 1 to 2 pixels of screen, which 4 taps a side sample coarsely, and
    // the damping of unreliable slices and its scale are calibrated on the corpus.
    double previous = 1.0;
    for (int y = 62; y <= 78; y += 4) {
        double expected = 0;
        for (int row = y; row < y + 4; ++row) expected += wallVisibility((82.5 - (row + 0.5)) * pixel, 0.5) / 4;
        const double measured = meanAo(raw, 32, y, 96, y + 4);
        EXPECT_LE(measured, previous) << "rows " << y << " to " << y + 3 << ": darker towards the crease";
        previous = measured;
        if (1.0 - expected < 0.02) {
            EXPECT_GT(measured, 0.99) << "rows " << y << " to " << y + 3;
            continue;
        }
        const double ratio = (1.0 - measured) / (1.0 - expected);
        EXPECT_GT(ratio, 0.35) << "rows " << y << " to " << y + 3 << ": " << measured << " for " << expected;
        EXPECT_LT(ratio, 1.15) << "rows " << y << " to " << y + 3 << ": " << measured << " for " << expected;
    }
    EXPECT_EQ(meanAo(raw, 32, 40, 96, 44), 1.0) << "wall 2 units above the floor (radius 0.5) is open";
    EXPECT_EQ(meanAo(raw, 32, 120, 96, 124), 1.0) << "floor far from the wall is open";
}

TEST(Ao, MonotonicInRadius) {
    const GBuffer gb = cornerScene(96, 96);
    SerialScheduler sched;
    AoPipeline ao;
    double previous = 2.0, first = -1.0;
    for (float r : {0.1f, 0.3f, 0.6f, 1.2f}) {
        AoSettings s = rawSettings();
        s.radius = r;
        ASSERT_TRUE(ao.run(gb.view(), {kFocal, kFocal}, s, sched).ok());
        const double m = meanAo(ao.aoRaw(), 0, 0, 96, 96);
        EXPECT_LE(m, previous) << "radius " << r;
        if (first < 0) first = m;
        previous = m;
    }
    EXPECT_LT(previous, first - 0.01) << "a 12x larger radius must occlude visibly more";
}

// ---- Blur and upsample on planes we set directly -------------------------------------------

struct Frame {
    hwy::AlignedFreeUniquePtr<float[]> storage;
    detail::AoFrame f{};
    std::vector<float> full;
    Frame(int w, int h, int factor = 1, const AoSettings& s = {}) {
        f.w = w;
        f.h = h;
        f.factor = factor;
        f.stride = detail::kMargin + (w + detail::kPad - 1) / detail::kPad * detail::kPad + detail::kMargin;
        const size_t plane = size_t(f.stride) * h;
        storage = hwy::AllocateAligned<float>(plane * 8);
        std::fill(storage.get(), storage.get() + plane * 7, 0.0f);
        std::fill(storage.get() + plane * 7, storage.get() + plane * 8, std::numeric_limits<float>::infinity());
        float* b = storage.get() + detail::kMargin;
        f.depth = b; f.nx = b + plane; f.ny = b + 2 * plane; f.nz = b + 3 * plane;
        f.aoRaw = b + 4 * plane; f.aoTmp = b + 5 * plane; f.aoBlur = b + 6 * plane;
        f.occluders = b + 7 * plane;
        f.blurMode = s.blurMode;
        f.blurStride = s.blurStride;
        f.blurJitter = s.blurJitter;
        f.depthSigma = s.blurDepthSigma;
        f.normalSquarings = 3;
        f.upsample = s.upsample;
        const int half = s.blurTaps / 2;
        f.numTaps = s.blurTaps;
        for (int i = 0; i < s.blurTaps; ++i) {
            const float p = float((i - half) * s.blurStride);
            f.tapOffset[i] = int(p);
            const float sigma = std::max(1.0f, float(half * s.blurStride)) * 0.5f;
            f.tapWeight[i] = std::exp(-p * p / (2.0f * sigma * sigma));
        }
    }
    float& at(float* p, int x, int y) { return p[size_t(y) * f.stride + x]; }
    void setPixel(int x, int y, float depth, float ao) {
        at(f.depth, x, y) = depth;
        at(f.nz, x, y) = 1.0f;
        at(f.aoRaw, x, y) = ao;
    }
    void blur(SimdTarget t = SimdTarget::kBest) {
        const auto k = detail::aoKernels(resolveSimdTarget(t));
        k.blurH(f, 0, f.h);
        k.blurV(f, 0, f.h);
    }
};

TEST(Ao, BlurConstantStaysExactlyConstant) {
    for (AoBlurMode mode : {AoBlurMode::kBilateral, AoBlurMode::kDiscard}) {
        for (int stride : {1, 2, 3}) {
            AoSettings s;
            s.blurMode = mode;
            s.blurStride = stride;
            Frame fr(70, 40, 1, s);
            for (int y = 0; y < 40; ++y)
                for (int x = 0; x < 70; ++x) fr.setPixel(x, y, 3.0f + 0.01f * float(x), 0.3719f);
            fr.blur();
            for (int y = 0; y < 40; ++y)
                for (int x = 0; x < 70; ++x) ASSERT_EQ(fr.at(fr.f.aoBlur, x, y), 0.3719f) << x << "," << y;
        }
    }
}

TEST(Ao, BlurDoesNotLeakAcrossADepthStep) {
    for (AoBlurMode mode : {AoBlurMode::kBilateral, AoBlurMode::kDiscard}) {
        AoSettings s;
        s.blurMode = mode;
        s.blurStride = 3;
        Frame fr(64, 32, 1, s);
        for (int y = 0; y < 32; ++y)
            for (int x = 0; x < 64; ++x) {
                const bool near = x < 30;
                fr.setPixel(x, y, near ? 2.0f : 10.0f, near ? 0.1f : 0.9f);
            }
        fr.blur();
        for (int y = 0; y < 32; ++y)
            for (int x = 0; x < 64; ++x) ASSERT_EQ(fr.at(fr.f.aoBlur, x, y), x < 30 ? 0.1f : 0.9f) << x << "," << y;
    }
}

TEST(Ao, BlurStrideSetsTheFootprint) {
    for (int stride : {1, 2, 3}) {
        AoSettings s;
        s.blurStride = stride;
        s.blurTaps = 9;
        Frame fr(80, 80, 1, s);
        for (int y = 0; y < 80; ++y)
            for (int x = 0; x < 80; ++x) fr.setPixel(x, y, 5.0f, x == 40 && y == 40 ? 0.0f : 1.0f);
        fr.blur();
        int changed = 0, minX = 99, maxX = -1, minY = 99, maxY = -1;
        for (int y = 0; y < 80; ++y)
            for (int x = 0; x < 80; ++x)
                if (fr.at(fr.f.aoBlur, x, y) != 1.0f) {
                    ++changed;
                    minX = std::min(minX, x); maxX = std::max(maxX, x);
                    minY = std::min(minY, y); maxY = std::max(maxY, y);
                }
        EXPECT_EQ(changed, 81) << "9 x 9 taps, stride " << stride;
        EXPECT_EQ(maxX - minX + 1, 8 * stride + 1) << "footprint (taps - 1) * stride + 1";
        EXPECT_EQ(maxY - minY + 1, 8 * stride + 1);
    }
}

TEST(Ao, UpsampleConstantAndSilhouette) {
    // Full resolution: a near disc (depth 2) over a far plane (depth 20).
    const int W = 64, H = 48;
    GBuffer gb(W, H);
    const auto v = gb.view();
    auto inDisc = [](int x, int y) { return (x - 30) * (x - 30) + (y - 22) * (y - 22) < 15 * 15; };
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const size_t i = size_t(y) * W + x;
            v.depth[i] = inDisc(x, y) ? 2.0f : 20.0f;
            v.normal[i] = encodeOctahedral({0, 0, 1});
            v.primId[i] = 0;
        }
    for (AoUpsample mode : {AoUpsample::kJoint, AoUpsample::kBilinear, AoUpsample::kNearest}) {
        AoSettings s;
        s.upsample = mode;
        Frame fr(W / 2, H / 2, 2, s);
        fr.f.fullW = W; fr.f.fullH = H; fr.f.fullStride = W;
        fr.f.fullDepth = v.depth; fr.f.fullNormal = v.normal;
        fr.full.assign(size_t(W) * H, -1.0f);
        fr.f.aoFull = fr.full.data();
        const auto k = detail::aoKernels(resolveSimdTarget(SimdTarget::kBest));
        k.downsample(fr.f, 0, fr.f.h);
        // Constant AO upsamples to the constant.
        for (int y = 0; y < fr.f.h; ++y) for (int x = 0; x < fr.f.w; ++x) fr.at(fr.f.aoBlur, x, y) = 0.4321f;
        k.upsample(fr.f, 0, H);
        for (int i = 0; i < W * H; ++i) ASSERT_EQ(fr.full[size_t(i)], 0.4321f) << i;
        if (mode != AoUpsample::kJoint) continue;
        // Foreground 0.2, background 0.9 at low resolution: with joint upsampling each
        // full-resolution pixel takes only samples of its own surface.
        for (int y = 0; y < fr.f.h; ++y)
            for (int x = 0; x < fr.f.w; ++x) fr.at(fr.f.aoBlur, x, y) = fr.at(fr.f.depth, x, y) < 5.0f ? 0.2f : 0.9f;
        k.upsample(fr.f, 0, H);
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) ASSERT_EQ(fr.full[size_t(y) * W + x], inDisc(x, y) ? 0.2f : 0.9f) << x << "," << y;
    }
}

// ---- Robustness and SIMD = scalar ---------------------------------------------------------

GBuffer randomGBuffer(int w, int h, uint32_t seed) {
    std::mt19937 rng(seed);
    GBuffer gb(w, h);
    const auto v = gb.view();
    std::uniform_real_distribution<float> u(-1, 1);
    for (int i = 0; i < w * h; ++i) {
        const int kind = int(rng() % 10);
        float d = 1.0f + 40.0f * (u(rng) + 1.0f);
        if (kind == 0) d = 0.0f;                 // background
        if (kind == 1) d = 1e-30f;               // extreme near
        if (kind == 2) d = 1e30f;                // extreme far
        v.depth[i] = d;
        v.normal[i] = kind == 3 ? 0u : uint32_t(rng());  // any bit pattern is a (possibly degenerate) normal
        v.primId[i] = d > 0 ? 1u : kNoPrimitive;
        v.albedo[i] = 0xFF808080u;
    }
    return gb;
}

std::vector<AoSettings> settingVariants() {
    std::vector<AoSettings> out;
    for (AoResolution r : {AoResolution::kFull, AoResolution::kHalf, AoResolution::kQuarter})
        for (AoBlurMode b : {AoBlurMode::kBilateral, AoBlurMode::kDiscard})
            for (int variant = 0; variant < 3; ++variant) {
                AoSettings s;
                s.resolution = r;
                s.blurMode = b;
                s.noise = variant == 0 ? AoNoise::kTile4 : variant == 1 ? AoNoise::kIgn : AoNoise::kNone;
                s.blurJitter = variant == 1;
                s.blurImportance = variant == 2;
                s.blurStride = 1 + variant;
                s.upsample = variant == 0 ? AoUpsample::kJoint : variant == 1 ? AoUpsample::kBilinear : AoUpsample::kNearest;
                s.sampleCount = variant == 2 ? 8 : 16;
                s.power = variant == 1 ? 2.0f : 1.0f;
                out.push_back(s);
                s.method = AoMethod::kHorizon;
                s.sampleCount = 8 + 8 * variant;
                out.push_back(s);
            }
    return out;
}

TEST(Ao, RobustnessNoNanOrInfForAnyGBuffer) {
    SerialScheduler sched;
    AoPipeline ao;
    for (uint32_t seed = 0; seed < 3; ++seed) {
        const GBuffer gb = randomGBuffer(77, 53, seed);
        for (const AoSettings& s : settingVariants()) {
            ASSERT_TRUE(ao.run(gb.view(), {kFocal, kFocal}, s, sched).ok());
            for (const PlaneView& p : {ao.aoRaw(), ao.aoHalf(), ao.ao()})
                for (int y = 0; y < p.height; ++y)
                    for (int x = 0; x < p.width; ++x) {
                        const float a = p.data[size_t(y) * p.stride + x];
                        ASSERT_TRUE(std::isfinite(a) && a >= 0.0f && a <= 1.0f) << a << " at " << x << "," << y;
                    }
        }
    }
}

// AO off reads as all ones in every output plane, also right after frames with
// AO on (the ones are written once and kept while AO stays off), at any size.
TEST(Ao, RobustnessDisabledOutputsAreOnesAcrossToggles) {
    SerialScheduler sched;
    AoPipeline ao;
    AoSettings on;
    on.radius = 1.0f;
    AoSettings off = on;
    off.enabled = false;
    auto expectOnes = [&](const char* what) {
        for (const PlaneView& p : {ao.aoRaw(), ao.aoHalf(), ao.ao()})
            for (int y = 0; y < p.height; ++y)
                for (int x = 0; x < p.width; ++x) ASSERT_EQ(p.data[size_t(y) * p.stride + x], 1.0f) << what << " at " << x << "," << y;
    };
    const GBuffer a = castPlanes(61, 37, {{0, 1, 0, -1}, {0, 0, 1, -6}}), b = castPlanes(40, 50, {{0, 1, 0, -1}, {0, 0, 1, -4}});
    for (const GBuffer* gb : {&a, &a, &b, &a}) {
        ASSERT_TRUE(ao.run(gb->view(), {kFocal, kFocal}, on, sched).ok());
        ASSERT_LT(meanAo(ao.ao(), 0, 0, gb->width(), gb->height()), 0.999) << "the scene should have some occlusion";
        ASSERT_TRUE(ao.run(gb->view(), {kFocal, kFocal}, off, sched).ok());
        expectOnes("off after on");
        ASSERT_TRUE(ao.run(gb->view(), {kFocal, kFocal}, off, sched).ok());
        expectOnes("off twice");
    }
}

// Whole vectors of covered pixels at the float range's far end: the AO pass's
// fast paths (every sample in front, every sample on screen) must not take them.
TEST(Ao, RobustnessHugeAndInfiniteDepthsStayFinite) {
    SerialScheduler sched;
    for (float d : {1e30f, 3e38f, std::numeric_limits<float>::max(), std::numeric_limits<float>::infinity()}) {
        GBuffer gb(96, 64);
        const auto v = gb.view();
        for (int i = 0; i < 96 * 64; ++i) {
            v.depth[i] = d;
            v.normal[i] = encodeOctahedral({0, 0, 1});
            v.primId[i] = 1u;
            v.albedo[i] = 0xFF808080u;
        }
        for (SimdTarget t : {SimdTarget::kScalar, SimdTarget::kBest}) {
            AoPipeline ao(t);
            AoSettings s;
            s.resolution = AoResolution::kFull;
            ASSERT_TRUE(ao.run(gb.view(), {kFocal, kFocal}, s, sched).ok());
            for (const PlaneView& p : {ao.aoRaw(), ao.ao()})
                for (int y = 0; y < p.height; ++y)
                    for (int x = 0; x < p.width; ++x) {
                        const float a = p.data[size_t(y) * p.stride + x];
                        ASSERT_TRUE(std::isfinite(a) && a >= 0.0f && a <= 1.0f) << d << ": " << a << " at " << x << "," << y;
                    }
        }
    }
}

TEST(Ao, SimdEveryTargetMatchesScalarBitForBit) {
    SerialScheduler sched;
    AoPipeline scalar(SimdTarget::kScalar);
    // 141 = 8*16 + 13 = 17*8 + 5 = 35*4 + 1: every vector width leaves a different
    // tail, so a tail handled differently from the body shows up.
    const GBuffer gb = randomGBuffer(141, 67, 42);
    const GBuffer corner = cornerScene(141, 67);
    // A floor under an empty sky: the passes' background-only vectors beside mixed ones.
    const GBuffer floorAndSky = castPlanes(141, 67, {{0, 1, 0, -1}});
    for (SimdTarget t : kAllSimdTargets) {
        if (!simdTargetSupported(t)) continue;
        AoPipeline simd(t);
        // Plus the blur of 5 taps (the default) and of 9 at every stride: with 9,
        // the 16-lane horizontal pass takes the -o taps' normal terms from the
        // +o taps' (shifted lanes).
        std::vector<AoSettings> variants = settingVariants();
        for (int stride = 1; stride <= 4; ++stride)
            for (int taps : {5, 9}) {
                AoSettings s;
                s.blurStride = stride;
                s.blurTaps = taps;
                variants.push_back(s);
            }
        for (const GBuffer* g : {&gb, &corner, &floorAndSky})
            for (const AoSettings& s : variants) {
                ASSERT_TRUE(scalar.run(g->view(), {kFocal, kFocal}, s, sched).ok());
                ASSERT_TRUE(simd.run(g->view(), {kFocal, kFocal}, s, sched).ok());
                auto same = [](const PlaneView& a, const PlaneView& b) {
                    for (int y = 0; y < a.height; ++y)
                        if (std::memcmp(a.data + size_t(y) * a.stride, b.data + size_t(y) * b.stride, size_t(a.width) * 4)) return false;
                    return true;
                };
                EXPECT_TRUE(same(scalar.aoRaw(), simd.aoRaw())) << simdTargetName(t) << " raw";
                EXPECT_TRUE(same(scalar.aoHalf(), simd.aoHalf())) << simdTargetName(t) << " blurred";
                EXPECT_TRUE(same(scalar.ao(), simd.ao())) << simdTargetName(t) << " final";
            }
    }
}

}  // namespace
}  // namespace obscura

namespace obscura {
namespace {

using test::fnv1a;

uint64_t hashPlane(uint64_t h, const PlaneView& p) {
    for (int y = 0; y < p.height; ++y) h = fnv1a(h, p.data + size_t(y) * size_t(p.stride), size_t(p.width) * 4);
    return h;
}

// The same bits on x86-64 and aarch64, for every SIMD target of each: both
// estimators, the blur and upsample, and the composite with its sRGB encode, on
// analytic and random G-buffers. The constant is x86-64's; tools/scripts/test-aarch64.sh
// runs this test under qemu, where it must come out the same (tables built with
// libm at start-up, or a libm that rounds differently, would show up here).
TEST(Ao, SamePixelsOnEveryArchitecture) {
    SerialScheduler sched;
    const GBuffer corner = cornerScene(97, 61), noise = randomGBuffer(64, 40, 7);
    uint64_t expected = 0;
    for (SimdTarget t : kAllSimdTargets) {
        if (!simdTargetSupported(t)) continue;
        AoPipeline ao(t);
        uint64_t h = test::kFnvBasis;
        for (const GBuffer* gb : {&corner, &noise})
            for (const AoMethod method : {AoMethod::kHorizon, AoMethod::kHemisphere}) {
                AoSettings s;
                s.method = method;
                ASSERT_TRUE(ao.run(gb->view(), {kFocal, kFocal}, s, sched).ok());
                h = hashPlane(hashPlane(h, ao.aoRaw()), ao.ao());
                std::vector<uint32_t> image(size_t(gb->width()) * size_t(gb->height()));
                composite(gb->view(), ao.ao().data, ao.ao().stride, CompositeSettings{}, image.data(), gb->width(), sched, t);
                h = fnv1a(h, image.data(), image.size() * 4);
            }
        if (expected == 0) expected = h;
        EXPECT_EQ(h, expected) << simdTargetName(t) << " differs from scalar";
        EXPECT_EQ(h, 0x147b309aae676cfbull) << simdTargetName(t) << ": not the x86-64 bits (hash 0x" << std::hex << h << ")";
    }
}

}  // namespace
}  // namespace obscura
