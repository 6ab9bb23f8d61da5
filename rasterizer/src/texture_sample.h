#pragma once
// Scalar texture sampling for textured fragments: deterministic (table-driven
// sRGB conversion, fixed evaluation order), identical on every SIMD target.
#include <cstdint>

#include "setup.h"

namespace obscura::detail {

//! Samples s.texture (when there is one) at (u, v) on mip level `lod`
//! (rounded), bilinear in linear space unless the sampler asks for nearest,
//! multiplies by the factor and by `vertexColor` (linear RGBA) and returns
//! RGB8 (sRGB-encoded) with `occlusion` (in [0, 1]; with s.alphaToAlbedo the
//! alpha) as A. *alpha gets the linear alpha (for the alpha test).
uint32_t sampleBaseColor(const DrawShading& s, float u, float v, float lod, const float* vertexColor, float occlusion, float* alpha);

//! The tables sampleBaseColor uses: sRGB code -> linear (256), and linear x
//! 4096 (rounded down after + 1/2) -> sRGB code (4097, 32-bit entries).
const float* textureDecodeTable();
const uint32_t* textureEncodeTable();

//! t's filtered texel at (u, v) as RGBA8, encoded as the texture is (RGB sRGB
//! unless t is linear; A linear), for the G-buffer's material texel planes.
uint32_t sampleTexel(const TextureView& t, float u, float v, float lod);

//! s.occlusionTexture's occlusion at (u, v): 1 + strength (R - 1), clamped to [0, 1].
float sampleOcclusion(const DrawShading& s, float u, float v, float lod);

//! Replaces `normal` (view space, any length) by s.normalTexture's normal at
//! (u, v), in the frame of the tangent (view space, made orthogonal to the
//! normal) and the bitangent sign x cross(normal, tangent); not normalized
//! (the G-buffer encode normalizes). A degenerate frame leaves it as it is.
void mapNormal(const DrawShading& s, float u, float v, float lod, const float tangent[3], float sign, float normal[3]);

}  // namespace obscura::detail
