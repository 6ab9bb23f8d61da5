#pragma once
// Triangle set-up: clip, cull, snap and compute the planes the tile kernel and
// the resolve need. Deterministic (no FMA, fixed evaluation order). This is the
// scalar path (clipped triangles, and the reference of the batched
// SIMD set-up in setup_kernel.h, which must match it bit for bit).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "core/portable_math.h"
#include "fixed_point.h"
#include "obscura/rasterizer.h"

namespace obscura::detail {

//! Screen-space affine function f(x, y) = c + a*dx + b*dy, dx and dy measured
//! from the triangle's vertex 0. Evaluation order is fixed so that the SIMD and
//! the scalar paths produce the same bits.
struct Plane {
    float a, b, c;
};

//! Per-draw texturing state, owned by the rasterizer for the frame.
struct DrawShading {
    const TextureView* texture;  //!< base colour texture; null: vertex colours only
    float factor[4];             //!< base colour factor, linear RGBA
    float alphaCutoff;           //!< < 0: alpha ignored
    bool alphaToAlbedo;          //!< the texel's A is the alpha, not the occlusion (DrawCall::alphaToAlbedo)
    bool vertexColors;           //!< SetupTex::color holds the triangle's COLOR_0
    bool affine;                 //!< orthographic frame: attributes need no perspective divide
    const TextureView* normalTexture;  //!< tangent-space normal map (SetupTex::tangent, u2, v2), or null
    float normalScale;
    const TextureView* occlusionTexture;  //!< baked ambient occlusion (SetupTex::u3, v3), or null
    float occlusionStrength;
    const TextureView* emissiveTexture;           //!< SetupTex::u4, v4, or null
    const TextureView* metallicRoughnessTexture;  //!< SetupTex::u5, v5, or null
};

//! Kept to 128 bytes (two cache lines): set-up writes one per triangle and the
//! tiles read them back, so their size is memory traffic.
struct SetupTri {
    //! Leaves every field uninitialized: set-up writes each one straight into its
    //! slot (SetupSink::push), with neither a zeroing pass nor a copy.
    SetupTri() {}  // NOLINT(modernize-use-equals-default): "= default" would zero on value-initialization
    int32_t edgeA[3];   //!< edge i: E = A*px + B*py + q >= 0 inside (see fixed_point.h)
    int32_t edgeB[3];
    int64_t edgeQ[3];
    int16_t minX, minY, maxX, maxY;  //!< inclusive pixel bounds, clamped to the viewport (< 16384)
    float x0, y0;       //!< vertex 0 in pixels (snapped)
    Plane invW;         //!< 1/w: the depth key and the perspective divisor
    Plane nx, ny, nz;   //!< view-space normal divided by w (negated for back faces)
    uint32_t primId;
    uint32_t albedo;
    uint32_t tex;       //!< index of its SetupTex in the chunk, kNoTexture for constant albedo
    uint32_t flags;     //!< kSmallTriangle | kDirectShading
};

//! Unclipped extent < kSmallTrianglePixels (fixed_point.h) per axis: the
//! block-aligned windows of the bounding box are evaluated without block
//! classification.
inline constexpr uint32_t kSmallTriangle = 1u;
//! Unclipped extent < kDirectShadingPixels per axis: shaded by the visibility
//! pass as its fragments pass the depth test, not by the shading pass. Big
//! overlapping triangles stay on the shading pass: overdraw is what it saves.
inline constexpr uint32_t kDirectShading = 2u;
inline constexpr int kDirectShadingPixels = 64;

inline constexpr uint32_t kNoTexture = 0xFFFFFFFFu;

//! Bin entries: the triangle's index in its chunk, plus this bit when the
//! shading pass must shade it (triangles >= 64 px; smaller ones are shaded by the
//! visibility pass), so the shading pass skips those without loading them.
inline constexpr uint32_t kDeferredShading = 0x80000000u;
inline constexpr uint32_t kBinIndexMask = 0x7FFFFFFFu;

//! A tile's bin is a list of runs: `count` consecutive triangles of the chunk
//! from index first & kBinIndexMask on, all with first's kDeferredShading bit.
//! Neighbouring triangles of a mesh mostly fall in the same tile, so a run
//! holds ~15 triangles on the default scene at 1080p and ~90 on the 1-4 px
//! mesh: binning writes, and the tile kernels read, one entry per run, and the
//! kernels walk the set-up records in address order.
struct BinRun {
    uint32_t first;
    uint32_t count;
};
//! The tile field of a binCode: the index of the box's first tile (at most
//! 256 x 256 tiles: 16 bits), plus these bits when the box reaches into the
//! next tile column and/or row; or kMultiTile, which no such field equals, when
//! the box spans more than 2 x 2 tiles.
inline constexpr uint32_t kBinTileMask = 0xFFFFu;
inline constexpr uint32_t kSpansRight = 1u << 16;
inline constexpr uint32_t kSpansDown = 1u << 17;
inline constexpr uint32_t kMultiTile = kBinIndexMask;

//! What binning needs of a set-up triangle, computed by set-up while its box is
//! in registers (binning would otherwise read both cache lines of every
//! SetupTri back): the tiles its box touches when they are at most 2 x 2, or
//! kMultiTile, and its shading bit (so that binning reads only the first cache
//! line of a record that spans more tiles). A box of 2 or 4 tiles is binned
//! into each of them without an edge test: the tiles it misses (rare at that
//! size) reject it in the tile kernel.
inline uint32_t binCode(int minX, int minY, int maxX, int maxY, uint32_t flags, int tilesX) {
    const int tx0 = minX / kTile, ty0 = minY / kTile;
    const int spanX = maxX / kTile - tx0, spanY = maxY / kTile - ty0;
    const uint32_t shading = (flags & kDirectShading) ? 0u : kDeferredShading;
    if (spanX > 1 || spanY > 1) return kMultiTile | shading;
    return uint32_t(ty0 * tilesX + tx0) | (spanX ? kSpansRight : 0u) | (spanY ? kSpansDown : 0u) | shading;
}

//! Texturing data of a textured triangle, beside its SetupTri.
struct SetupTex {
    Plane u, v;                  //!< texture coordinates divided by w
    const DrawShading* shading;
    float lod;                   //!< mip level for the whole triangle
    Plane color[4];              //!< vertex colour (linear RGBA) divided by w, when shading->vertexColors
    // With shading->normalTexture: the view-space tangent and the normal
    // texture's coordinates, divided by w; the bitangent's sign (negated on back
    // faces, whose tangent and normal planes are negated: the whole frame flips);
    // the normal texture's mip level.
    Plane tangent[3];
    Plane u2, v2;
    float tangentSign;
    float lod2;
    Plane u3, v3;  //!< the occlusion texture's coordinates over w, with shading->occlusionTexture
    float lod3;
    Plane u4, v4;  //!< the emissive texture's, with shading->emissiveTexture
    float lod4;
    Plane u5, v5;  //!< the metallic-roughness texture's, with shading->metallicRoughnessTexture
    float lod5;
};

//! The mip level of a whole triangle: half log2 of texels per pixel, from its
//! texel and pixel areas (shared by both set-up paths, for the same bits).
inline float mipLevel(double texArea, double pixArea, const TextureView& tex) {
    const double lod = texArea > 0 && pixArea > 0 ? 0.5 * portable::log2(texArea / pixArea) : 0.0;
    return float(std::clamp(lod, 0.0, double(tex.numLevels - 1)));
}

struct ClipVertex {
    glm::vec4 pos;     //!< clip space
    glm::vec3 normal;  //!< view space
    glm::vec2 uv;
    glm::vec4 color{1.0f};  //!< vertex colour, linear RGBA
    glm::vec4 tangent{0.0f};  //!< view space xyz, bitangent sign w (normal-mapped draws)
    glm::vec2 uv2{0.0f};      //!< normal texture coordinates
    glm::vec2 uv3{0.0f};      //!< occlusion texture coordinates
    glm::vec2 uv4{0.0f};      //!< emissive texture coordinates
    glm::vec2 uv5{0.0f};      //!< metallic-roughness texture coordinates
};

struct ScreenVertex {
    int32_t X, Y;       //!< snapped, 24.8 fixed point
    float invW;
    glm::vec3 nOverW;
    glm::vec2 uvOverW;
    glm::vec4 colorOverW{0.0f};  //!< read for vertex-coloured draws only
    glm::vec3 tangentOverW{0.0f};  //!< normal-mapped draws only, as the next two
    glm::vec2 uv2OverW{0.0f};
    float tangentW = 1.0f;
    glm::vec2 uv3OverW{0.0f};  //!< occlusion-textured draws only
    glm::vec2 uv4OverW{0.0f};  //!< emissive-textured draws only
    glm::vec2 uv5OverW{0.0f};  //!< metallic-roughness-textured draws only
};

//! A transformed vertex: computed once per vertex, shared by its triangles.
//! Only what set-up reads for every triangle: the clip-space record that a
//! clipped triangle needs is recomputed from the draw's inputs (clipVertex in
//! rasterizer.cpp) with the same operations, since few triangles need it, and
//! texture coordinates / w live in an array of their own, written for textured
//! draws only. The vertex stage is bound by the stores of this array: 32
//! bytes, two per cache line, none straddling.
struct PostVertex {
    //! Initializes nothing: the vertex stage writes every field it reads back, and
    //! a zeroing resize would touch the whole array on one thread first.
    PostVertex() {}  // NOLINT(modernize-use-equals-default)
    int32_t X, Y;         //!< snapped, 24.8 fixed point; valid when needsClip == 0
    float invW;
    glm::vec3 nOverW;
    uint32_t outcode;     //!< bit per frustum plane the vertex is outside of
    uint32_t needsClip;   //!< outside a clip plane (w, near, far or guard band)

    ScreenVertex withUv(glm::vec2 uvOverW) const { return {X, Y, invW, nOverW, uvOverW}; }
};

struct ViewportParams {
    int width, height;
    int tilesX;            //!< tiles per row
    float guardX, guardY;  //!< guard band half-extent in NDC units (>= 1)
    //! Keep triangles that cover no pixel centre, boxed by the pixels they
    //! overlap: they make no fragment, but edge coverage samples them (a
    //! curved mesh's silhouette is mostly such slivers).
    bool keepCentreless;
    //! An orthographic projection (w = 1): the invW fields and planes hold the
    //! depth key 1.5 - z_ndc / 2 (in [1, 2], nearer larger, affine on screen),
    //! and attributes are interpolated without a perspective divide.
    bool orthographic;
};

ViewportParams makeViewport(int width, int height, bool keepCentreless = false);

//! Where set-up writes one chunk's triangles: its slice of the frame's arena
//! (one huge-page allocation for every chunk: a first frame faults in a few
//! pages instead of thousands), then, if clipping emits more triangles than the
//! chunk had (the slice holds one per input triangle), the chunk's own vector,
//! into which the slice is moved first so the triangles stay contiguous.
struct SetupSink {
    SetupTri* slice;
    uint32_t capacity;
    std::vector<SetupTri>* overflow;  //!< capacity kept across frames
    std::vector<SetupTex>* texs;      //!< capacity kept across frames
    std::vector<uint32_t>* binCodes;  //!< binCode per triangle, in order; capacity kept across frames
    uint32_t count = 0;

    SetupTri& push() {
        if (count < capacity) return slice[count++];
        if (count == capacity) overflow->assign(slice, slice + count);
        ++count;
        return overflow->emplace_back();
    }
    const SetupTri* data() const { return count <= capacity ? slice : overflow->data(); }
};

//! False when the triangle's box of pixel centres [minX, maxX] x [minY, maxY]
//! holds at most 2 x 2 of them and the triangle covers none (the raster's
//! inside test: every edge value A x + B y + Q >= 0); true otherwise. Set-up
//! drops such triangles: they make no fragment. They are most of a dense
//! mesh's sub-pixel triangles: on the default view at 1080p, 23k of the 174k
//! triangles set up covered no pixel centre, 18k of them in such a box.
inline bool coversACentreOfSmallBox(const int64_t* edgeA, const int64_t* edgeB, const int64_t* edgeQ, int minX, int minY, int maxX,
                                    int maxY) {
    if (maxX - minX > 1 || maxY - minY > 1) return true;
    for (int y = minY; y <= maxY; ++y)
        for (int x = minX; x <= maxX; ++x) {
            bool inside = true;
            for (int e = 0; e < 3; ++e) inside = inside && edgeQ[e] + edgeA[e] * x + edgeB[e] * y >= 0;
            if (inside) return true;
        }
    return false;
}

//! Replaces the vertex normal (flat shading) in the projected vertex.
void setFlatNormal(PostVertex* v, const glm::vec3& viewNormal);

//! Sets up one triangle whose vertices are counter-clockwise on screen (b and c
//! already swapped for a front face; `area` > 0 its doubled area in fixed
//! point) into `sink`, unless it covers no pixel centre.
void emitFacing(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c, bool backFacing, int64_t area, uint32_t primId,
                uint32_t albedo, const DrawShading* shading, const ViewportParams& vp, SetupSink& sink);

//! Culls (degenerate, facing) one unclipped triangle; passes the survivor to
//! emit(a, b, c, backFacing, area) counter-clockwise on screen, area > 0.
//! Inline: most triangles of a scene are culled here, without a call. V is a
//! ScreenVertex or a PostVertex.
template <class V, class Emit>
__attribute__((always_inline)) inline void cullTriangle(const V& a, const V& b, const V& c, CullMode cull, Emit&& emit) {
    // Doubled signed area in y-down screen space; front faces (CCW in NDC) are negative.
    const int64_t area = int64_t(b.X - a.X) * int64_t(c.Y - a.Y) - int64_t(b.Y - a.Y) * int64_t(c.X - a.X);
    if (area == 0) return;
    const bool backFacing = area > 0;
    if ((cull == CullMode::kBack && backFacing) || (cull == CullMode::kFront && !backFacing)) return;
    if (backFacing) {
        emit(a, b, c, true, area);
    } else {
        emit(a, c, b, false, -area);
    }
}

//! The first / last pixel whose centre (x + 0.5) is >= / <= v (1/256 pixel):
//! ceil and floor of (v - 128) / 256, an arithmetic shift being the floor.
inline int32_t firstCentre(int32_t v) { return int32_t((int64_t(v) - kSubpixelScale / 2 + kSubpixelScale - 1) >> kSubpixelBits); }
inline int32_t lastCentre(int32_t v) { return int32_t((int64_t(v) - kSubpixelScale / 2) >> kSubpixelBits); }

//! Whether the box of the vertices holds a pixel centre; a triangle whose box
//! holds none covers none.
template <class V>
inline bool boxHoldsACentre(const V& a, const V& b, const V& c) {
    return firstCentre(std::min({a.X, b.X, c.X})) <= lastCentre(std::max({a.X, b.X, c.X})) &&
           firstCentre(std::min({a.Y, b.Y, c.Y})) <= lastCentre(std::max({a.Y, b.Y, c.Y}));
}

//! Culls and sets up one unclipped triangle with emitFacing.
inline void emitTriangle(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c, CullMode cull, uint32_t primId,
                         uint32_t albedo, const DrawShading* shading, const ViewportParams& vp, SetupSink& sink) {
    cullTriangle(a, b, c, cull, [&](const ScreenVertex& p, const ScreenVertex& q, const ScreenVertex& r, bool back, int64_t area) {
        emitFacing(p, q, r, back, area, primId, albedo, shading, vp, sink);
    });
}

//! Clips, culls and sets up one triangle; appends 0..8 triangles to `sink`.
void setupClippedTriangle(const ClipVertex& v0, const ClipVertex& v1, const ClipVertex& v2, CullMode cull, uint32_t primId,
                          uint32_t albedo, const DrawShading* shading, const ViewportParams& vp, SetupSink& sink);

}  // namespace obscura::detail
