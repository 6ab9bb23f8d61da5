// Texturing: nearest and bilinear lookups against values computed here from the
// texel array, perspective-correct uv, wrap modes, and alpha masking.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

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
