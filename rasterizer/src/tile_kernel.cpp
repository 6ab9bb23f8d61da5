// Tile rasterization kernels: written once, compiled for every Highway target.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "tile_kernel.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/cache_control.h>
#include <hwy/highway.h>

#include <algorithm>
#include <cstring>

#include "texture_sample.h"
#include "tile_kernel.h"

HWY_BEFORE_NAMESPACE();
namespace obscura::detail {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Tile planes are block-linear: each 8x8 block is 64 consecutive pixels, row
// by row, so a vector of up to 16 lanes covers whole block rows (two rows on
// AVX-512, one on AVX2, half a row on 128-bit targets) with one aligned load.
using DI = hn::CappedTag<int32_t, 16>;
using DF = hn::CappedTag<float, 16>;
using DU = hn::CappedTag<uint32_t, 16>;

constexpr size_t kBlockPixels = size_t(kBlock) * kBlock;

//! Offset of tile-local pixel (lx, ly) in a block-linear tile plane.
HWY_INLINE size_t tileOffset(int lx, int ly) {
    // Unsigned: lx, ly >= 0, and signed / and % would cost a sign fix-up each.
    const uint32_t x = uint32_t(lx), y = uint32_t(ly), b = uint32_t(kBlock);
    return size_t((y / b) * uint32_t(kBlocksPerTile) + x / b) * kBlockPixels + size_t(y % b) * b + size_t(x % b);
}

//! Where each lane sits in its block: column (0..7) and row within the group
//! of block rows one vector covers (lanes / 8 rows when a vector holds >= 8).
// The counts are compile-time constants (x86 and EMU128 vectors have a fixed
// size), so the window loops unroll and their per-column edge values and plane
// parts stay in registers: with run-time counts they lived on the stack, and
// each row step was a store and reload.
static_assert(!HWY_HAVE_SCALABLE, "LaneLayout assumes vectors of a size known at compile time");
struct LaneLayout {
    static constexpr size_t lanes = hn::MaxLanes(DI());                                          // N
    static constexpr int rowsPerVector = lanes >= size_t(kBlock) ? int(lanes) / kBlock : 1;      // R = max(1, N / 8)
    static constexpr size_t vectorsPerRow = lanes >= size_t(kBlock) ? 1 : size_t(kBlock) / lanes; // max(1, 8 / N)
    hn::Vec<DI> col, row;
    LaneLayout() {
        const DI di;
        const auto iota = hn::Iota(di, 0);
        col = lanes >= size_t(kBlock) ? hn::And(iota, hn::Set(di, kBlock - 1)) : iota;
        row = lanes >= size_t(kBlock) ? hn::ShiftRight<3>(iota) : hn::Zero(di);
    }
};

// The three edges of a window, always all three so the loops unroll into
// registers: an edge that does not cross the window is replaced by the
// constant 0 (A = B = 0), which never fails the inside test.
struct EdgeRows {
    int32_t rowStart[3];  // edge value at (window x, current row)
    int32_t stepX[3];
    int32_t stepY[3];
};

// ConvertTo for floats that hold integers of magnitude below 2^22 (results of
// Floor on bounded values): adding 1.5 * 2^23 puts the integer in the low
// mantissa bits exactly. The same values, without ConvertTo's overflow fix-up.
template <class D>
HWY_INLINE hn::Vec<hn::RebindToSigned<D>> integralToInt(D d, hn::Vec<D> x) {
    const hn::RebindToSigned<D> di;
    return hn::Sub(hn::BitCast(di, hn::Add(x, hn::Set(d, 12582912.0f))), hn::Set(di, 0x4B400000));
}

// Octahedral encoding (gbuffer.h) of an unnormalized normal: the L1
// normalization makes the length irrelevant. Rounding is floor(x + 0.5) on
// every target (NearestInt's emulated path rounds differently in rare ties).
template <class D, class V>
HWY_INLINE hn::Vec<hn::RebindToUnsigned<D>> encodeNormal(D df, V nx, V ny, V nz) {
    const hn::RebindToUnsigned<D> du;
    const auto zero = hn::Zero(df), one = hn::Set(df, 1.0f);
    const auto l1 = hn::Add(hn::Add(hn::Abs(nx), hn::Abs(ny)), hn::Abs(nz));
    const auto valid = l1 > zero;
    const auto inv = hn::Div(one, hn::IfThenElse(valid, l1, one));
    auto u = hn::Mul(nx, inv), v = hn::Mul(ny, inv);
    const auto lower = nz < zero;
    if (!hn::AllFalse(df, lower)) {  // visible surfaces mostly face the camera (nz >= 0): no fold
        const auto signU = hn::IfThenElse(u >= zero, one, hn::Neg(one));
        const auto signV = hn::IfThenElse(v >= zero, one, hn::Neg(one));
        const auto foldU = hn::Mul(hn::Sub(one, hn::Abs(v)), signU);
        const auto foldV = hn::Mul(hn::Sub(one, hn::Abs(u)), signV);
        u = hn::IfThenElse(lower, foldU, u);
        v = hn::IfThenElse(lower, foldV, v);
    }
    const auto scale = hn::Set(df, 32767.0f), half = hn::Set(df, 0.5f);
    const auto qu = integralToInt(df, hn::Floor(hn::Add(hn::Mul(hn::Min(hn::Max(u, hn::Neg(one)), one), scale), half)));
    const auto qv = integralToInt(df, hn::Floor(hn::Add(hn::Mul(hn::Min(hn::Max(v, hn::Neg(one)), one), scale), half)));
    const auto packed = hn::Or(hn::And(hn::BitCast(du, qu), hn::Set(du, 0xFFFFu)), hn::ShiftLeft<16>(hn::BitCast(du, qv)));
    return hn::IfThenElseZero(hn::RebindMask(du, valid), packed);
}

// w, from the invW plane's value, for the attributes over w: 1 in an
// orthographic frame (the plane holds the depth key there).
HWY_INLINE hn::Vec<DF> perspectiveW(const SetupTex& x, hn::Vec<DF> invW) {
    const DF df;
    return x.shading->affine ? hn::Set(df, 1.0f) : hn::Div(hn::Set(df, 1.0f), invW);
}

// i mod n in [0, n) for |i| < 2^23 (exact in float): the float quotient's
// floor is off by at most one, which the corrections take back.
HWY_INLINE hn::Vec<DI> modLanes(hn::Vec<DI> i, int n) {
    const DI di;
    const DF df;
    const auto nv = hn::Set(di, n), zero = hn::Zero(di);
    const auto q = hn::ConvertTo(di, hn::Floor(hn::Div(hn::ConvertTo(df, i), hn::Set(df, float(n)))));
    auto m = hn::Sub(i, hn::Mul(q, nv));
    m = hn::IfThenElse(m < zero, hn::Add(m, nv), m);
    return hn::IfThenElse(m < nv, m, hn::Sub(m, nv));
}

// A wrapped texel coordinate, as texture_sample.cpp's wrap.
HWY_INLINE hn::Vec<DI> wrapLanes(hn::Vec<DI> i, int n, TextureWrap mode) {
    const DI di;
    if (mode == TextureWrap::kClampToEdge) return hn::Min(hn::Max(i, hn::Zero(di)), hn::Set(di, n - 1));
    if (mode == TextureWrap::kRepeat) return modLanes(i, n);
    const auto m = modLanes(i, 2 * n);
    return hn::IfThenElse(m < hn::Set(di, n), m, hn::Sub(hn::Set(di, 2 * n - 1), m));
}

// sampleBaseColor for a vector of lanes, with its operations in its order (the
// same bits), for a triangle with a base colour texture only. False where that
// cannot hold, coordinates beyond 2^22 texels (modLanes' range, with the
// bilinear neighbour); the scalar lookups run.
HWY_INLINE bool sampleBaseColorLanes(const SetupTex& x, hn::Vec<DF> u, hn::Vec<DF> v, hn::Mask<DU> active, hn::Vec<DU>* colour,
                                     hn::Mask<DU>* alphaPass) {
    const DF df;
    const DI di;
    const DU du;
    const DrawShading& s = *x.shading;
    const TextureView& t = *s.texture;
    const float lod = x.lod;
    const int level = t.mipmapped ? std::clamp(int(lod + 0.5f), 0, t.numLevels - 1) : 0;
    const bool nearest = (lod > 0.0f && level > 0) ? t.minNearest : (lod <= 0.0f ? t.magNearest : t.minNearest);
    const int w = t.levelWidth[level], h = t.levelHeight[level];
    // sane(): non-finite to 0, else clamped to +-1e6.
    const auto limit = hn::Set(df, 1.0e6f);
    auto sane = [&](hn::Vec<DF> a) {
        const auto finite = hn::IsFinite(a);
        return hn::IfThenElseZero(finite, hn::Min(hn::Max(a, hn::Neg(limit)), limit));
    };
    const auto half = hn::Set(df, 0.5f), one = hn::Set(df, 1.0f), zero = hn::Zero(df);
    const auto xs = hn::Sub(hn::Mul(sane(u), hn::Set(df, float(w))), half);
    const auto ys = hn::Sub(hn::Mul(sane(v), hn::Set(df, float(h))), half);
    const auto reach = hn::Set(df, 4194304.0f);
    if (!hn::AllTrue(df, hn::And(hn::Lt(hn::Abs(xs), reach), hn::Lt(hn::Abs(ys), reach)))) return false;
    const uint32_t* texels = t.texels + t.levelOffset[level];
    const float* decode = textureDecodeTable();
    const auto mask8 = hn::Set(di, 0xFF);
    hn::Vec<DF> rgba[4];
    bool first = true;
    auto accumulate = [&](hn::Vec<DI> ix, hn::Vec<DI> iy, hn::Vec<DF> weight) {
        const auto index = hn::Add(hn::Mul(wrapLanes(iy, h, t.wrapT), hn::Set(di, w)), wrapLanes(ix, w, t.wrapS));
        const auto texel = hn::GatherIndex(di, reinterpret_cast<const int32_t*>(texels), index);  // every lane's index is wrapped into the level
        for (int c = 0; c < 3; ++c) {
            const auto term = hn::Mul(weight, hn::GatherIndex(df, decode, hn::And(hn::ShiftRightSame(texel, 8 * c), mask8)));
            rgba[c] = first ? term : hn::Add(rgba[c], term);
        }
        const auto a = hn::ConvertTo(df, hn::BitCast(di, hn::ShiftRight<24>(hn::BitCast(du, texel))));
        const auto term = hn::Mul(hn::Mul(weight, a), hn::Set(df, 1.0f / 255.0f));
        rgba[3] = first ? term : hn::Add(rgba[3], term);
        first = false;
    };
    if (nearest) {
        accumulate(hn::ConvertTo(di, hn::Floor(hn::Add(xs, half))), hn::ConvertTo(di, hn::Floor(hn::Add(ys, half))), one);
    } else {
        const auto fx0 = hn::Floor(xs), fy0 = hn::Floor(ys);
        const auto x0 = hn::ConvertTo(di, fx0), y0 = hn::ConvertTo(di, fy0);
        const auto fx = hn::Sub(xs, fx0), fy = hn::Sub(ys, fy0);
        const auto x1 = hn::Add(x0, hn::Set(di, 1)), y1 = hn::Add(y0, hn::Set(di, 1));
        accumulate(x0, y0, hn::Mul(hn::Sub(one, fx), hn::Sub(one, fy)));
        accumulate(x1, y0, hn::Mul(fx, hn::Sub(one, fy)));
        accumulate(x0, y1, hn::Mul(hn::Sub(one, fx), fy));
        accumulate(x1, y1, hn::Mul(fx, fy));
    }
    const uint32_t* encode = textureEncodeTable();
    auto out = hn::Set(du, 0xFF000000u);  // no occlusion texture: alpha 255
    for (int c = 0; c < 3; ++c) {
        // (rgba x factor) x 1: the vertex colour's factor, as sampleBaseColor multiplies it.
        const auto lin = hn::Min(hn::Max(hn::Mul(hn::Mul(rgba[c], hn::Set(df, s.factor[c])), one), zero), one);
        const auto code = hn::GatherIndex(du, encode, hn::ConvertTo(di, hn::Add(hn::Mul(lin, hn::Set(df, 4096.0f)), half)));
        out = hn::Or(out, hn::ShiftLeftSame(code, 8 * c));
    }
    if (alphaPass) {
        const auto a = hn::Min(hn::Max(hn::Mul(hn::Mul(rgba[3], hn::Set(df, s.factor[3])), one), zero), one);
        *alphaPass = hn::And(active, hn::RebindMask(du, hn::Not(hn::Lt(a, hn::Set(df, s.alphaCutoff)))));
    }
    *colour = hn::IfThenElseZero(active, out);
    return true;
}

// Texture and vertex colour lookups for the active lanes: a plain base colour
// texture by sampleBaseColorLanes, the rest per lane in scalar code; either way
// every target gets the same bits. (dx, dy): the lanes' offsets from the
// triangle's vertex 0, w their 1/(1/w), for the per-vertex planes. Returns the
// texels; with `alphaPass`, also the lanes whose alpha reaches the cutoff. With
// `normal` (the lanes' interpolated normals, x y z) and a normal texture, also
// replaces the normals by the mapped ones.
// Out of line: the per-lane calls dwarf a call, and inlined it grew the
// untextured windows' code and slowed them.
HWY_NOINLINE hn::Vec<DU> sampleLanes(const SetupTex& x, hn::Vec<DF> u, hn::Vec<DF> v, hn::Vec<DF> dx, hn::Vec<DF> dy, hn::Vec<DF> w,
                                   hn::Mask<DU> active, hn::Mask<DU>* alphaPass = nullptr, hn::Vec<DF>* normal = nullptr,
                                   hn::Vec<DU>* materialTexels = nullptr) {
    const DF df;
    const DU du;
    constexpr size_t kMaxLanes = 16;
    const size_t N = hn::Lanes(du);
    alignas(64) float us[kMaxLanes], vs[kMaxLanes], dxs[kMaxLanes], dys[kMaxLanes], ws[kMaxLanes], ns[3][kMaxLanes];
    alignas(64) uint32_t alive[kMaxLanes], texel[kMaxLanes], emission[kMaxLanes], metalRough[kMaxLanes];
    hn::Store(u, df, us);
    hn::Store(v, df, vs);
    const bool coloured = x.shading->vertexColors;
    const bool mapped = normal && x.shading->normalTexture;
    const bool occluded = x.shading->occlusionTexture != nullptr;
    const bool emissive = materialTexels && x.shading->emissiveTexture;
    const bool metallicRoughness = materialTexels && x.shading->metallicRoughnessTexture;
    if (!coloured && !mapped && !occluded && !emissive && !metallicRoughness && !x.shading->alphaToAlbedo && x.shading->texture) {
        hn::Vec<DU> colour;
        if (sampleBaseColorLanes(x, u, v, active, &colour, alphaPass)) return colour;
    }
    if (mapped)
        for (int k = 0; k < 3; ++k) hn::Store(normal[k], df, ns[k]);
    hn::Store(dx, df, dxs);
    hn::Store(dy, df, dys);
    hn::Store(w, df, ws);
    hn::Store(hn::IfThenElseZero(active, hn::Set(du, 1u)), du, alive);
    for (size_t l = 0; l < N; ++l) {
        texel[l] = emission[l] = metalRough[l] = 0;
        if (!alive[l]) continue;
        float alpha = 1.0f;
        // An attribute at the lane: the planes' evaluation order of the vector lanes, (c + a dx) + b dy, times w.
        auto at = [&](const Plane& p) { return ((p.c + p.a * dxs[l]) + p.b * dys[l]) * ws[l]; };
        float color[4];
        if (coloured)
            for (int k = 0; k < 4; ++k) color[k] = at(x.color[k]);
        const float occlusion = occluded ? sampleOcclusion(*x.shading, at(x.u3), at(x.v3), x.lod3) : 1.0f;
        texel[l] = sampleBaseColor(*x.shading, us[l], vs[l], x.lod, coloured ? color : nullptr, occlusion, &alpha);
        if (alpha < x.shading->alphaCutoff) alive[l] = 0;
        if (mapped) {
            const float tangent[3] = {at(x.tangent[0]), at(x.tangent[1]), at(x.tangent[2])};
            float n[3] = {ns[0][l], ns[1][l], ns[2][l]};
            mapNormal(*x.shading, at(x.u2), at(x.v2), x.lod2, tangent, x.tangentSign, n);
            for (int k = 0; k < 3; ++k) ns[k][l] = n[k];
        }
        if (emissive) emission[l] = sampleTexel(*x.shading->emissiveTexture, at(x.u4), at(x.v4), x.lod4);
        if (metallicRoughness) metalRough[l] = sampleTexel(*x.shading->metallicRoughnessTexture, at(x.u5), at(x.v5), x.lod5);
    }
    if (emissive) materialTexels[0] = hn::Load(du, emission);
    if (metallicRoughness) materialTexels[1] = hn::Load(du, metalRough);
    if (mapped)
        for (int k = 0; k < 3; ++k) normal[k] = hn::Load(df, ns[k]);
    if (alphaPass) *alphaPass = hn::Ne(hn::Load(du, alive), hn::Zero(du));
    return hn::Load(du, texel);
}

// A textured vector's albedo (and mapped normals), its emissive and
// metallic-roughness texels stored for the lanes of `mask` at tile offset `off`.
HWY_INLINE hn::Vec<DU> shadeTexturedLanes(const SetupTex& x, hn::Vec<DF> u, hn::Vec<DF> v, hn::Vec<DF> dx, hn::Vec<DF> dy, hn::Vec<DF> w,
                                          hn::Mask<DU> mask, hn::Vec<DF>* normal, const TileBuffer& tile, size_t off) {
    const DU du;
    hn::Vec<DU> texels[2] = {hn::Zero(du), hn::Zero(du)};
    const auto albedo = sampleLanes(x, u, v, dx, dy, w, mask, nullptr, normal, texels);
    if (x.shading->emissiveTexture) hn::BlendedStore(texels[0], mask, du, tile.emissive + off);
    if (x.shading->metallicRoughnessTexture) hn::BlendedStore(texels[1], mask, du, tile.metallicRoughness + off);
    return albedo;
}

// Depth test, then attribute writes, for the pixels of rows [ly, ly + rows)
// of the block column at tile-local lx (a multiple of 8); the rows may span two
// blocks (small triangles). Vectors cover groups of whole block rows aligned to
// the group size, so lanes of rows outside the range are masked off.
// kTestEdges = false: the window is inside the triangle. kBlocks = 2: the
// window is two block columns wide (lx and lx + 8), walked in one row loop:
// small triangles' loop exits are mispredicted branches, one per row loop.
// kUnmaskedRows: lanes of rows outside [ly, ly + rows) need no mask, since every
// edge is tested there (small triangles: the rows beside the window's lie
// outside the bounding box) or there are no such lanes (whole vector groups).
// One function on purpose: its variants are template arguments of one body, and
// the edge and plane vectors stay in registers over the window's rows.
template <bool kTestEdges, bool kTrackWinners, bool kTextured, int kBlocks = 1, bool kUnmaskedRows = false>
HWY_INLINE void shadeWindow(const SetupTri& t, const SetupTex* x, uint32_t seq, int tileX, int tileY, int lx, int ly, int rows,
                            const EdgeRows& edges, TileBuffer tile) {
    const DI di;
    const DF df;
    const DU du;
    using VF = hn::Vec<DF>;
    using VI = hn::Vec<DI>;
    constexpr int kPlanes = kTextured ? 6 : 4;
    const LaneLayout L;
    constexpr size_t N = LaneLayout::lanes;
    constexpr int R = LaneLayout::rowsPerVector;
    const auto zeroI = hn::Zero(di);
    const int firstGroup = ly & ~(R - 1), lastRow = ly + rows - 1;

    // Loop-invariant parts, hoisted out of the row loop. The evaluation order of
    // each plane stays (c + a*dx) + b*dy on every target.
    const Plane* planes[6] = {&t.invW, &t.nx, &t.ny, &t.nz, kTextured ? &x->u : &t.invW, kTextured ? &x->v : &t.invW};
    // Column c: block c / vectorsPerRow of the window, vector c % vectorsPerRow in it.
    constexpr size_t numCols = LaneLayout::vectorsPerRow * size_t(kBlocks);
    auto colX = [&](size_t c) { return int32_t((c / L.vectorsPerRow) * size_t(kBlock) + (c % L.vectorsPerRow) * N); };
    auto colOffset = [&](size_t c) { return (c / L.vectorsPerRow) * kBlockPixels + (c % L.vectorsPerRow) * N; };
    VF colPart[kPlanes][numCols];
    // A column's offsets from vertex 0, recomputed for the vertex colour planes of textured lanes.
    auto dxOf = [&](size_t c) {
        const auto px = hn::Add(hn::Set(di, tileX + lx), hn::Add(L.col, hn::Set(di, colX(c))));
        return hn::Sub(hn::Add(hn::ConvertTo(df, px), hn::Set(df, 0.5f)), hn::Set(df, t.x0));
    };
    VI edge[3][numCols];
    for (size_t col = 0; col < numCols; ++col) {
        const auto laneCol = hn::Add(L.col, hn::Set(di, colX(col)));
        const auto px = hn::Add(hn::Set(di, tileX + lx), laneCol);
        const auto dx = hn::Sub(hn::Add(hn::ConvertTo(df, px), hn::Set(df, 0.5f)), hn::Set(df, t.x0));
        for (int p = 0; p < kPlanes; ++p)
            colPart[p][col] = hn::Add(hn::Set(df, planes[p]->c), hn::Mul(hn::Set(df, planes[p]->a), dx));
        if constexpr (kTestEdges) {
            // Values at the first group's rows: the origin is (lx, ly).
            const auto laneRow = hn::Add(L.row, hn::Set(di, firstGroup - ly));
            for (int k = 0; k < 3; ++k)
                edge[k][col] = hn::Add(hn::Add(hn::Set(di, edges.rowStart[k]), hn::Mul(hn::Set(di, edges.stepX[k]), laneCol)),
                                       hn::Mul(hn::Set(di, edges.stepY[k]), laneRow));
        }
    }
    VI edgeStepY[3];
    if constexpr (kTestEdges) {
        for (int k = 0; k < 3; ++k) edgeStepY[k] = hn::Set(di, edges.stepY[k] * R);
    }
    const auto seqV = hn::Set(du, seq);
    const bool alphaTested = kTextured && x->shading->alphaCutoff >= 0.0f;
    const bool direct = (t.flags & kDirectShading) != 0;
    // Skipping vectors no lane of which passes is a branch the small triangles of a
    // real scene mispredict: storing through an empty mask is cheaper. The
    // tiny-triangles case (empty vectors common and predictable), the shading
    // pass and textured triangles keep the test (their lanes cost more).
    const bool skipEmpty = kTextured || kTrackWinners || (t.maxX - t.minX < 4 && t.maxY - t.minY < 4);
    const auto primIdV = hn::Set(du, t.primId), albedoV = hn::Set(du, t.albedo);
    VF planeB[kPlanes];
    for (int p = 0; p < kPlanes; ++p) planeB[p] = hn::Set(df, planes[p]->b);

    // dy = (pixel row + 1/2) - y0 is exact in float (multiples of 1/256 below 2^16
    // in magnitude: 24 bits), so stepping it by R gives the bits of computing it.
    auto dy = hn::Sub(hn::Add(hn::ConvertTo(df, hn::Add(L.row, hn::Set(di, tileY + firstGroup))), hn::Set(df, 0.5f)), hn::Set(df, t.y0));
    const auto dyStep = hn::Set(df, float(R));
    for (int gy = firstGroup; gy <= lastRow; gy += R, dy = hn::Add(dy, dyStep)) {
        const size_t groupOffset = tileOffset(lx, gy);
        const auto laneY = hn::Add(L.row, hn::Set(di, gy));
        // Lanes of rows outside [ly, lastRow] (only when a vector spans rows). When
        // all three edges are tested (small triangles) they need no mask: such rows
        // lie outside the triangle's bounding box (ly > 0 only where the box
        // starts, lastRow < kTile - 1 only where it ends), so no lane of them is inside
        // all three edges. A block's window drops the edges that do not cross its
        // rows, which may cross the rows beside them.
        const auto rowsValid = hn::RebindMask(df, hn::And(laneY > hn::Set(di, ly - 1), laneY < hn::Set(di, lastRow + 1)));
        for (size_t col = 0; col < numCols; ++col) {
            const size_t off = groupOffset + colOffset(col);
            auto eval = [&](int p) { return hn::Add(colPart[p][col], hn::Mul(planeB[p], dy)); };
            const auto z = eval(0);
            float* depthPtr = tile.invW + off;
            const auto oldZ = hn::Load(df, depthPtr);
            auto pass = z > oldZ;
            if (R > 1 && !kUnmaskedRows) pass = hn::And(pass, rowsValid);
            if constexpr (kTestEdges) {
                const auto any = hn::Or(hn::Or(edge[0][col], edge[1][col]), edge[2][col]);
                pass = hn::AndNot(hn::RebindMask(df, any < zeroI), pass);
            }
            if (skipEmpty && hn::AllFalse(df, pass)) continue;
            if (alphaTested) {
                // Alpha-masked texture: the mask decides coverage, so it is sampled here.
                const auto w = perspectiveW(*x, z);
                hn::Mask<DU> alphaPass;
                (void)sampleLanes(*x, hn::Mul(eval(4), w), hn::Mul(eval(5), w), dxOf(col), dy, w, hn::RebindMask(du, pass), &alphaPass);
                pass = hn::RebindMask(df, alphaPass);
                if (hn::AllFalse(df, pass)) continue;
            }
            const auto passU = hn::RebindMask(du, pass);
            hn::Store(hn::IfThenElse(pass, z, oldZ), df, depthPtr);
            if constexpr (kTrackWinners) hn::BlendedStore(seqV, passU, du, tile.winner + off);
            if (!kTrackWinners || direct) {
                // Triangles under 64 px are shaded right away: re-scanning their windows in
                // the shading pass costs more than their overdraw. A later winner over
                // these pixels writes its own attributes, in either pass.
                auto albedo = albedoV;
                VF normal[3] = {eval(1), eval(2), eval(3)};
                if constexpr (kTextured) {
                    const auto w = perspectiveW(*x, z);
                    albedo = shadeTexturedLanes(*x, hn::Mul(eval(4), w), hn::Mul(eval(5), w), dxOf(col), dy, w, passU, normal, tile, off);
                }
                // The normal is stored as three floats and encoded in the resolve:
                // encoding here would divide on every passing vector, overdraw included.
                hn::BlendedStore(primIdV, passU, du, tile.primId + off);
                hn::BlendedStore(albedo, passU, du, tile.albedo + off);
                hn::BlendedStore(normal[0], pass, df, tile.normalX + off);
                hn::BlendedStore(normal[1], pass, df, tile.normalY + off);
                hn::BlendedStore(normal[2], pass, df, tile.normalZ + off);
            }
        }
        if constexpr (kTestEdges) {
            for (int k = 0; k < 3; ++k)
                for (size_t col = 0; col < numCols; ++col) edge[k][col] = hn::Add(edge[k][col], edgeStepY[k]);
        }
    }
}

// Both kinds inline.
template <bool kTestEdges, bool kTrackWinners, int kBlocks = 1, bool kUnmaskedRows = false>
HWY_INLINE void shadeWindowAny(const SetupTri& t, const SetupTex* x, uint32_t seq, int tileX, int tileY, int lx, int ly, int rows,
                               const EdgeRows& edges, TileBuffer tile) {
    if (x) {
        shadeWindow<kTestEdges, kTrackWinners, true, kBlocks, kUnmaskedRows>(t, x, seq, tileX, tileY, lx, ly, rows, edges, tile);
    } else {
        shadeWindow<kTestEdges, kTrackWinners, false, kBlocks, kUnmaskedRows>(t, x, seq, tileX, tileY, lx, ly, rows, edges, tile);
    }
}

// Edge values are int64 at the window origin; for edges crossing the window
// they are < 2^29 in magnitude (fixed_point.h), so the narrowing is exact.
inline void prepareEdges(const SetupTri& t, const int64_t* originValue, const bool* test, EdgeRows* out) {
    for (int e = 0; e < 3; ++e) {
        out->rowStart[e] = test[e] ? int32_t(originValue[e]) : 0;
        out->stepX[e] = test[e] ? t.edgeA[e] : 0;
        out->stepY[e] = test[e] ? t.edgeB[e] : 0;
    }
}

// Set-up records are cold (written by set-up, read once per tile): each is
// prefetched this many triangles ahead, across the end of a run into the next.
constexpr uint32_t kPrefetchDistance = 8;

HWY_INLINE void prefetchRecord(const SetupTri* t) {
    const char* p = reinterpret_cast<const char*>(t);
    hwy::Prefetch(p);
    hwy::Prefetch(p + 64);
}

// At a run's start: the first records of the next run, which the prefetches
// inside this run do not reach.
HWY_INLINE void prefetchNextRun(const SetupTri* tris, const BinRun* runs, uint32_t r, uint32_t numRuns) {
    if (r + 1 >= numRuns) return;
    const SetupTri* next = tris + (runs[r + 1].first & kBinIndexMask);
    for (uint32_t i = 0; i < std::min(runs[r + 1].count, kPrefetchDistance); ++i) prefetchRecord(next + i);
}

// No hierarchical depth (a far bound per 8x8 block to skip hidden triangles):
// the test on every triangle costs more than the hidden ones it skips.
template <bool kTrackWinners>
uint32_t RasterTrisT(const SetupTri* tris, const SetupTex* texs, const BinRun* runs, uint32_t numRuns, uint32_t seqBase, int tileX,
                     int tileY, TileBuffer tile) {
    uint32_t runSeq = seqBase;
    for (uint32_t r = 0; r < numRuns; runSeq += runs[r].count, ++r) {
        prefetchNextRun(tris, runs, r, numRuns);
        const SetupTri* run = tris + (runs[r].first & kBinIndexMask);
        const uint32_t count = runs[r].count;
        for (uint32_t i = 0; i < count; ++i) {
            if (i + kPrefetchDistance < count) prefetchRecord(run + i + kPrefetchDistance);
            const SetupTri& t = run[i];
            const SetupTex* x = t.tex == kNoTexture ? nullptr : &texs[t.tex];
            const uint32_t seq = runSeq + i;
            const int x0 = std::max(int(t.minX), tileX), x1 = std::min(int(t.maxX), tileX + kTile - 1);
            const int y0 = std::max(int(t.minY), tileY), y1 = std::min(int(t.maxY), tileY + kTile - 1);
            if (x0 > x1 || y0 > y1) continue;

            if (t.flags & kSmallTriangle) {
                // Small-triangle path: the block-aligned 8-wide windows over the
                // bounding box rows, no block classification. Aligned windows keep every
                // load the exact size and address of an earlier store (store forwarding).
                // Pairs of block columns share one row loop (fewer mispredicted exits).
                // Finding the windows with no lane inside costs more than evaluating them.
                const int wx0 = tileX + ((x0 - tileX) & ~(kBlock - 1));
                for (int wx = wx0; wx <= x1;) {
                    int64_t v[3];
                    const bool all[3] = {true, true, true};
                    for (int e = 0; e < 3; ++e) v[e] = t.edgeQ[e] + int64_t(t.edgeA[e]) * wx + int64_t(t.edgeB[e]) * y0;
                    EdgeRows edges;
                    prepareEdges(t, v, all, &edges);
                    if (wx + kBlock <= x1) {
                        shadeWindowAny<true, kTrackWinners, 2, true>(t, x, seq, tileX, tileY, wx - tileX, y0 - tileY, y1 - y0 + 1, edges, tile);
                        wx += 2 * kBlock;
                    } else {
                        shadeWindowAny<true, kTrackWinners, 1, true>(t, x, seq, tileX, tileY, wx - tileX, y0 - tileY, y1 - y0 + 1, edges, tile);
                        wx += kBlock;
                    }
                }
                continue;
            }

            // Hierarchical descent: classify each 8x8 block of the bounding box.
            int64_t tileValue[3];
            for (int e = 0; e < 3; ++e)
                tileValue[e] = t.edgeQ[e] + int64_t(t.edgeA[e]) * tileX + int64_t(t.edgeB[e]) * tileY;
            const int bx0 = (x0 - tileX) / kBlock, bx1 = (x1 - tileX) / kBlock;
            const int by0 = (y0 - tileY) / kBlock, by1 = (y1 - tileY) / kBlock;
            for (int by = by0; by <= by1; ++by) {
                const int rowFirst = std::max(by * kBlock, y0 - tileY);
                const int rowLast = std::min(by * kBlock + kBlock - 1, y1 - tileY);
                for (int bx = bx0; bx <= bx1; ++bx) {
                    int64_t v[3];
                    bool crosses[3];
                    bool rejected = false, partial = false;
                    for (int e = 0; e < 3; ++e) {
                        const int64_t A = t.edgeA[e], B = t.edgeB[e];
                        v[e] = tileValue[e] + A * (bx * kBlock) + B * rowFirst;
                        const int64_t span = kBlock - 1;
                        const int64_t rowsSpan = rowLast - rowFirst;
                        const int64_t lo = v[e] + std::min<int64_t>(A, 0) * span + std::min<int64_t>(B, 0) * rowsSpan;
                        const int64_t hi = v[e] + std::max<int64_t>(A, 0) * span + std::max<int64_t>(B, 0) * rowsSpan;
                        if (hi < 0) rejected = true;
                        crosses[e] = lo < 0;
                        partial = partial || crosses[e];
                    }
                    if (rejected) continue;
                    EdgeRows edges{};
                    const int lx = bx * kBlock, rows = rowLast - rowFirst + 1;
                    if (partial) {
                        prepareEdges(t, v, crosses, &edges);
                        shadeWindowAny<true, kTrackWinners>(t, x, seq, tileX, tileY, lx, rowFirst, rows, edges, tile);
                    } else if (rowFirst % LaneLayout::rowsPerVector == 0 && rows % LaneLayout::rowsPerVector == 0) {
                        // Whole vector groups (a block's full height): no row mask.
                        shadeWindowAny<false, kTrackWinners, 1, true>(t, x, seq, tileX, tileY, lx, rowFirst, rows, edges, tile);
                    } else {
                        shadeWindowAny<false, kTrackWinners>(t, x, seq, tileX, tileY, lx, rowFirst, rows, edges, tile);
                    }
                }
            }
        }
    }
    return runSeq - seqBase;
}

uint32_t RasterTris(const SetupTri* tris, const SetupTex* texs, const BinRun* runs, uint32_t numRuns, uint32_t seqBase,
                    bool trackWinners, int tileX, int tileY, TileBuffer tile) {
    return trackWinners ? RasterTrisT<true>(tris, texs, runs, numRuns, seqBase, tileX, tileY, tile)
                        : RasterTrisT<false>(tris, texs, runs, numRuns, seqBase, tileX, tileY, tile);
}

// Shading pass: each triangle scans the block-aligned 8-wide windows of its
// bounding box in the tile and shades the lanes it won in the visibility pass,
// with the same per-pixel plane evaluation as a direct write would use.
uint32_t ShadeTris(const SetupTri* tris, const SetupTex* texs, const BinRun* runs, uint32_t numRuns, uint32_t seqBase, int tileX,
                   int tileY, TileBuffer tile) {
    const DF df;
    const DI di;
    const DU du;
    const LaneLayout L;
    const size_t N = L.lanes;
    const int R = L.rowsPerVector;
    uint32_t runSeq = seqBase;
    for (uint32_t r = 0; r < numRuns; runSeq += runs[r].count, ++r) {
        if (!(runs[r].first & kDeferredShading)) continue;  // shaded by the visibility pass
        const SetupTri* run = tris + (runs[r].first & kBinIndexMask);
        for (uint32_t i = 0; i < runs[r].count; ++i) {
            const SetupTri& t = run[i];
            const SetupTex* x = t.tex == kNoTexture ? nullptr : &texs[t.tex];
            const auto seqV = hn::Set(du, runSeq + i);
            const int x0 = std::max(int(t.minX), tileX), x1 = std::min(int(t.maxX), tileX + kTile - 1);
            const int y0 = std::max(int(t.minY), tileY), y1 = std::min(int(t.maxY), tileY + kTile - 1);
            if (x0 > x1 || y0 > y1) continue;
            const auto primIdV = hn::Set(du, t.primId), albedoV = hn::Set(du, t.albedo);
            const int wx0 = (x0 - tileX) & ~(kBlock - 1);
            // Only this triangle's pixels hold its sequence number, so lanes of rows
            // outside [y0, y1] never match and need no mask.
            for (int gy = (y0 - tileY) & ~(R - 1); gy <= y1 - tileY; gy += R) {
                const auto laneY = hn::Add(L.row, hn::Set(di, tileY + gy));
                const auto dy = hn::Sub(hn::Add(hn::ConvertTo(df, laneY), hn::Set(df, 0.5f)), hn::Set(df, t.y0));
                for (int lx = wx0; lx <= x1 - tileX; lx += kBlock) {
                    const size_t groupOffset = tileOffset(lx, gy);
                    for (size_t col = 0; col < L.vectorsPerRow; ++col) {
                        const size_t off = groupOffset + col * N;
                        const auto won = hn::Eq(hn::Load(du, tile.winner + off), seqV);
                        if (hn::AllFalse(du, won)) continue;
                        const auto px = hn::Add(hn::Set(di, tileX + lx + int32_t(col * N)), L.col);
                        const auto dx = hn::Sub(hn::Add(hn::ConvertTo(df, px), hn::Set(df, 0.5f)), hn::Set(df, t.x0));
                        auto eval = [&](const Plane& p) {
                            return hn::Add(hn::Add(hn::Set(df, p.c), hn::Mul(hn::Set(df, p.a), dx)), hn::Mul(hn::Set(df, p.b), dy));
                        };
                        auto albedo = albedoV;
                        hn::Vec<DF> normal[3] = {eval(t.nx), eval(t.ny), eval(t.nz)};
                        if (x) {
                            const auto w = perspectiveW(*x, eval(t.invW));
                            albedo = shadeTexturedLanes(*x, hn::Mul(eval(x->u), w), hn::Mul(eval(x->v), w), dx, dy, w, won, normal, tile, off);
                        }
                        hn::BlendedStore(primIdV, won, du, tile.primId + off);
                        hn::BlendedStore(albedo, won, du, tile.albedo + off);
                        const auto wonF = hn::RebindMask(df, won);
                        hn::BlendedStore(normal[0], wonF, df, tile.normalX + off);
                        hn::BlendedStore(normal[1], wonF, df, tile.normalY + off);
                        hn::BlendedStore(normal[2], wonF, df, tile.normalZ + off);
                    }
                }
            }
        }
    }
    return runSeq - seqBase;
}

// The values a vector of tile pixels copies out: depth, primitive id, encoded
// normal and albedo, background values where nothing covered them (only invW
// and the winners are cleared per tile).
template <class DF8>
struct Resolved {
    hn::Vec<DF8> depth;
    hn::Vec<hn::RebindToUnsigned<DF8>> primId, normal, albedo;
};

template <class D>
HWY_INLINE Resolved<D> resolvePixels(D df, const TileBuffer& tile, const DepthKey& key, size_t src) {
    const hn::RebindToUnsigned<D> du;
    const auto zero = hn::Zero(df), one = hn::Set(df, 1.0f);
    const auto v = hn::Load(df, tile.invW + src);
    const auto covered = v > zero;
    const auto coveredU = hn::RebindMask(du, covered);
    Resolved<D> r;
    if (hn::AllFalse(D(), covered)) {  // background only (sky): the values the masks below give it
        r.depth = zero;
        r.primId = hn::Set(du, kNoPrimitive);
        r.normal = r.albedo = hn::Zero(du);
        return r;
    }
    r.depth = key.affine ? hn::IfThenElseZero(covered, hn::Add(hn::Mul(hn::Set(df, key.scale), v), hn::Set(df, key.offset)))
                         : hn::IfThenElseZero(covered, hn::Div(one, hn::IfThenElse(covered, v, one)));
    r.primId = hn::IfThenElse(coveredU, hn::Load(du, tile.primId + src), hn::Set(du, kNoPrimitive));
    r.normal = hn::IfThenElseZero(coveredU, encodeNormal(df, hn::Load(df, tile.normalX + src), hn::Load(df, tile.normalY + src),
                                                         hn::Load(df, tile.normalZ + src)));
    r.albedo = hn::IfThenElseZero(coveredU, hn::Load(du, tile.albedo + src));
    return r;
}

// Copies block rows out to the G-buffer's linear rows.
void ResolveTile(const TileBuffer& tile, const DepthKey& key, int width, int height, float* depth, uint32_t* primId, uint32_t* normal,
                 uint32_t* albedo, size_t stride) {
    const hn::CappedTag<float, 8> df;
    const hn::CappedTag<uint32_t, 8> du;
    const size_t N = hn::Lanes(df);
    // Non-temporal stores when the planes allow them: the G-buffer would not
    // stay in cache anyway, and they skip the read for ownership.
    const size_t alignBytes = N * sizeof(float);
    auto isAligned = [&](const void* p) { return reinterpret_cast<uintptr_t>(p) % alignBytes == 0; };
    const bool aligned = (stride * sizeof(float)) % alignBytes == 0 && isAligned(depth) && isAligned(primId) && isAligned(normal) && isAligned(albedo);
    // Row y from pixel xBegin (a multiple of 8) on, 8 pixels at a time. A row's
    // last block may be cut by the image edge: its values go through a buffer
    // and only the pixels inside are copied.
    auto resolveRow = [&](int y, int xBegin) {
        float* dOut = depth + size_t(y) * stride;
        uint32_t* pOut = primId + size_t(y) * stride;
        uint32_t* nOut = normal + size_t(y) * stride;
        uint32_t* aOut = albedo + size_t(y) * stride;
        for (int x = xBegin; x < width; x += kBlock) {
            const size_t src = tileOffset(x, y);
            const int count = std::min(kBlock, width - x);
            alignas(64) float dTail[kBlock];
            alignas(64) uint32_t pTail[kBlock], nTail[kBlock], aTail[kBlock];
            const bool whole = count == kBlock;
            for (size_t c = 0; c < size_t(kBlock); c += N) {
                const auto r = resolvePixels(df, tile, key, src + c);
                if (whole && aligned) {
                    hn::Stream(r.depth, df, dOut + x + c);
                    hn::Stream(r.primId, du, pOut + x + c);
                    hn::Stream(r.normal, du, nOut + x + c);
                    hn::Stream(r.albedo, du, aOut + x + c);
                } else if (whole) {
                    hn::StoreU(r.depth, df, dOut + x + c);
                    hn::StoreU(r.primId, du, pOut + x + c);
                    hn::StoreU(r.normal, du, nOut + x + c);
                    hn::StoreU(r.albedo, du, aOut + x + c);
                } else {
                    hn::Store(r.depth, df, dTail + c);
                    hn::Store(r.primId, du, pTail + c);
                    hn::Store(r.normal, du, nTail + c);
                    hn::Store(r.albedo, du, aTail + c);
                }
            }
            if (!whole) {
                std::copy(dTail, dTail + count, dOut + x);
                std::copy(pTail, pTail + count, pOut + x);
                std::copy(nTail, nTail + count, nOut + x);
                std::copy(aTail, aTail + count, aOut + x);
            }
        }
    };
    // 16-lane targets resolve two rows per vector (a block's rows y and y + 1 are
    // 16 consecutive tile pixels), each half streamed to its own G-buffer row:
    // half the encode and division work per pixel.
    int y = 0;
#if HWY_TARGET != HWY_SCALAR  // (it has no UpperHalf; its vectors are one lane anyway)
    const hn::CappedTag<float, 16> d16;
    const hn::Half<decltype(d16)> dh;
    const hn::RebindToUnsigned<decltype(dh)> uh;
    const bool pairs = hn::Lanes(d16) == 2 * size_t(kBlock) && hn::Lanes(dh) == N && aligned;
    const int wholeWidth = width & ~(kBlock - 1);
    for (; pairs && y + 1 < height; y += 2) {
        const size_t row0 = size_t(y) * stride, row1 = row0 + stride;
        for (int x = 0; x < wholeWidth; x += kBlock) {
            const auto r = resolvePixels(d16, tile, key, tileOffset(x, y));
            hn::Stream(hn::LowerHalf(dh, r.depth), dh, depth + row0 + x);
            hn::Stream(hn::UpperHalf(dh, r.depth), dh, depth + row1 + x);
            hn::Stream(hn::LowerHalf(uh, r.primId), uh, primId + row0 + x);
            hn::Stream(hn::UpperHalf(uh, r.primId), uh, primId + row1 + x);
            hn::Stream(hn::LowerHalf(uh, r.normal), uh, normal + row0 + x);
            hn::Stream(hn::UpperHalf(uh, r.normal), uh, normal + row1 + x);
            hn::Stream(hn::LowerHalf(uh, r.albedo), uh, albedo + row0 + x);
            hn::Stream(hn::UpperHalf(uh, r.albedo), uh, albedo + row1 + x);
        }
        if (wholeWidth < width) {
            resolveRow(y, wholeWidth);
            resolveRow(y + 1, wholeWidth);
        }
    }
#endif
    for (; y < height; ++y) resolveRow(y, 0);
    if (aligned) hwy::FlushStream();
}

}  // namespace HWY_NAMESPACE
}  // namespace obscura::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "core/simd_dispatch.h"

namespace obscura::detail {
HWY_EXPORT(RasterTris);
HWY_EXPORT(ShadeTris);
HWY_EXPORT(ResolveTile);

// Scalar: only draws with emissive or metallic-roughness textures need it.
void copyTilePlane(const uint32_t* tilePlane, int width, int height, uint32_t* out, size_t stride) {
    for (int y = 0; y < height; ++y) {
        const uint32_t* blockRow = tilePlane + size_t(y / kBlock) * size_t(kBlocksPerTile) * size_t(kBlock * kBlock) + size_t(y % kBlock) * kBlock;
        for (int x = 0; x < width; x += kBlock) {
            const uint32_t* src = blockRow + size_t(x / kBlock) * size_t(kBlock * kBlock);
            std::copy(src, src + std::min(kBlock, width - x), out + size_t(y) * stride + size_t(x));
        }
    }
}

TileKernels tileKernels(SimdTarget target) {
    return {pickKernel(HWY_DISPATCH_TABLE(RasterTris), target), pickKernel(HWY_DISPATCH_TABLE(ShadeTris), target),
            pickKernel(HWY_DISPATCH_TABLE(ResolveTile), target)};
}

}  // namespace obscura::detail
#endif
