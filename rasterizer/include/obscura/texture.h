#pragma once
// Textures the rasterizer samples at fragment time (base colour with alpha).
#include <cstdint>

namespace obscura {

enum class TextureWrap : uint8_t { kRepeat, kClampToEdge, kMirroredRepeat };

//! A borrowed RGBA8 mip chain (RGB sRGB-encoded unless `linear`, A linear; R in the low byte).
//! Level l is levelWidth[l] x levelHeight[l] texels at texels + levelOffset[l].
struct TextureView {
    static constexpr int kMaxLevels = 16;
    const uint32_t* texels = nullptr;
    int numLevels = 0;
    int levelWidth[kMaxLevels] = {};
    int levelHeight[kMaxLevels] = {};
    uint32_t levelOffset[kMaxLevels] = {};
    TextureWrap wrapS = TextureWrap::kRepeat;
    TextureWrap wrapT = TextureWrap::kRepeat;
    bool magNearest = false;  //!< magnification: nearest texel instead of bilinear
    bool minNearest = false;  //!< minification within a level: nearest texel
    bool mipmapped = true;    //!< use the mip chain (one level per triangle, from its texel-to-pixel ratio)
    bool linear = false;      //!< data, not colour (a normal map): RGB not sRGB-encoded
};

}  // namespace obscura
