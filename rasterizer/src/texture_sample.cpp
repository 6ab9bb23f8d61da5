#include "texture_sample.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "obscura/color.h"

namespace obscura::detail {
namespace {

// Built once, immutable afterwards.
struct Tables {
    std::array<float, 256> decode;
    std::array<uint32_t, 4097> encode;  // 32-bit entries: the vector lookups gather them
    Tables() {
        for (int i = 0; i < 256; ++i) decode[size_t(i)] = srgbToLinear(float(i) / 255.0f);
        for (int i = 0; i <= 4096; ++i) encode[size_t(i)] = uint32_t(std::lround(linearToSrgb(float(i) / 4096.0f) * 255.0f));
    }
};
const Tables& tables() {
    static const Tables t;
    return t;
}

}  // namespace

const float* textureDecodeTable() { return tables().decode.data(); }
const uint32_t* textureEncodeTable() { return tables().encode.data(); }

namespace {

int wrap(int i, int n, TextureWrap mode) {
    switch (mode) {
        case TextureWrap::kClampToEdge: return std::clamp(i, 0, n - 1);
        case TextureWrap::kMirroredRepeat: {
            const int period = 2 * n;
            int m = i % period;
            if (m < 0) m += period;
            return m < n ? m : period - 1 - m;
        }
        default: {
            int m = i % n;
            return m < 0 ? m + n : m;
        }
    }
}

// Non-finite or huge coordinates must not overflow the integer texel maths.
float sane(float x) { return std::isfinite(x) ? std::clamp(x, -1.0e6f, 1.0e6f) : 0.0f; }

}  // namespace

// Bilinear (or nearest) texel at (u, v) on mip level `lod` (rounded): RGB
// sRGB-decoded unless the texture is linear (then / 255), A / 255.
void sampleTexture(const TextureView& t, float u, float v, float lod, float rgba[4]) {
    const Tables& tab = tables();
    const int level = t.mipmapped ? std::clamp(int(lod + 0.5f), 0, t.numLevels - 1) : 0;
    const bool nearest = (lod > 0.0f && level > 0) ? t.minNearest : (lod <= 0.0f ? t.magNearest : t.minNearest);
    const int w = t.levelWidth[level], h = t.levelHeight[level];
    const uint32_t* texels = t.texels + t.levelOffset[level];
    const float x = sane(u) * float(w) - 0.5f, y = sane(v) * float(h) - 0.5f;
    for (int c = 0; c < 4; ++c) rgba[c] = 0.0f;
    auto accumulate = [&](int ix, int iy, float weight) {
        const uint32_t texel = texels[size_t(wrap(iy, h, t.wrapT)) * size_t(w) + size_t(wrap(ix, w, t.wrapS))];
        for (int c = 0; c < 3; ++c) {
            const uint32_t code = (texel >> (8 * c)) & 0xFF;
            rgba[c] += weight * (t.linear ? float(code) * (1.0f / 255.0f) : tab.decode[code]);
        }
        rgba[3] += weight * float(texel >> 24) * (1.0f / 255.0f);
    };
    if (nearest) {
        accumulate(int(std::floor(x + 0.5f)), int(std::floor(y + 0.5f)), 1.0f);
    } else {
        const float fx0 = std::floor(x), fy0 = std::floor(y);
        const int x0 = int(fx0), y0 = int(fy0);
        const float fx = x - fx0, fy = y - fy0;
        accumulate(x0, y0, (1 - fx) * (1 - fy));
        accumulate(x0 + 1, y0, fx * (1 - fy));
        accumulate(x0, y0 + 1, (1 - fx) * fy);
        accumulate(x0 + 1, y0 + 1, fx * fy);
    }
}

uint32_t sampleBaseColor(const DrawShading& s, float u, float v, float lod, const float* vertexColor, float occlusion, float* alpha) {
    const Tables& tab = tables();
    float rgba[4] = {1.0f, 1.0f, 1.0f, 1.0f};
    if (s.texture) sampleTexture(*s.texture, u, v, lod, rgba);
    // A vertex colour interpolated past its range (a sample outside the triangle) is clamped with the rest.
    const float one[4] = {1.0f, 1.0f, 1.0f, 1.0f};
    const float* vc = vertexColor ? vertexColor : one;
    uint32_t out = 0;
    for (int c = 0; c < 3; ++c) {
        const float lin = std::clamp(rgba[c] * s.factor[c] * sane(vc[c]), 0.0f, 1.0f);
        out |= tab.encode[size_t(lin * 4096.0f + 0.5f)] << (8 * c);
    }
    const float a = std::clamp(rgba[3] * s.factor[3] * sane(vc[3]), 0.0f, 1.0f);
    *alpha = a;
    return out | (uint32_t(std::lround(std::clamp(s.alphaToAlbedo ? a : occlusion, 0.0f, 1.0f) * 255.0f)) << 24);
}

uint32_t sampleTexel(const TextureView& t, float u, float v, float lod) {
    const Tables& tab = tables();
    float rgba[4];
    sampleTexture(t, u, v, lod, rgba);
    uint32_t out = 0;
    for (int c = 0; c < 3; ++c) {
        const float x = std::clamp(rgba[c], 0.0f, 1.0f);
        out |= (t.linear ? uint32_t(std::lround(x * 255.0f)) : tab.encode[size_t(x * 4096.0f + 0.5f)]) << (8 * c);
    }
    return out | (uint32_t(std::lround(std::clamp(rgba[3], 0.0f, 1.0f) * 255.0f)) << 24);
}

float sampleOcclusion(const DrawShading& s, float u, float v, float lod) {
    float texel[4];
    sampleTexture(*s.occlusionTexture, u, v, lod, texel);
    return std::clamp(1.0f + s.occlusionStrength * (texel[0] - 1.0f), 0.0f, 1.0f);
}

void mapNormal(const DrawShading& s, float u, float v, float lod, const float tangent[3], float sign, float normal[3]) {
    float texel[4];
    sampleTexture(*s.normalTexture, u, v, lod, texel);
    // Tangent-space normal: (2 c - 1) with x and y scaled (glTF normalTexture.scale).
    const float tx = (2.0f * texel[0] - 1.0f) * s.normalScale, ty = (2.0f * texel[1] - 1.0f) * s.normalScale, tz = 2.0f * texel[2] - 1.0f;
    float n[3] = {normal[0], normal[1], normal[2]};
    const float nLen = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(nLen > 0.0f) || !std::isfinite(nLen)) return;
    for (float& c : n) c /= nLen;
    // Gram-Schmidt: the tangent made orthogonal to the interpolated normal.
    const float tn = tangent[0] * n[0] + tangent[1] * n[1] + tangent[2] * n[2];
    float t[3] = {tangent[0] - n[0] * tn, tangent[1] - n[1] * tn, tangent[2] - n[2] * tn};
    const float tLen = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    if (!(tLen > 0.0f) || !std::isfinite(tLen)) return;  // a degenerate frame keeps the surface normal
    for (float& c : t) c /= tLen;
    const float b[3] = {sign * (n[1] * t[2] - n[2] * t[1]), sign * (n[2] * t[0] - n[0] * t[2]), sign * (n[0] * t[1] - n[1] * t[0])};
    for (int c = 0; c < 3; ++c) normal[c] = (tx * t[c] + ty * b[c]) + tz * n[c];
}

}  // namespace obscura::detail
