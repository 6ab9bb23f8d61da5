// The cluster test of clusters.cpp (clusterCulled), written once with Highway:
// one cluster per lane, its fields gathered from the caller's array, the same
// operations in the same order as the scalar test, so every target decides
// alike.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "cluster_kernel.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/cache_control.h>
#include <hwy/highway.h>

#include <algorithm>
#include <cstddef>
#include <limits>

#include "clusters.h"

HWY_BEFORE_NAMESPACE();
namespace obscura::detail {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using DF = hn::CappedTag<float, 16>;
using DI = hn::RebindToSigned<DF>;

// TriangleCluster as 32-bit fields: 4 integers, then centre, half extent,
// cone axis (3 floats each) and the cone's sine.
constexpr int32_t kStride = int32_t(sizeof(TriangleCluster) / 4);
static_assert(sizeof(TriangleCluster) == 14 * 4, "TriangleCluster must be 14 packed 32-bit fields");
static_assert(offsetof(TriangleCluster, center) == 16 && offsetof(TriangleCluster, halfExtent) == 28 &&
                  offsetof(TriangleCluster, coneAxis) == 40 && offsetof(TriangleCluster, coneSinHalfAngle) == 52,
              "TriangleCluster field order changed: update the field offsets below");
constexpr int kCenter = 4, kHalf = 7, kAxis = 10, kSin = 13;

// Culled lanes of N clusters starting at `clusters`.
HWY_INLINE hn::Mask<DF> cullGroup(const ClusterCullParams& p, const TriangleCluster* clusters) {
    const DF df;
    const DI di;
    const float* base = reinterpret_cast<const float*>(clusters);
    const auto index = hn::Mul(hn::Iota(di, 0), hn::Set(di, kStride));
    auto field = [&](int f) { return hn::GatherIndex(df, base + f, index); };
    const auto cx = field(kCenter), cy = field(kCenter + 1), cz = field(kCenter + 2);
    const auto ex = field(kHalf), ey = field(kHalf + 1), ez = field(kHalf + 2);
    auto S = [&](float v) { return hn::Set(df, v); };
    const auto zero = hn::Zero(df);
    // (ex + ey) + ez is finite: x - x is 0 exactly for finite x, NaN otherwise.
    const auto sumE = hn::Add(hn::Add(ex, ey), ez);
    const auto finite = hn::Eq(hn::Sub(sumE, sumE), zero);
    const auto acx = hn::Abs(cx), acy = hn::Abs(cy), acz = hn::Abs(cz);
    hn::Vec<DF> centre[4], size[4];
    for (int r = 0; r < 4; ++r) {
        const float* m = p.row[r];
        const float* a = p.absRow[r];
        centre[r] = hn::Add(hn::Add(hn::Add(hn::Mul(S(m[0]), cx), hn::Mul(S(m[1]), cy)), hn::Mul(S(m[2]), cz)), S(m[3]));
        const auto reach = hn::Add(hn::Add(hn::Mul(S(a[0]), ex), hn::Mul(S(a[1]), ey)), hn::Mul(S(a[2]), ez));
        size[r] = hn::Add(hn::Add(hn::Add(hn::Add(hn::Mul(S(a[0]), acx), hn::Mul(S(a[1]), acy)), hn::Mul(S(a[2]), acz)), S(a[3])), reach);
    }
    auto outside = hn::Lt(zero, zero);  // all false
    for (int k = 0; k < 7; ++k) {
        const float* a = p.absPlane[k];
        const auto span = hn::Add(hn::Add(hn::Mul(S(a[0]), ex), hn::Mul(S(a[1]), ey)), hn::Mul(S(a[2]), ez));
        const int r = k / 2;
        const auto value = k == 6 ? centre[3] : k % 2 == 0 ? hn::Sub(centre[3], centre[r]) : hn::Add(centre[3], centre[r]);
        const auto magnitude = k == 6 ? size[3] : hn::Add(size[3], size[r]);
        const auto limit = S(k == 6 ? 1e-6f : 0.0f);
        outside = hn::Or(outside, hn::Lt(hn::Add(hn::Add(value, span), hn::Mul(S(1e-4f), magnitude)), limit));
    }
    if (!p.cones) return hn::And(outside, finite);
    const auto ax = field(kAxis), ay = field(kAxis + 1), az = field(kAxis + 2), s = field(kSin);
    const auto hasCone = hn::And(hn::Lt(s, S(1.0f)), hn::Gt(hn::Add(hn::Add(hn::Mul(ax, ax), hn::Mul(ay, ay)), hn::Mul(az, az)), S(0.5f)));
    const auto vx = hn::Sub(cx, S(p.eye[0])), vy = hn::Sub(cy, S(p.eye[1])), vz = hn::Sub(cz, S(p.eye[2]));
    const auto radius = hn::Mul(hn::Sqrt(hn::Add(hn::Add(hn::Mul(ex, ex), hn::Mul(ey, ey)), hn::Mul(ez, ez))), S(1.0001f));
    const auto distance = hn::Sqrt(hn::Add(hn::Add(hn::Mul(vx, vx), hn::Mul(vy, vy)), hn::Mul(vz, vz)));
    const auto facing = hn::Sub(hn::Add(hn::Add(hn::Mul(ax, vx), hn::Mul(ay, vy)), hn::Mul(az, vz)), radius);
    const auto backFacing = hn::And(hasCone, hn::Ge(facing, hn::Mul(s, hn::Add(distance, radius))));
    return hn::And(hn::Or(outside, backFacing), finite);
}

void CullClusters(const ClusterCullParams& p, const TriangleCluster* clusters, uint32_t count, uint8_t* culled) {
    const DF df;
    const size_t N = hn::Lanes(df);
    auto write = [&](hn::Mask<DF> m, uint32_t first, uint32_t n) {
        uint8_t bits[8] = {};
        hn::StoreMaskBits(df, m, bits);
        for (uint32_t l = 0; l < n; ++l) culled[first + l] = (bits[l / 8] >> (l % 8)) & 1u;
    };
    // Whole groups: the flags as the bytes of one vector.
    const DI di;
    const hn::Rebind<uint8_t, DI> d8;
    uint32_t i = 0;
    // Each group's gathers wait on memory: the cache lines of the group two
    // ahead are prefetched.
    const char* bytes = reinterpret_cast<const char*>(clusters);
    const size_t groupBytes = N * sizeof(TriangleCluster), totalBytes = size_t(count) * sizeof(TriangleCluster);
    for (; i + N <= count; i += uint32_t(N)) {
        const size_t ahead = (size_t(i) + 2 * N) * sizeof(TriangleCluster);
        for (size_t b = ahead; b < std::min(ahead + groupBytes, totalBytes); b += 64) hwy::Prefetch(bytes + b);
        const auto flags = hn::And(hn::BitCast(di, hn::VecFromMask(df, cullGroup(p, clusters + i))), hn::Set(di, 1));
        hn::StoreU(hn::DemoteTo(d8, flags), d8, culled + i);
    }
    if (i == count) return;
    // The tail through a padded copy: padding clusters have an infinite box (never culled).
    TriangleCluster pad[16];
    for (TriangleCluster& c : pad) c.halfExtent = glm::vec3(std::numeric_limits<float>::infinity());
    std::copy(clusters + i, clusters + count, pad);
    write(cullGroup(p, pad), i, count - i);
}

}  // namespace HWY_NAMESPACE
}  // namespace obscura::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "core/simd_dispatch.h"

namespace obscura::detail {
HWY_EXPORT(CullClusters);

CullClustersFn clusterKernel(SimdTarget target) { return pickKernel(HWY_DISPATCH_TABLE(CullClusters), target); }

}  // namespace obscura::detail
#endif
