// Batched triangle set-up, written once with Highway: emitFacing's operations
// (setup.cpp) on a vector of triangles, in the same order and precision.
//
// Bits: the edge constants, exact int64 there, are computed here in double,
// where they are exact as well: |A|, |B| < 2^24, |X|, |Y| < 2^23
// (fixed_point.h), so A*X + B*Y < 2^48 and 128*(A + B) + C + bias < 2^49 are
// integers below 2^53, and floor(K / 256) is floor(K * 2^-8). The planes are
// emitFacing's double expressions, operation for operation (no FMA), and the
// same rounding to float.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "setup_kernel.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>
#include <bit>
#include <vector>

#include "setup_kernel.h"

HWY_BEFORE_NAMESPACE();
namespace obscura::detail {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// One triangle per double lane: 8 per AVX-512 vector.
using DD = hn::CappedTag<double, 8>;
using DI = hn::Rebind<int32_t, DD>;
using DU = hn::Rebind<uint32_t, DD>;
using DF = hn::Rebind<float, DD>;
using DL = hn::Rebind<int64_t, DD>;

#if HWY_TARGET != HWY_SCALAR  // (its vectors have one lane: no interleaves)
// Transposes 8 rows of 8 lanes in place: afterwards r[l] holds lane l of
// every row (row k in its lane k). Three rounds of interleaves.
template <class D>
HWY_INLINE void Transpose8x8(D d, hn::Vec<D>* r) {
    const hn::Repartition<uint64_t, D> d64;
    hn::Vec<D> t[8];
    for (int i = 0; i < 8; i += 2) {  // 32-bit pairs, within each 128-bit block
        t[i] = hn::InterleaveLower(d, r[i], r[i + 1]);
        t[i + 1] = hn::InterleaveUpper(d, r[i], r[i + 1]);
    }
    hn::Vec<D> u[8];
    for (int h = 0; h < 8; h += 4) {  // 64-bit pairs: rows h..h+3 of lanes (j, j + 4) in u[h + j]
        auto lo = [&](int a) { return hn::BitCast(d64, t[a]); };
        u[h + 0] = hn::BitCast(d, hn::InterleaveLower(d64, lo(h), lo(h + 2)));
        u[h + 1] = hn::BitCast(d, hn::InterleaveUpper(d64, lo(h), lo(h + 2)));
        u[h + 2] = hn::BitCast(d, hn::InterleaveLower(d64, lo(h + 1), lo(h + 3)));
        u[h + 3] = hn::BitCast(d, hn::InterleaveUpper(d64, lo(h + 1), lo(h + 3)));
    }
    for (int j = 0; j < 4; ++j) {  // 128-bit halves: rows 0..3 below, 4..7 above
        r[j] = hn::ConcatLowerLower(d, u[4 + j], u[j]);
        r[j + 4] = hn::ConcatUpperUpper(d, u[4 + j], u[j]);
    }
}

static_assert(sizeof(SetupTri) == 32 * sizeof(int32_t), "emitTransposed writes 32 words per record");
constexpr int kTileShift = std::countr_zero(unsigned(kTile));
static_assert((1 << kTileShift) == kTile, "emitTransposed finds the tile with a shift");

// The records of eight untextured triangles (one per lane of the 8-lane
// vectors), in the word order of SetupTri, and their bin codes (binCode).
template <class DI, class M>
HWY_INLINE void emitTransposed(const SetupBatch& b, size_t i0, size_t lanes, M keep, hn::Vec<DI> minX, hn::Vec<DI> minY,
                               hn::Vec<DI> maxX, hn::Vec<DI> maxY, hn::Vec<DI> flags, uint32_t albedo,
                               const hn::Vec<DI>* edgeA, const hn::Vec<DI>* edgeB, const hn::Vec<hn::Rebind<int64_t, DI>>* edgeQ,
                               const hn::Vec<hn::Rebind<float, DI>>* planes, const ViewportParams& vp, SetupSink& sink) {
    const DI di;
    const hn::Rebind<uint32_t, DI> du;
    const hn::Rebind<uint64_t, DI> dq;
    hn::Vec<DI> rows[32];
    for (int e = 0; e < 3; ++e) {
        rows[e] = edgeA[e];
        rows[3 + e] = edgeB[e];
        const auto q = hn::BitCast(dq, edgeQ[e]);  // little-endian: low word first
        rows[6 + 2 * e] = hn::BitCast(di, hn::TruncateTo(du, q));
        rows[7 + 2 * e] = hn::BitCast(di, hn::TruncateTo(du, hn::ShiftRight<32>(q)));
    }
    const auto low16 = hn::Set(di, 0xFFFF);
    rows[12] = hn::Or(hn::And(minX, low16), hn::ShiftLeft<16>(minY));  // minX, minY as int16 (kept: in [0, 16384))
    rows[13] = hn::Or(hn::And(maxX, low16), hn::ShiftLeft<16>(maxY));
    rows[14] = hn::BitCast(di, planes[12]);  // x0, y0
    rows[15] = hn::BitCast(di, planes[13]);
    for (int k = 0; k < 12; ++k) rows[16 + k] = hn::BitCast(di, planes[k]);  // invW, nx, ny, nz
    rows[28] = hn::BitCast(di, hn::Load(du, b.primId + i0));
    rows[29] = hn::Set(di, int32_t(albedo));
    rows[30] = hn::Set(di, int32_t(kNoTexture));
    rows[31] = flags;
    const auto tx0 = hn::ShiftRight<kTileShift>(minX), ty0 = hn::ShiftRight<kTileShift>(minY);
    const auto spanX = hn::Sub(hn::ShiftRight<kTileShift>(maxX), tx0), spanY = hn::Sub(hn::ShiftRight<kTileShift>(maxY), ty0);  // >= 0
    const auto two = hn::Set(di, 2);
    const auto fewTiles = hn::And(hn::Lt(spanX, two), hn::Lt(spanY, two));
    const auto deferred = hn::IfThenZeroElse(hn::Ne(hn::And(flags, hn::Set(di, int32_t(kDirectShading))), hn::Zero(di)),
                                             hn::Set(di, int32_t(kDeferredShading)));
    // spanX, spanY are 0 or 1 where fewTiles: the kSpansRight and kSpansDown bits.
    static_assert(kSpansRight == 1u << 16 && kSpansDown == 1u << 17, "the span bits are shifted into place");
    const auto tiles = hn::Or(hn::Add(hn::Mul(ty0, hn::Set(di, vp.tilesX)), tx0), hn::Or(hn::ShiftLeft<16>(spanX), hn::ShiftLeft<17>(spanY)));
    const auto tile = hn::IfThenElse(fewTiles, tiles, hn::Set(di, int32_t(kMultiTile)));
    const auto code = hn::BitCast(du, hn::Or(tile, deferred));
    for (int block = 0; block < 4; ++block) Transpose8x8(di, rows + 8 * block);
    // Only the kept lanes (some cover no pixel centre, or are padding), in order,
    // without branches: every lane's record goes to the next free slot, which
    // only a kept one claims, so a later lane's record overwrites a dropped
    // one's.
    const auto kept = hn::And(keep, hn::FirstN(di, lanes));
    uint8_t keptBytes[8] = {};
    hn::StoreMaskBits(di, kept, keptBytes);
    const uint32_t keptBits = keptBytes[0];
    SetupTri* dst = sink.slice + sink.count;
    uint32_t n = 0;
    for (int l = 0; l < 8; ++l) {
        int32_t* words = reinterpret_cast<int32_t*>(dst + n);
        for (int block = 0; block < 4; ++block) hn::StoreU(rows[8 * block + l], di, words + 8 * block);
        n += uint32_t(keptBits >> l) & 1u;
    }
    std::vector<uint32_t>& codes = *sink.binCodes;
    const size_t first = codes.size();
    codes.resize(first + 8);
    hn::CompressStore(code, hn::RebindMask(du, kept), du, codes.data() + first);
    codes.resize(first + n);
    sink.count += n;
}
#endif

// One function on purpose: the eight triangles' edge, plane and box vectors
// live in registers from the snapped vertices to the records' stores.
template <bool kTextured>
HWY_INLINE void SetupTrianglesT(SetupBatch& b, uint32_t albedo, const DrawShading* shading, const ViewportParams& vp, SetupSink& sink) {
    const DD dd;
    const DI di;
    const DU du;
    const DF df;
    const DL dl;
    using VD = hn::Vec<DD>;
    using VI = hn::Vec<DI>;
    constexpr size_t kMaxLanes = 8;
    const size_t N = hn::Lanes(dd);
    const size_t count = b.count;
    // Pad the last vector with a harmless triangle (its lanes are never written out).
    for (size_t i = count; i % N != 0; ++i) {
        for (int k = 0; k < 3; ++k) {
            b.X[k][i] = b.Y[k][i] = 0;
            b.invW[k][i] = b.nx[k][i] = b.ny[k][i] = b.nz[k][i] = b.u[k][i] = b.v[k][i] = 0.0f;
        }
        b.area[i] = 1.0;
        b.backFacing[i] = 0;
        b.primId[i] = 0;
    }
    constexpr int32_t kHalf = kSubpixelScale / 2;
    const auto zeroI = hn::Zero(di);
    const auto zeroD = hn::Zero(dd);
    const auto sub = hn::Set(dd, 1.0 / kSubpixelScale);
    const auto halfD = hn::Set(dd, double(kHalf));

    for (size_t i0 = 0; i0 < count; i0 += N) {
        VI X[3], Y[3];
        for (int k = 0; k < 3; ++k) {
            X[k] = hn::Load(di, b.X[k] + i0);
            Y[k] = hn::Load(di, b.Y[k] + i0);
        }
        // Bounding box of the pixel centres that can be covered (emitFacing's
        // firstCentre / lastCentre: an arithmetic shift is the floor division).
        const auto minXf = hn::Min(hn::Min(X[0], X[1]), X[2]), maxXf = hn::Max(hn::Max(X[0], X[1]), X[2]);
        const auto minYf = hn::Min(hn::Min(Y[0], Y[1]), Y[2]), maxYf = hn::Max(hn::Max(Y[0], Y[1]), Y[2]);
        auto firstCentre = [&](VI v) { return hn::ShiftRight<kSubpixelBits>(hn::Add(v, hn::Set(di, kSubpixelScale - 1 - kHalf))); };
        auto lastCentre = [&](VI v) { return hn::ShiftRight<kSubpixelBits>(hn::Sub(v, hn::Set(di, kHalf))); };
        auto minX = hn::Max(firstCentre(minXf), zeroI), maxX = hn::Min(lastCentre(maxXf), hn::Set(di, vp.width - 1));
        auto minY = hn::Max(firstCentre(minYf), zeroI), maxY = hn::Min(lastCentre(maxYf), hn::Set(di, vp.height - 1));
        if (vp.keepCentreless) {  // emitFacing's box of overlapped pixels
            const auto emptyX = minX > maxX, emptyY = minY > maxY;
            minX = hn::IfThenElse(emptyX, hn::Max(hn::ShiftRight<kSubpixelBits>(minXf), zeroI), minX);
            maxX = hn::IfThenElse(emptyX, hn::Min(hn::ShiftRight<kSubpixelBits>(maxXf), hn::Set(di, vp.width - 1)), maxX);
            minY = hn::IfThenElse(emptyY, hn::Max(hn::ShiftRight<kSubpixelBits>(minYf), zeroI), minY);
            maxY = hn::IfThenElse(emptyY, hn::Min(hn::ShiftRight<kSubpixelBits>(maxYf), hn::Set(di, vp.height - 1)), maxY);
        }
        auto keep = hn::And(hn::Not(minX > maxX), hn::Not(minY > maxY));
        if (hn::AllFalse(di, keep)) continue;

        const VD invArea = hn::Div(hn::Set(dd, 65536.0), hn::Load(dd, b.area + i0));
        // In registers: the transposing path takes them as they are, the other
        // stores them for its per-lane copies.
        VI edgeA[3], edgeB[3];
        hn::Vec<DL> edgeQ[3];
        VD aD[3], bD[3], qD[3];
        for (int e = 0; e < 3; ++e) {
            const int p = (e + 1) % 3, q = (e + 2) % 3;
            const VI A = hn::Sub(Y[p], Y[q]), B = hn::Sub(X[q], X[p]);
            edgeA[e] = A;
            edgeB[e] = B;
            const VD a = hn::PromoteTo(dd, A), bb = hn::PromoteTo(dd, B);
            const VD C = hn::Neg(hn::Add(hn::Mul(a, hn::PromoteTo(dd, X[p])), hn::Mul(bb, hn::PromoteTo(dd, Y[p]))));
            const auto topLeft = hn::Or(a > zeroD, hn::And(hn::Eq(a, zeroD), bb > zeroD));
            const VD K = hn::Add(hn::Add(hn::Add(hn::Mul(a, halfD), hn::Mul(bb, halfD)), C), hn::IfThenZeroElse(topLeft, hn::Set(dd, -1.0)));
            aD[e] = a;
            bD[e] = bb;
            qD[e] = hn::Floor(hn::Mul(K, sub));
            edgeQ[e] = hn::ConvertTo(dl, qD[e]);
        }
        // coversACentreOfSmallBox (setup.h): the edge values at the box's centres,
        // exact in double (integers below 2^50). Masks of double lanes are not
        // those of int32 lanes: the box tests run on promoted values.
        const auto spanX = hn::Sub(maxX, minX), spanY = hn::Sub(maxY, minY);
        const auto one = hn::Set(di, 1);
        const auto smallBox = hn::And(keep, hn::And(hn::Not(spanX > one), hn::Not(spanY > one)));
        if (!vp.keepCentreless && !hn::AllFalse(di, smallBox)) {
            const VD cx = hn::PromoteTo(dd, minX), cy = hn::PromoteTo(dd, minY);
            auto in00 = hn::PromoteTo(dd, hn::VecFromMask(di, smallBox)) < zeroD;  // -1 where set
            auto in10 = in00, in01 = in00, in11 = in00;
            for (int e = 0; e < 3; ++e) {
                const VD v00 = hn::Add(hn::Add(qD[e], hn::Mul(aD[e], cx)), hn::Mul(bD[e], cy));
                const VD v01 = hn::Add(v00, bD[e]);
                in00 = hn::And(in00, v00 >= zeroD);
                in10 = hn::And(in10, hn::Add(v00, aD[e]) >= zeroD);
                in01 = hn::And(in01, v01 >= zeroD);
                in11 = hn::And(in11, hn::Add(v01, aD[e]) >= zeroD);
            }
            const auto hasX = hn::PromoteTo(dd, spanX) > zeroD, hasY = hn::PromoteTo(dd, spanY) > zeroD;
            const auto covered = hn::Or(hn::Or(in00, hn::And(in10, hasX)), hn::Or(hn::And(in01, hasY), hn::And(in11, hn::And(hasX, hasY))));
            const auto coveredI = hn::DemoteTo(di, hn::IfThenElseZero(covered, hn::Set(dd, 1.0))) > hn::Zero(di);
            keep = hn::AndNot(hn::AndNot(coveredI, smallBox), keep);
            if (hn::AllFalse(di, keep)) continue;
        }

        const VD x0 = hn::Mul(hn::PromoteTo(dd, X[0]), sub), y0 = hn::Mul(hn::PromoteTo(dd, Y[0]), sub);
        const VD dx1 = hn::Sub(hn::Mul(hn::PromoteTo(dd, X[1]), sub), x0), dy1 = hn::Sub(hn::Mul(hn::PromoteTo(dd, Y[1]), sub), y0);
        const VD dx2 = hn::Sub(hn::Mul(hn::PromoteTo(dd, X[2]), sub), x0), dy2 = hn::Sub(hn::Mul(hn::PromoteTo(dd, Y[2]), sub), y0);
        const auto flip = hn::RebindMask(df, hn::Ne(hn::Load(du, b.backFacing + i0), hn::Zero(du)));
        // Plane rows: invW, nx, ny, nz, each a, b, c; then x0, y0.
        hn::Vec<DF> planes[14];
        const float(*attrs[4])[kSetupBatch] = {b.invW, b.nx, b.ny, b.nz};
        for (int p = 0; p < 4; ++p) {
            const auto f0f = hn::Load(df, attrs[p][0] + i0);
            const VD f0 = hn::PromoteTo(dd, f0f);
            const VD d1 = hn::Sub(hn::PromoteTo(dd, hn::Load(df, attrs[p][1] + i0)), f0);
            const VD d2 = hn::Sub(hn::PromoteTo(dd, hn::Load(df, attrs[p][2] + i0)), f0);
            auto pa = hn::DemoteTo(df, hn::Mul(hn::Sub(hn::Mul(d1, dy2), hn::Mul(d2, dy1)), invArea));
            auto pb = hn::DemoteTo(df, hn::Mul(hn::Sub(hn::Mul(d2, dx1), hn::Mul(d1, dx2)), invArea));
            auto pc = f0f;
            if (p > 0) {  // double-sided back faces get the flipped normal
                pa = hn::IfThenElse(flip, hn::Neg(pa), pa);
                pb = hn::IfThenElse(flip, hn::Neg(pb), pb);
                pc = hn::IfThenElse(flip, hn::Neg(pc), pc);
            }
            planes[3 * p] = pa;
            planes[3 * p + 1] = pb;
            planes[3 * p + 2] = pc;
        }
        planes[12] = hn::DemoteTo(df, x0);
        planes[13] = hn::DemoteTo(df, y0);
        // Textured: the u and v planes, and the two areas of the mip level choice
        // (the log2 stays scalar, per triangle, as in emitFacing).
        [[maybe_unused]] alignas(64) float uvPlanes[kTextured ? 6 : 1][kMaxLanes];
        [[maybe_unused]] alignas(64) double texArea[kMaxLanes], pixArea[kMaxLanes];
        if constexpr (kTextured) {
            const float(*uv[2])[kSetupBatch] = {b.u, b.v};
            VD texel[3][2];  // texture coordinates of each vertex: (uv/w) / (1/w) in float, as emitFacing
            for (int p = 0; p < 2; ++p) {
                const hn::Vec<DF> ff[3] = {hn::Load(df, uv[p][0] + i0), hn::Load(df, uv[p][1] + i0), hn::Load(df, uv[p][2] + i0)};
                const VD f0 = hn::PromoteTo(dd, ff[0]);
                const VD d1 = hn::Sub(hn::PromoteTo(dd, ff[1]), f0), d2 = hn::Sub(hn::PromoteTo(dd, ff[2]), f0);
                hn::Store(hn::DemoteTo(df, hn::Mul(hn::Sub(hn::Mul(d1, dy2), hn::Mul(d2, dy1)), invArea)), df, uvPlanes[3 * p]);
                hn::Store(hn::DemoteTo(df, hn::Mul(hn::Sub(hn::Mul(d2, dx1), hn::Mul(d1, dx2)), invArea)), df, uvPlanes[3 * p + 1]);
                hn::Store(ff[0], df, uvPlanes[3 * p + 2]);
                for (int k = 0; k < 3; ++k)
                    texel[k][p] = hn::PromoteTo(dd, vp.orthographic ? ff[k] : hn::Div(ff[k], hn::Load(df, b.invW[k] + i0)));
            }
            const VD du1 = hn::Sub(texel[1][0], texel[0][0]), dv1 = hn::Sub(texel[1][1], texel[0][1]);
            const VD du2 = hn::Sub(texel[2][0], texel[0][0]), dv2 = hn::Sub(texel[2][1], texel[0][1]);
            const TextureView& tex = *shading->texture;
            const VD area = hn::Abs(hn::Sub(hn::Mul(du1, dv2), hn::Mul(du2, dv1)));
            hn::Store(hn::Mul(hn::Mul(area, hn::Set(dd, double(tex.levelWidth[0]))), hn::Set(dd, double(tex.levelHeight[0]))), dd, texArea);
            hn::Store(hn::Abs(hn::Sub(hn::Mul(dx1, dy2), hn::Mul(dx2, dy1))), dd, pixArea);
        }

        auto under = [&](int pixels) {
            const auto limit = hn::Set(di, pixels * kSubpixelScale);
            return hn::And(hn::Sub(maxXf, minXf) < limit, hn::Sub(maxYf, minYf) < limit);
        };
        const auto flags = hn::Or(hn::IfThenElseZero(under(kSmallTrianglePixels), hn::Set(di, int32_t(kSmallTriangle))),
                                  hn::IfThenElseZero(under(kDirectShadingPixels), hn::Set(di, int32_t(kDirectShading))));
        const size_t lanes = std::min(N, count - i0);
#if HWY_TARGET != HWY_SCALAR
        if constexpr (!kTextured && hn::MaxLanes(DD()) == 8) {
            // Eight triangles: their records are 32 rows of 32-bit words,
            // transposed in registers and written with whole-vector stores into
            // the next eight slots (kept ones moved down after, when some are
            // not). Copying field by field cost as much as the arithmetic.
            if (sink.count + 8 <= sink.capacity) {
                emitTransposed<DI>(b, i0, lanes, keep, minX, minY, maxX, maxY, flags, albedo, edgeA, edgeB, edgeQ, planes, vp, sink);
                continue;
            }
        }
#endif
        // Transposed into the set-up records field by field, in submission order.
        alignas(64) int32_t edgeAOut[3][kMaxLanes], edgeBOut[3][kMaxLanes];
        alignas(64) int64_t edgeQOut[3][kMaxLanes];
        alignas(64) float planeOut[14][kMaxLanes];
        for (int e = 0; e < 3; ++e) {
            hn::Store(edgeA[e], di, edgeAOut[e]);
            hn::Store(edgeB[e], di, edgeBOut[e]);
            hn::Store(edgeQ[e], dl, edgeQOut[e]);
        }
        for (int k = 0; k < 14; ++k) hn::Store(planes[k], df, planeOut[k]);
        alignas(64) int32_t bounds[4][kMaxLanes], flagOut[kMaxLanes], kept[kMaxLanes];
        hn::Store(minX, di, bounds[0]);
        hn::Store(minY, di, bounds[1]);
        hn::Store(maxX, di, bounds[2]);
        hn::Store(maxY, di, bounds[3]);
        hn::Store(flags, di, flagOut);
        hn::Store(hn::IfThenElseZero(keep, hn::Set(di, 1)), di, kept);
        for (size_t l = 0; l < lanes; ++l) {
            if (!kept[l]) continue;
            SetupTri& t = sink.push();
            for (int e = 0; e < 3; ++e) {
                t.edgeA[e] = edgeAOut[e][l];
                t.edgeB[e] = edgeBOut[e][l];
                t.edgeQ[e] = edgeQOut[e][l];
            }
            t.minX = int16_t(bounds[0][l]);
            t.minY = int16_t(bounds[1][l]);
            t.maxX = int16_t(bounds[2][l]);
            t.maxY = int16_t(bounds[3][l]);
            t.x0 = planeOut[12][l];
            t.y0 = planeOut[13][l];
            Plane* out[4] = {&t.invW, &t.nx, &t.ny, &t.nz};
            for (int p = 0; p < 4; ++p) *out[p] = {planeOut[3 * p][l], planeOut[3 * p + 1][l], planeOut[3 * p + 2][l]};
            t.primId = b.primId[i0 + l];
            t.albedo = albedo;
            t.tex = kNoTexture;
            if constexpr (kTextured) {
                SetupTex x;
                x.shading = shading;
                x.u = {uvPlanes[0][l], uvPlanes[1][l], uvPlanes[2][l]};
                x.v = {uvPlanes[3][l], uvPlanes[4][l], uvPlanes[5][l]};
                x.lod = mipLevel(texArea[l], pixArea[l], *shading->texture);
                t.tex = uint32_t(sink.texs->size());
                sink.texs->push_back(x);
            }
            t.flags = uint32_t(flagOut[l]);
            sink.binCodes->push_back(binCode(bounds[0][l], bounds[1][l], bounds[2][l], bounds[3][l], t.flags, vp.tilesX));
        }
    }
    b.count = 0;
}

void SetupTriangles(SetupBatch& b, uint32_t albedo, const DrawShading* shading, const ViewportParams& vp, SetupSink& sink) {
    if (shading) {
        SetupTrianglesT<true>(b, albedo, shading, vp, sink);
    } else {
        SetupTrianglesT<false>(b, albedo, shading, vp, sink);
    }
}

}  // namespace HWY_NAMESPACE
}  // namespace obscura::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "core/simd_dispatch.h"

namespace obscura::detail {
HWY_EXPORT(SetupTriangles);

SetupTrianglesFn setupKernel(SimdTarget target) { return pickKernel(HWY_DISPATCH_TABLE(SetupTriangles), target); }

}  // namespace obscura::detail
#endif
