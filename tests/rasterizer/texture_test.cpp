// Texturing: nearest and bilinear lookups against values computed here from the
// texel array, perspective-correct uv, wrap modes, and alpha masking.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "hash_util.h"
#include "test_util.h"

namespace obscura {
namespace {

using test::Geometry;

// A quad at z = -2 spanning x, y in [-1, 1]; uv (0,0) at the bottom left, (1,1) top right.
Geometry quad() {
    Geometry g;
    g.positions = {-1, -1, -2, 1, -1, -2, 1, 1, -2, -1, 1, -2};  // assigned whole: GCC 12 misreads insert() here
    g.indices = {0, 1, 2, 0, 2, 3};
    return g;
}

struct Fixture {
    Geometry g = quad();
    std::vector<float> uv;
    std::vector<uint32_t> texels;
    TextureView view;
    DrawCall draw;
    Fixture(int tw, int th, float uvScale, bool nearest, TextureWrap wrap) {
        uv = {0, 0, uvScale, 0, uvScale, uvScale, 0, uvScale};
        texels.resize(size_t(tw) * th);
        for (int y = 0; y < th; ++y)
            for (int x = 0; x < tw; ++x)  // distinct grey levels, alpha 255 on the right half
                texels[size_t(y) * tw + x] = uint32_t(10 + 20 * (y * tw + x)) * 0x010101u | (x >= tw / 2 ? 0xFF000000u : 0u);
        view.texels = texels.data();
        view.numLevels = 1;
        view.levelWidth[0] = tw;
        view.levelHeight[0] = th;
        view.magNearest = view.minNearest = nearest;
        view.mipmapped = false;
        view.wrapS = view.wrapT = wrap;
        draw = g.draw(CullMode::kNone);
        draw.texcoords = uv.data();
        draw.baseColorTexture = &view;
        draw.albedo = 0xFFFFFFFFu;
    }
};

// Screen pixel -> uv on the quad (facing the camera, so uv is affine in screen space).
// The quad spans NDC [-0.5, 0.5] with fov 90 at distance 2: x_ndc = X / 2.
glm::vec2 uvAt(int px, int py, int W, int H, float uvScale) {
    const float ndcX = 2.0f * (float(px) + 0.5f) / float(W) - 1.0f, ndcY = 1.0f - 2.0f * (float(py) + 0.5f) / float(H);
    return {(ndcX * 2.0f + 1.0f) * 0.5f * uvScale, (ndcY * 2.0f + 1.0f) * 0.5f * uvScale};
}

TEST(Texture, NearestLookupMatchesTexels) {
    const int W = 64, H = 64;
    Fixture f(4, 4, 1.0f, true, TextureWrap::kRepeat);
    SerialScheduler sched;
    const glm::mat4 proj = glm::perspective(glm::radians(90.0f), 1.0f, 0.1f, 10.0f);
    const GBuffer gb = test::renderDraws({f.draw}, W, H, proj, sched);
    int checked = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const size_t i = size_t(y) * W + x;
            if (gb.view().primId[i] == kNoPrimitive) continue;
            const glm::vec2 uv = uvAt(x, y, W, H, 1.0f);
            const float tx = uv.x * 4 - 0.5f, ty = uv.y * 4 - 0.5f;
            if (std::fabs(tx - std::round(tx)) < 0.02f || std::fabs(ty - std::round(ty)) < 0.02f) continue;  // at a texel edge
            const int ix = std::clamp(int(std::floor(tx + 0.5f)), 0, 3), iy = std::clamp(int(std::floor(ty + 0.5f)), 0, 3);
            EXPECT_EQ(gb.view().albedo[i] & 0xFFFFFF, f.texels[size_t(iy) * 4 + ix] & 0xFFFFFF) << x << "," << y;
            ++checked;
        }
    EXPECT_GT(checked, 500);
}

TEST(Texture, BilinearInLinearSpaceAndWrap) {
    const int W = 48, H = 48;
    for (TextureWrap wrap : {TextureWrap::kRepeat, TextureWrap::kClampToEdge, TextureWrap::kMirroredRepeat}) {
        Fixture f(3, 2, 2.0f, false, wrap);
        SerialScheduler sched;
        const glm::mat4 proj = glm::perspective(glm::radians(90.0f), 1.0f, 0.1f, 10.0f);
        const GBuffer gb = test::renderDraws({f.draw}, W, H, proj, sched);
        auto texel = [&](int x, int y) {
            auto w = [&](int i, int n) {
                if (wrap == TextureWrap::kClampToEdge) return std::clamp(i, 0, n - 1);
                if (wrap == TextureWrap::kRepeat) return ((i % n) + n) % n;
                const int m = ((i % (2 * n)) + 2 * n) % (2 * n);
                return m < n ? m : 2 * n - 1 - m;
            };
            const float e = float(f.texels[size_t(w(y, 2)) * 3 + w(x, 3)] & 0xFF) / 255.0f;
            return e <= 0.04045f ? e / 12.92f : std::pow((e + 0.055f) / 1.055f, 2.4f);
        };
        int checked = 0;
        for (int y = 0; y < H; y += 3)
            for (int x = 0; x < W; x += 3) {
                const size_t i = size_t(y) * W + x;
                if (gb.view().primId[i] == kNoPrimitive) continue;
                const glm::vec2 uv = uvAt(x, y, W, H, 2.0f);
                const float tx = uv.x * 3 - 0.5f, ty = uv.y * 2 - 0.5f;
                const int x0 = int(std::floor(tx)), y0 = int(std::floor(ty));
                const float fx = tx - float(x0), fy = ty - float(y0);
                const float lin = (1 - fx) * (1 - fy) * texel(x0, y0) + fx * (1 - fy) * texel(x0 + 1, y0) +
                                  (1 - fx) * fy * texel(x0, y0 + 1) + fx * fy * texel(x0 + 1, y0 + 1);
                const float e = lin <= 0.0031308f ? lin * 12.92f : 1.055f * std::pow(lin, 1.0f / 2.4f) - 0.055f;
                EXPECT_NEAR(float(gb.view().albedo[i] & 0xFF), e * 255.0f, 1.6f) << x << "," << y;
                ++checked;
            }
        EXPECT_GT(checked, 60);
    }
}

TEST(Texture, AlphaMaskDiscardsFragments) {
    const int W = 64, H = 64;
    Fixture f(4, 4, 1.0f, true, TextureWrap::kClampToEdge);  // left half of the texture has alpha 0
    f.draw.alphaCutoff = 0.5f;
    // A far opaque plane behind it shows through the cut-out half.
    Geometry back;
    back.vertex(-10, -10, -5); back.vertex(10, -10, -5); back.vertex(10, 10, -5); back.vertex(-10, 10, -5);
    back.tri(0, 1, 2);
    back.tri(0, 2, 3);
    SerialScheduler sched;
    const glm::mat4 proj = glm::perspective(glm::radians(90.0f), 1.0f, 0.1f, 10.0f);
    const GBuffer gb = test::renderDraws({f.draw, back.draw(CullMode::kNone)}, W, H, proj, sched);
    for (int y = 20; y < 44; ++y)
        for (int x = 18; x < 46; ++x) {
            const glm::vec2 uv = uvAt(x, y, W, H, 1.0f);
            if (std::fabs(uv.x - 0.5f) < 0.05f) continue;
            const uint32_t prim = gb.view().primId[size_t(y) * W + x];
            if (uv.x < 0.5f) EXPECT_GE(prim, 2u) << "cut out: the back plane shows at " << x << "," << y;
            else EXPECT_LT(prim, 2u) << "opaque half at " << x << "," << y;
        }
}

}  // namespace
}  // namespace obscura

namespace obscura {
namespace {

using test::fnv1a;

// The same G-buffer bits on x86-64 and aarch64, for every SIMD target of each: a
// mipmapped, bilinear texture on a plane seen at a slant (level of detail,
// sRGB decode and encode), beside random untextured triangles. The constant is
// x86-64's; tools/scripts/test-aarch64.sh runs this under qemu.
TEST(Texture, SamePixelsOnEveryArchitecture) {
    const int W = 96, H = 64;
    std::vector<uint32_t> level0(64 * 64);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) level0[size_t(y) * 64 + size_t(x)] = 0xFF000000u | uint32_t((x * 37 + y * 11) & 255) << 8 | uint32_t(x * 4) | uint32_t(y * 4) << 16;
    // A hand-made chain down to 1x1 (each texel the mean of the four below it, per byte).
    std::vector<uint32_t> texels = level0;
    TextureView view;
    view.texels = nullptr;
    int size = 64;
    for (int l = 0; size >= 1; ++l, size /= 2) {
        view.levelWidth[l] = view.levelHeight[l] = size;
        view.numLevels = l + 1;
        if (l == 0) continue;
        const uint32_t prev = view.levelOffset[l - 1], prevSize = uint32_t(size * 2);
        view.levelOffset[l] = uint32_t(texels.size());
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) {
                uint32_t out = 0;
                for (int c = 0; c < 4; ++c) {
                    uint32_t sum = 0;
                    for (int k = 0; k < 4; ++k)
                        sum += texels[prev + (uint32_t(2 * y + (k >> 1)) * prevSize + uint32_t(2 * x + (k & 1)))] >> (8 * c) & 255u;
                    out |= (sum / 4) << (8 * c);
                }
                texels.push_back(out);
            }
    }
    view.texels = texels.data();
    Geometry floor;
    floor.positions = {-4, -1, -1, 4, -1, -1, 4, -1, -30, -4, -1, -30};
    floor.indices = {0, 1, 2, 0, 2, 3};
    const std::vector<float> uv = {0, 0, 8, 0, 8, 30, 0, 30};
    DrawCall textured = floor.draw(CullMode::kNone);
    textured.texcoords = uv.data();
    textured.baseColorTexture = &view;
    textured.albedo = 0xFFFFFFFFu;
    // Positions from integers: std::uniform_real_distribution goes through long
    // double, which is not the same type on both architectures.
    Geometry random;
    std::mt19937 rng(3);
    auto u = [&rng] { return float(int(rng() % 6001u) - 3000) / 1000.0f; };
    for (int i = 0; i < 60; ++i) {
        for (int k = 0; k < 3; ++k) {
            const float x = u(), y = u(), z = -6.0f + 0.5f * u();  // in this order (argument order is unspecified)
            random.vertex(x, y, z);
        }
        random.tri(uint32_t(3 * i), uint32_t(3 * i + 1), uint32_t(3 * i + 2));
    }
    const glm::mat4 proj = glm::perspective(glm::radians(70.0f), float(W) / float(H), 0.1f, 50.0f);
    SerialScheduler sched;
    uint64_t expected = 0;
    for (SimdTarget t : kAllSimdTargets) {
        if (!simdTargetSupported(t)) continue;
        const GBuffer gb = test::renderDraws({textured, random.draw(CullMode::kNone)}, W, H, proj, sched, t);
        GBuffer copy = gb;
        const GBufferConstView v = copy.view();
        uint64_t h = test::kFnvBasis;
        for (const void* plane : {static_cast<const void*>(v.depth), static_cast<const void*>(v.normal),
                                  static_cast<const void*>(v.albedo), static_cast<const void*>(v.primId)})
            h = fnv1a(h, plane, size_t(W) * H * 4);
        if (expected == 0) expected = h;
        EXPECT_EQ(h, expected) << simdTargetName(t) << " differs from scalar";
        EXPECT_EQ(h, 0xb355045e85846549ull) << simdTargetName(t) << ": not the x86-64 bits (hash 0x" << std::hex << h << ")";
    }
}

}  // namespace
}  // namespace obscura
