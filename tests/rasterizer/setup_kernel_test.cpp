// The SIMD triangle set-up (setup_kernel.h) against the scalar one (emitFacing),
// record for record and bit for bit, untextured and textured (u, v planes and
// the mip level), on every SIMD target this CPU has: random
// triangles of every size up to the guard band, vertices on pixel centres and
// tile edges, axis-aligned edges (the top-left tie-break), both facings, and
// triangles that cover no pixel centre (both must drop them); and the drop of
// small boxes against coverage computed from the vertices.
#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <cstring>
#include <random>
#include <vector>

#include "obscura/simd.h"
#include "setup.h"
#include "setup_kernel.h"

namespace obscura::detail {
namespace {

struct Output {
    std::vector<SetupTri> tris;
    std::vector<uint32_t> codes;
    std::vector<SetupTex> texs;
};

struct Sink {
    std::vector<SetupTri> slice, overflow;
    std::vector<SetupTex> texs;
    std::vector<uint32_t> codes;
    SetupSink sink;
    explicit Sink(uint32_t capacity) : slice(capacity), sink{slice.data(), capacity, &overflow, &texs, &codes} {}
    Output take() const { return {std::vector<SetupTri>(sink.data(), sink.data() + sink.count), codes, texs}; }
};

struct Triangle {
    ScreenVertex v[3];
    bool back;
    uint32_t primId;
};

ScreenVertex randomVertex(std::mt19937& rng, int32_t cx, int32_t cy, int32_t spread, int32_t limit) {
    std::uniform_int_distribution<int32_t> off(-spread, spread);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    ScreenVertex s;
    s.X = std::clamp(cx + off(rng), -limit, limit);
    s.Y = std::clamp(cy + off(rng), -limit, limit);
    if (rng() % 8 == 0) s.X = (s.X & ~255) + 128;  // on a pixel centre
    if (rng() % 8 == 0) s.Y = (s.Y & ~(64 * 256 - 1));  // on a tile edge
    s.invW = std::exp(3.0f * u(rng));
    s.nOverW = glm::vec3(u(rng), u(rng), u(rng)) * s.invW;
    s.uvOverW = glm::vec2(4.0f * u(rng), 4.0f * u(rng)) * s.invW;
    return s;
}

std::vector<Triangle> randomTriangles(const ViewportParams& vp, uint32_t seed, size_t count) {
    std::mt19937 rng(seed);
    const int32_t limit = (vp.width > vp.height ? vp.width : vp.height) * 256 + kGuardBandPixels * 256 - 1;
    std::vector<Triangle> out;
    while (out.size() < count) {
        // Sizes from sub-pixel to the guard band, around points on and off screen.
        const int32_t spread = int32_t(1) << (rng() % 23);
        const int32_t cx = int32_t(rng() % uint32_t(vp.width * 256 + 512)) - 256;
        const int32_t cy = int32_t(rng() % uint32_t(vp.height * 256 + 512)) - 256;
        ScreenVertex a = randomVertex(rng, cx, cy, spread, limit), b = randomVertex(rng, cx, cy, spread, limit),
                     c = randomVertex(rng, cx, cy, spread, limit);
        if (rng() % 6 == 0) b.Y = a.Y;  // horizontal edge
        if (rng() % 6 == 0) c.X = a.X;  // vertical edge
        const uint32_t primId = uint32_t(out.size());
        cullTriangle(a, b, c, CullMode::kNone, [&](const ScreenVertex& p, const ScreenVertex& q, const ScreenVertex& r, bool back, int64_t) {
            out.push_back({{p, q, r}, back, primId});
        });
    }
    return out;
}

int64_t doubledArea(const Triangle& t) {
    const ScreenVertex &a = t.v[0], &b = t.v[1], &c = t.v[2];
    const int64_t area = int64_t(b.X - a.X) * int64_t(c.Y - a.Y) - int64_t(b.Y - a.Y) * int64_t(c.X - a.X);
    return area;
}

Output scalarSetUp(const std::vector<Triangle>& tris, const ViewportParams& vp, uint32_t albedo, const DrawShading* shading) {
    Sink s(uint32_t(tris.size()));
    for (const Triangle& t : tris) emitFacing(t.v[0], t.v[1], t.v[2], t.back, doubledArea(t), t.primId, albedo, shading, vp, s.sink);
    return s.take();
}

Output batchedSetUp(SetupTrianglesFn kernel, const std::vector<Triangle>& tris, const ViewportParams& vp, uint32_t albedo,
                    const DrawShading* shading) {
    // A small capacity makes the sink spill into its overflow vector midway.
    Sink s(uint32_t(tris.size() / 3));
    SetupBatch batch;
    size_t n = 0;
    for (const Triangle& t : tris) {
        batch.add(t.v[0], t.v[1], t.v[2], t.back, doubledArea(t), t.primId);
        // Flush at uneven points too: partial vectors are padded.
        if (batch.count == kSetupBatch || (++n % 37) == 0) kernel(batch, albedo, shading, vp, s.sink);
    }
    kernel(batch, albedo, shading, vp, s.sink);
    return s.take();
}

void expectSameTexturing(const Output& got, const Output& expected) {
    ASSERT_EQ(got.texs.size(), expected.texs.size());
    for (size_t i = 0; i < got.texs.size(); ++i) {
        const SetupTex &g = got.texs[i], &e = expected.texs[i];
        ASSERT_EQ(g.shading, e.shading);
        ASSERT_EQ(std::memcmp(&g.u, &e.u, sizeof(Plane)), 0) << "u plane of textured triangle " << i;
        ASSERT_EQ(std::memcmp(&g.v, &e.v, sizeof(Plane)), 0) << "v plane of textured triangle " << i;
        ASSERT_EQ(std::memcmp(&g.lod, &e.lod, sizeof(float)), 0) << "mip level of textured triangle " << i << ": " << g.lod << " vs " << e.lod;
    }
}

TEST(SetupKernel, EveryTargetMatchesTheScalarSetUpBitForBit) {
    // A texture's size and level count are all set-up reads of it.
    TextureView texture;
    const uint32_t texel = 0xFFFFFFFFu;
    texture.texels = &texel;
    texture.numLevels = 9;
    texture.levelWidth[0] = 256;
    texture.levelHeight[0] = 128;
    DrawShading shading{&texture, {1.0f, 1.0f, 1.0f, 1.0f}, -1.0f, false, false, false, nullptr, 1.0f, nullptr, 1.0f, nullptr, nullptr};
    for (const auto& size : {std::pair{1920, 1080}, std::pair{37, 23}, std::pair{16384, 16384}, std::pair{1, 1}}) {
        const ViewportParams vp = makeViewport(size.first, size.second);
        const std::vector<Triangle> tris = randomTriangles(vp, uint32_t(size.first * 7 + size.second), 20000);
        for (const Triangle& t : tris) ASSERT_GT(doubledArea(t), 0);
        for (const DrawShading* draw : {static_cast<const DrawShading*>(nullptr), static_cast<const DrawShading*>(&shading)}) {
            SCOPED_TRACE(draw ? "textured" : "untextured");
            const Output expected = scalarSetUp(tris, vp, 0xFF336699u, draw);
            ASSERT_GT(expected.tris.size(), tris.size() / 8) << "too few triangles cover a pixel centre to test much";
            ASSERT_LT(expected.tris.size(), tris.size()) << "no triangle was dropped for covering no pixel centre";
            ASSERT_EQ(expected.texs.size(), draw ? expected.tris.size() : 0u);
            for (SimdTarget target : kAllSimdTargets) {
                if (!simdTargetSupported(target)) continue;
                SCOPED_TRACE(simdTargetName(target));
                const Output got = batchedSetUp(setupKernel(target), tris, vp, 0xFF336699u, draw);
                ASSERT_EQ(got.tris.size(), expected.tris.size());
                ASSERT_EQ(got.codes, expected.codes);
                for (size_t i = 0; i < got.tris.size(); ++i)
                    ASSERT_EQ(std::memcmp(&got.tris[i], &expected.tris[i], sizeof(SetupTri)), 0)
                        << "triangle " << i << " (primitive " << expected.tris[i].primId << ") of " << size.first << "x" << size.second;
                expectSameTexturing(got, expected);
            }
        }
    }
}

// Whether pixel centre (px, py) is inside, computed from the vertices alone:
// the edge functions in fixed point at the centre, a zero counting for top
// and left edges only.
bool coversCentre(const Triangle& t, int px, int py) {
    const int64_t x = int64_t(px) * 256 + 128, y = int64_t(py) * 256 + 128;
    for (int e = 0; e < 3; ++e) {
        const ScreenVertex &p = t.v[(e + 1) % 3], &q = t.v[(e + 2) % 3];
        const int64_t A = int64_t(p.Y) - q.Y, B = int64_t(q.X) - p.X;
        const int64_t value = A * (x - p.X) + B * (y - p.Y);
        const bool topLeft = A > 0 || (A == 0 && B > 0);
        if (value < 0 || (value == 0 && !topLeft)) return false;
    }
    return true;
}

TEST(SetupKernel, DropsSmallBoxesThatCoverNoPixelCentre) {
    // Triangles under 3 pixels across, anywhere on a small viewport (edges and
    // corners included): both set-ups keep every one that covers a pixel centre
    // and drop every one whose box holds at most 2 x 2 centres but covers none.
    const ViewportParams vp = makeViewport(23, 17);
    std::mt19937 rng(11);
    std::vector<Triangle> tris;
    while (tris.size() < 20000) {
        const int32_t spread = 64 + int32_t(rng() % 320);
        const int32_t cx = int32_t(rng() % uint32_t(vp.width * 256 + 512)) - 256;
        const int32_t cy = int32_t(rng() % uint32_t(vp.height * 256 + 512)) - 256;
        ScreenVertex v[3];
        for (ScreenVertex& s : v) s = randomVertex(rng, cx, cy, spread, 1 << 20);
        const uint32_t primId = uint32_t(tris.size());
        cullTriangle(v[0], v[1], v[2], CullMode::kNone, [&](const ScreenVertex& p, const ScreenVertex& q, const ScreenVertex& r, bool back, int64_t) {
            tris.push_back({{p, q, r}, back, primId});
        });
    }
    std::vector<char> mustKeep(tris.size()), mustDrop(tris.size());
    size_t dropped = 0, kept = 0;
    for (const Triangle& t : tris) {
        int x0 = INT32_MAX, x1 = INT32_MIN, y0 = INT32_MAX, y1 = INT32_MIN;  // pixel centres inside the box and the viewport
        bool covers = false;
        for (int py = -2; py < vp.height + 2; ++py)
            for (int px = -2; px < vp.width + 2; ++px) {
                const int64_t x = int64_t(px) * 256 + 128, y = int64_t(py) * 256 + 128;
                auto within = [&](int64_t c, int32_t a, int32_t b, int32_t d) { return c >= std::min({a, b, d}) && c <= std::max({a, b, d}); };
                if (px < 0 || py < 0 || px >= vp.width || py >= vp.height || !within(x, t.v[0].X, t.v[1].X, t.v[2].X) ||
                    !within(y, t.v[0].Y, t.v[1].Y, t.v[2].Y))
                    continue;
                x0 = std::min(x0, px), x1 = std::max(x1, px), y0 = std::min(y0, py), y1 = std::max(y1, py);
                covers = covers || coversCentre(t, px, py);
            }
        mustKeep[t.primId] = covers;
        mustDrop[t.primId] = !covers && (x0 > x1 || (x1 - x0 <= 1 && y1 - y0 <= 1));
        dropped += mustDrop[t.primId] && x0 <= x1;
        kept += covers;
    }
    ASSERT_GT(dropped, tris.size() / 10) << "too few small boxes that cover no centre to test much";
    ASSERT_GT(kept, tris.size() / 10);
    auto check = [&](const Output& out) {
        std::vector<char> present(tris.size());
        for (const SetupTri& t : out.tris) present[t.primId] = 1;
        for (size_t i = 0; i < tris.size(); ++i) {
            if (mustKeep[i]) {
                ASSERT_TRUE(present[i]) << "triangle " << i << " covers a pixel centre but was dropped";
            }
            if (mustDrop[i]) {
                ASSERT_FALSE(present[i]) << "triangle " << i << " covers no pixel centre of its small box but was kept";
            }
        }
    };
    check(scalarSetUp(tris, vp, 0xFFFFFFFFu, nullptr));
    for (SimdTarget target : kAllSimdTargets) {
        if (!simdTargetSupported(target)) continue;
        SCOPED_TRACE(simdTargetName(target));
        check(batchedSetUp(setupKernel(target), tris, vp, 0xFFFFFFFFu, nullptr));
    }
}

}  // namespace
}  // namespace obscura::detail
