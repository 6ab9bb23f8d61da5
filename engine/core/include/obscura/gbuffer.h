#pragma once
// The G-buffer: the only thing the rasterizer hands to post-fx.
//
// Layout: structure of arrays, one plane per attribute, row-major, row 0 at the
// top of the image, `stride` pixels between the starts of consecutive rows.
#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "obscura/detail/large_alloc.h"

namespace obscura {

//! primId value of a pixel no triangle covers.
inline constexpr uint32_t kNoPrimitive = 0xFFFFFFFFu;
//! Largest accepted width or height, in pixels (see the bit budget in rasterizer.h).
inline constexpr int kMaxImageSize = 16384;

//! Mutable view of caller- or renderer-owned G-buffer planes.
struct GBufferView {
    int width = 0;
    int height = 0;
    int stride = 0;             //!< pixels between row starts, >= width
    float* depth = nullptr;     //!< linear view-space depth (distance along -Z, world units); 0 = background
    uint32_t* normal = nullptr; //!< view-space unit normal, octahedral, two snorm16: x in bits 0-15, y in 16-31
    //! RGBA8, R in the low byte; RGB the base colour, sRGB-encoded; A the
    //! material's baked ambient occlusion (occlusion texture), 255 = none.
    uint32_t* albedo = nullptr;
    uint32_t* primId = nullptr; //!< global triangle index in submission order; kNoPrimitive = background
    //! Optional: edge coverage words (edge_coverage.h), written when non-null.
    uint32_t* coverage = nullptr;
    //! Optional material texels, written when non-null, and only for pixels of
    //! draws with that texture (others keep whatever they held): the emissive
    //! texture's RGBA8 (RGB sRGB-encoded), and the metallic-roughness texture's
    //! (linear; G roughness, B metallic, as glTF stores them).
    uint32_t* emissive = nullptr;
    uint32_t* metallicRoughness = nullptr;
};

//! Read-only view, as post-fx sees it.
struct GBufferConstView {
    int width = 0;
    int height = 0;
    int stride = 0;
    const float* depth = nullptr;
    const uint32_t* normal = nullptr;
    const uint32_t* albedo = nullptr;
    const uint32_t* primId = nullptr;
    const uint32_t* coverage = nullptr;
    const uint32_t* emissive = nullptr;
    const uint32_t* metallicRoughness = nullptr;

    GBufferConstView() = default;
    GBufferConstView(const GBufferView& v)  // NOLINT: implicit by design
        : width(v.width), height(v.height), stride(v.stride), depth(v.depth),
          normal(v.normal), albedo(v.albedo), primId(v.primId), coverage(v.coverage),
          emissive(v.emissive), metallicRoughness(v.metallicRoughness) {}
};

//! Owning G-buffer with tightly packed planes (stride == width). The coverage
//! and material texel planes are allocated on first use (withCoverage,
//! withMaterialTexels).
class GBuffer {
public:
    GBuffer() = default;
    GBuffer(int width, int height) { resize(width, height); }
    //! Reallocates only when the pixel count grows. Throws std::bad_alloc when
    //! that fails, and then keeps its old size (the planes hold at least it).
    void resize(int width, int height) {
        const size_t n = size_t(width) * size_t(height);
        mDepth.resize(n);
        mNormal.resize(n);
        mAlbedo.resize(n);
        mPrimId.resize(n);
        if (mWantCoverage) mCoverage.resize(n);
        if (mWantMaterialTexels) {
            mEmissive.resize(n);
            mMetallicRoughness.resize(n);
        }
        mWidth = width;
        mHeight = height;
    }
    int width() const { return mWidth; }
    int height() const { return mHeight; }
    //! Allocates the coverage plane (kept from then on). Throws std::bad_alloc like resize.
    void withCoverage() {
        mCoverage.resize(size_t(mWidth) * size_t(mHeight));
        mWantCoverage = true;  // only once the plane holds the size
    }
    bool hasCoverage() const { return mWantCoverage; }
    //! Allocates the emissive and metallic-roughness planes (kept from then on). Throws std::bad_alloc like resize.
    void withMaterialTexels() {
        mEmissive.resize(size_t(mWidth) * size_t(mHeight));
        mMetallicRoughness.resize(size_t(mWidth) * size_t(mHeight));
        mWantMaterialTexels = true;
    }
    bool hasMaterialTexels() const { return mWantMaterialTexels; }
    //! The planes; coverage is null until withCoverage, the material texels until withMaterialTexels.
    GBufferView view() {
        return {mWidth, mHeight, mWidth, mDepth.data(), mNormal.data(), mAlbedo.data(), mPrimId.data(),
                mWantCoverage ? mCoverage.data() : nullptr, mWantMaterialTexels ? mEmissive.data() : nullptr,
                mWantMaterialTexels ? mMetallicRoughness.data() : nullptr};
    }
    GBufferConstView view() const {
        GBufferConstView v;
        v.width = mWidth; v.height = mHeight; v.stride = mWidth;
        v.depth = mDepth.data(); v.normal = mNormal.data(); v.albedo = mAlbedo.data(); v.primId = mPrimId.data();
        v.coverage = mWantCoverage ? mCoverage.data() : nullptr;
        v.emissive = mWantMaterialTexels ? mEmissive.data() : nullptr;
        v.metallicRoughness = mWantMaterialTexels ? mMetallicRoughness.data() : nullptr;
        return v;
    }

private:
    int mWidth = 0, mHeight = 0;
    bool mWantCoverage = false, mWantMaterialTexels = false;
    std::vector<float, detail::LargeAllocator<float>> mDepth;
    std::vector<uint32_t, detail::LargeAllocator<uint32_t>> mNormal, mAlbedo, mPrimId, mCoverage, mEmissive, mMetallicRoughness;
};

// Octahedral normal encoding (Cigolle et al. 2014, "A Survey of Efficient
// Representations for Independent Unit Vectors", JCGT 3(2)), snorm16 per axis:
// worst-case angular error about 0.003 degrees.
inline uint32_t encodeOctahedral(glm::vec3 n) {
    const float l1 = std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z);
    if (!(l1 > 0.0f) || !std::isfinite(l1)) return 0;  // degenerate input: encodes +Z
    float u = n.x / l1, v = n.y / l1;
    if (n.z < 0.0f) {
        const float ou = u, ov = v;
        u = (1.0f - std::fabs(ov)) * (ou >= 0.0f ? 1.0f : -1.0f);
        v = (1.0f - std::fabs(ou)) * (ov >= 0.0f ? 1.0f : -1.0f);
    }
    const auto q = [](float x) {
        return uint32_t(uint16_t(int16_t(std::nearbyint(std::fmin(std::fmax(x, -1.0f), 1.0f) * 32767.0f))));
    };
    return q(u) | (q(v) << 16);
}

inline glm::vec3 decodeOctahedral(uint32_t packed) {
    const float u = float(int16_t(uint16_t(packed & 0xFFFFu))) / 32767.0f;
    const float v = float(int16_t(uint16_t(packed >> 16))) / 32767.0f;
    glm::vec3 n(u, v, 1.0f - std::fabs(u) - std::fabs(v));
    if (n.z < 0.0f) {
        const float ou = n.x, ov = n.y;
        n.x = (1.0f - std::fabs(ov)) * (ou >= 0.0f ? 1.0f : -1.0f);
        n.y = (1.0f - std::fabs(ou)) * (ov >= 0.0f ? 1.0f : -1.0f);
    }
    const float len = std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
    return n / len;
}

}  // namespace obscura
