// The SIMD triangle set-up (setup_kernel.h) against the scalar one (emitFacing),
// record for record and bit for bit, untextured and textured (u, v planes and
// the mip level), on every SIMD target this CPU has: random
// triangles of every size up to the guard band, vertices on pixel centres and
// tile edges, axis-aligned edges (the top-left tie-break), both facings, and
// triangles that cover no pixel centre (both must drop them).
#include <gtest/gtest.h>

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
    DrawShading shading{&texture, {1.0f, 1.0f, 1.0f, 1.0f}, -1.0f};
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
            for (SimdTarget target : {SimdTarget::kScalar, SimdTarget::kSse4, SimdTarget::kAvx2, SimdTarget::kAvx512}) {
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

}  // namespace
}  // namespace obscura::detail
