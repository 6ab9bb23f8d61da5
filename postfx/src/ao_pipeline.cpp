#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <cstring>

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>
#include <hwy/aligned_allocator.h>

#include "ao_kernel.h"
#include "ao_passes.h"
#include "core/api_guard.h"
#include "core/portable_math.h"
#include "core/timing.h"
#include "obscura/ao.h"
#include "obscura/detail/large_alloc.h"

namespace obscura {
namespace {

using detail::AoFrame;

// depth, nx, ny, nz, aoRaw, aoTmp, aoBlur, occluders (the last one's margins are +inf).
constexpr size_t kLowPlanes = 8;


Status invalid(const std::string& field, const std::string& what) {
    return Status::error(StatusCode::kInvalidArgument, "AoSettings." + field + ": " + what);
}

}  // namespace

AoSettings aoPreset(AoPreset preset) {
    AoSettings s;
    switch (preset) {
        case AoPreset::kQuality:
            // A second slice per pixel, not full resolution: the horizon's error
            // is in the directions a pixel sees.
            s.sampleCount = 16;
            break;
        case AoPreset::kBalanced: break;
        case AoPreset::kLow:
            s.sampleCount = 4;
            break;
    }
    return s;
}

float resolveAoRadius(const AoSettings& s, float sceneRadius) {
    if (s.radius > 0.0f) return s.radius;
    return kAoSceneRadiusFraction * (sceneRadius > 0.0f ? sceneRadius : 1.0f);
}

Status validateAoSettings(const AoSettings& s) {
    if (!builtinAoKernel(s.sampleCount).xyz) return invalid("sampleCount", "must be 4, 8, 12, 16, 24, 32 or 64");
    if (!(s.radius >= 0.0f) || !std::isfinite(s.radius)) return invalid("radius", "must be >= 0 (0: scene-scaled)");
    if (!(s.intensity >= 0.0f) || !std::isfinite(s.intensity)) return invalid("intensity", "must be >= 0");
    if (!(s.power > 0.0f) || !std::isfinite(s.power)) return invalid("power", "must be > 0");
    if (!(s.bias >= 0.0f && s.bias < 1.0f)) return invalid("bias", "must be in [0, 1)");
    if (s.blurTaps < 1 || s.blurTaps > detail::kMaxTaps || s.blurTaps % 2 == 0)
        return invalid("blurTaps", "must be odd, 1 to 31");
    if (s.blurStride < 1 || s.blurStride > 4) return invalid("blurStride", "must be 1 to 4");
    if (!(s.blurDepthSigma > 0.0f)) return invalid("blurDepthSigma", "must be > 0");
    if (!(s.blurNormalPower >= 1.0f && s.blurNormalPower <= 16.0f)) return invalid("blurNormalPower", "must be in [1, 16]");
    return Status::success();
}

// Temporal accumulation (after the article's comments: "temporal feedback in the
// filtering"): each full-resolution pixel is reprojected into the previous frame
// through its depth; the history is kept when the previous depth there matches the
// reprojected depth and the normals agree, and the new frame is averaged in with
// weight 1/n (n capped), so a static view converges to the mean of n rotations.
struct TemporalState {
    std::vector<float> history, next;   // accumulated AO, previous and current frame
    std::vector<float> depth;           // linear depth of the history's frame
    std::vector<uint32_t> normal;       // packed normals of the history's frame
    std::vector<uint16_t> count, nextCount;
    glm::mat4 prevViewProj{1.0f};
    bool valid = false;
};

struct AoPipeline::Impl {
    TemporalState temporal;
    uint32_t frameIndex = 0;
    detail::AoKernels kernels{};
    float rotCos[detail::kNumRotations], rotSin[detail::kNumRotations];
    std::vector<float, detail::LargeAllocator<float>> lowPlanes;  // kLowPlanes planes
    uint64_t lowLayout = 0;  // stride and height the margins were cleared for
    // Full size and low-resolution layout whose output planes hold all ones (AO
    // off), so they are not refilled every frame.
    uint64_t onesFullSize = 0, onesLowLayout = 0;
    std::vector<float, detail::LargeAllocator<float>> full;
    AoFrame frame{};
    std::unique_ptr<detail::AoLaneTables> laneTables = std::make_unique<detail::AoLaneTables>();
    // Rows per task (4, 16 and 32 were no faster).
    int bandRows = 8;
    bool haveOutput = false;
    bool lastTemporal = false;

    static Status run(AoPipeline& self, const GBufferConstView& gb, const AoCamera& camera, const AoSettings& s,
                      Scheduler& scheduler, AoTimings* timingsOut);
    uint64_t bindPlanes(const GBufferConstView& gb);
    void fillOnes(uint64_t layout);
    void runPass(detail::AoRowsFn fn, int rows, Scheduler& scheduler);
};

AoPipeline::AoPipeline(SimdTarget simd) : mImpl(std::make_unique<Impl>()) {
    const SimdTarget t = resolveSimdTarget(simd);
    mImpl->kernels = detail::aoKernels(t);
    for (int i = 0; i < detail::kNumRotations; ++i) {
        const double a = 2.0 * 3.14159265358979323846 * double(i) / detail::kNumRotations;
        mImpl->rotCos[i] = float(portable::cos(a));
        mImpl->rotSin[i] = float(portable::sin(a));
    }
}

AoPipeline::~AoPipeline() = default;

Status AoPipeline::run(const GBufferConstView& gb, const AoCamera& camera, const AoSettings& s, Scheduler& scheduler,
                       AoTimings* timingsOut) {
    return detail::guardStatus("AoPipeline::run", LogSink{}, [&] { return Impl::run(*this, gb, camera, s, scheduler, timingsOut); });
}

Status AoPipeline::Impl::run(AoPipeline& self, const GBufferConstView& gb, const AoCamera& camera, const AoSettings& s,
                             Scheduler& scheduler, AoTimings* timingsOut) {
    if (Status v = validateAoSettings(s); !v.ok()) return v;
    if (gb.width < 1 || gb.height < 1 || !gb.depth || !gb.normal)
        return Status::error(StatusCode::kInvalidArgument, "AoPipeline: empty G-buffer");
    if (!(camera.focalX > 0.0f) || !(camera.focalY > 0.0f))
        return Status::error(StatusCode::kInvalidArgument, "AoCamera: focal lengths must be positive");
    Impl& m = *self.mImpl;
    AoFrame& f = m.frame;
    static_cast<detail::AoConstants&>(f) = detail::makeAoConstants(s, gb.width, gb.height, camera, s.temporal ? m.frameIndex++ : 0);
    f.fullStride = gb.stride;
    f.fullDepth = gb.depth;
    f.fullNormal = gb.normal;
    const uint64_t layout = m.bindPlanes(gb);
    f.rotCos = m.rotCos;
    f.rotSin = m.rotSin;
    f.laneTables = nullptr;
    if (f.noise == AoNoise::kTile4) {
        detail::buildAoLaneTables(f, m.laneTables.get());
        f.laneTables = m.laneTables.get();
    }

    AoTimings t;
    auto t0 = std::chrono::steady_clock::now();
    if (!s.enabled) {
        m.fillOnes(layout);
    } else {
        m.onesFullSize = m.onesLowLayout = 0;  // the passes below overwrite the planes
        m.runPass(m.kernels.downsample, f.h, scheduler);
        t.downsampleMs = detail::msSince(t0);
        t0 = std::chrono::steady_clock::now();
        m.runPass(f.method == AoMethod::kHorizon ? m.kernels.horizon : m.kernels.ao, f.h, scheduler);
        t.aoMs = detail::msSince(t0);
        t0 = std::chrono::steady_clock::now();
        m.runPass(m.kernels.blurH, f.h, scheduler);
        m.runPass(m.kernels.blurV, f.h, scheduler);
        t.blurMs = detail::msSince(t0);
        t0 = std::chrono::steady_clock::now();
        m.runPass(m.kernels.upsample, f.fullH, scheduler);
        t.upsampleMs = detail::msSince(t0);
        if (s.temporal) {
            t0 = std::chrono::steady_clock::now();
            self.accumulate(gb, camera, s, scheduler);
            t.temporalMs = detail::msSince(t0);
        }
    }
    m.lastTemporal = s.enabled && s.temporal;
    m.haveOutput = true;
    if (timingsOut) *timingsOut = t;
    return Status::success();
}

// Points the frame at the low-resolution planes (kLowPlanes of them, margins
// cleared once per layout) and the full-resolution output; returns the layout.
uint64_t AoPipeline::Impl::bindPlanes(const GBufferConstView& gb) {
    const size_t planeSize = size_t(frame.stride) * size_t(frame.h);
    if (lowPlanes.size() < planeSize * kLowPlanes) {
        lowPlanes.resize(planeSize * kLowPlanes);
        lowLayout = 0;
    }
    // Margins must read as background (depth 0; +inf in the occluder plane, which
    // the AO pass's rejected taps read). The passes never store into
    // them (rows are padded to kPad >= any vector length), so clearing once per
    // layout is enough.
    const uint64_t layout = (uint64_t(frame.stride) << 32) | uint64_t(frame.h);
    if (lowLayout != layout) {
        std::fill(lowPlanes.data(), lowPlanes.data() + planeSize * (kLowPlanes - 1), 0.0f);
        std::fill(lowPlanes.data() + planeSize * (kLowPlanes - 1), lowPlanes.data() + planeSize * kLowPlanes,
                  std::numeric_limits<float>::infinity());
        lowLayout = layout;
    }
    float* base = lowPlanes.data() + detail::kMargin;
    frame.depth = base;
    frame.nx = base + planeSize;
    frame.ny = base + 2 * planeSize;
    frame.nz = base + 3 * planeSize;
    frame.aoRaw = base + 4 * planeSize;
    frame.aoTmp = base + 5 * planeSize;
    frame.aoBlur = base + 6 * planeSize;
    frame.occluders = base + 7 * planeSize;
    full.resize(size_t(gb.width) * size_t(gb.height));
    frame.aoFull = full.data();
    return layout;
}

// AO off: the output planes hold ones, refilled only when the layout changes.
void AoPipeline::Impl::fillOnes(uint64_t layout) {
    const uint64_t fullSize = (uint64_t(frame.fullW) << 32) | uint64_t(frame.fullH);
    if (onesFullSize == fullSize && onesLowLayout == layout) return;
    std::fill(full.begin(), full.end(), 1.0f);
    for (float* p : {frame.aoRaw, frame.aoBlur})
        for (int y = 0; y < frame.h; ++y)
            std::fill(p + size_t(y) * size_t(frame.stride), p + size_t(y) * size_t(frame.stride) + size_t(frame.w), 1.0f);
    onesFullSize = fullSize;
    onesLowLayout = layout;
}

// One pass over `rows` rows in bands of bandRows, each band a task.
void AoPipeline::Impl::runPass(detail::AoRowsFn fn, int rows, Scheduler& scheduler) {
    struct Job {
        const AoFrame* f;
        detail::AoRowsFn fn;
        int rows, bandRows;
    };
    Job job{&frame, fn, rows, bandRows};
    const uint32_t bands = uint32_t((rows + bandRows - 1) / bandRows);
    scheduler.parallelFor(
        bands,
        [](void* ctx, uint32_t band) {
            const Job& j = *static_cast<const Job*>(ctx);
            const int y0 = int(band) * j.bandRows;
            j.fn(*j.f, y0, std::min(j.rows, y0 + j.bandRows));
        },
        &job);
}

void AoPipeline::accumulate(const GBufferConstView& gb, const AoCamera& camera, const AoSettings& s, Scheduler& scheduler) {
    Impl& m = *mImpl;
    TemporalState& ts = m.temporal;
    const size_t n = size_t(gb.width) * size_t(gb.height);
    if (ts.history.size() != n) {
        ts.history.assign(n, 1.0f);
        ts.next.assign(n, 1.0f);
        ts.depth.assign(n, 0.0f);
        ts.normal.assign(n, 0u);
        ts.count.assign(n, 0);
        ts.nextCount.assign(n, 0);
        ts.valid = false;
    }
    glm::mat4 view(1.0f), proj(1.0f);
    const bool haveMatrices = camera.view && camera.projection;
    if (haveMatrices) {
        std::memcpy(&view[0][0], camera.view, sizeof(view));
        std::memcpy(&proj[0][0], camera.projection, sizeof(proj));
    }
    struct Job {
        const GBufferConstView* gb;
        const AoSettings* s;
        TemporalState* ts;
        const float* current;
        glm::mat4 worldFromView, prevViewProj;
        float invFx, invFy, shiftX, shiftY;
        bool reproject;
    };
    Job job{&gb,          &s,           &ts, m.frame.aoFull, glm::inverse(view), ts.prevViewProj, 1.0f / camera.focalX, 1.0f / camera.focalY,
            camera.shiftX, camera.shiftY, ts.valid && haveMatrices && !camera.orthographic};
    scheduler.parallelFor(
        uint32_t(gb.height),
        [](void* ctx, uint32_t yy) {
            const Job& j = *static_cast<const Job*>(ctx);
            const GBufferConstView& g = *j.gb;
            TemporalState& t = *j.ts;
            const int y = int(yy), W = g.width, H = g.height;
            for (int x = 0; x < W; ++x) {
                const size_t gi = size_t(y) * size_t(g.stride) + size_t(x), oi = size_t(y) * size_t(W) + size_t(x);
                const float d = g.depth[gi], cur = j.current[oi];
                uint16_t count = 1;
                float ao = cur;
                if (d > 0.0f && j.reproject) {
                    // Relative to where the view axis meets the image (a lens shift).
                    const float ndcX = 2.0f * (float(x) + 0.5f) / float(W) - 1.0f - j.shiftX, ndcY = 1.0f - 2.0f * (float(y) + 0.5f) / float(H) - j.shiftY;
                    const glm::vec4 world = j.worldFromView * glm::vec4(ndcX * d * j.invFx, ndcY * d * j.invFy, -d, 1.0f);
                    const glm::vec4 prev = j.prevViewProj * world;
                    if (prev.w > 1e-6f) {
                        const float px = (prev.x / prev.w * 0.5f + 0.5f) * float(W), py = (0.5f - prev.y / prev.w * 0.5f) * float(H);
                        const int ix = int(std::floor(px)), iy = int(std::floor(py));
                        if (ix >= 0 && iy >= 0 && ix < W && iy < H) {
                            const size_t hi = size_t(iy) * size_t(W) + size_t(ix);
                            const float hd = t.depth[hi];
                            const glm::vec3 n0 = decodeOctahedral(g.normal[gi]), n1 = decodeOctahedral(t.normal[hi]);
                            if (hd > 0.0f && std::fabs(hd - prev.w) < j.s->temporalDepthTolerance * prev.w &&
                                glm::dot(n0, n1) > 0.9f && t.count[hi] > 0) {
                                count = uint16_t(std::min<int>(t.count[hi] + 1, std::max(1, j.s->temporalMaxFrames)));
                                // Neighbourhood clamp (as in temporal anti-aliasing): the history may not
                                // leave the range of this frame's 3x3 neighbourhood. SSAO is view-dependent,
                                // so without it a moving camera drags old occlusion along (seen as streaks
                                // on the floor of an orbit sequence).
                                float lo = cur, hiv = cur;
                                for (int dy = -1; dy <= 1; ++dy)
                                    for (int dx = -1; dx <= 1; ++dx) {
                                        const int sx = std::clamp(x + dx, 0, W - 1), sy = std::clamp(y + dy, 0, H - 1);
                                        if (!(g.depth[size_t(sy) * size_t(g.stride) + size_t(sx)] > 0.0f)) continue;
                                        const float v = j.current[size_t(sy) * size_t(W) + size_t(sx)];
                                        lo = std::min(lo, v);
                                        hiv = std::max(hiv, v);
                                    }
                                const float history = std::clamp(t.history[hi], lo, hiv);
                                ao = history + (cur - history) / float(count);
                            }
                        }
                    }
                }
                t.next[oi] = d > 0.0f ? ao : 1.0f;
                t.nextCount[oi] = d > 0.0f ? count : 0;
            }
        },
        &job);
    // The new frame becomes the history (depth and normals copied: the G-buffer is the caller's).
    ts.history.swap(ts.next);
    ts.count.swap(ts.nextCount);
    for (int y = 0; y < gb.height; ++y) {
        std::memcpy(ts.depth.data() + size_t(y) * size_t(gb.width), gb.depth + size_t(y) * size_t(gb.stride), size_t(gb.width) * 4);
        std::memcpy(ts.normal.data() + size_t(y) * size_t(gb.width), gb.normal + size_t(y) * size_t(gb.stride), size_t(gb.width) * 4);
    }
    ts.prevViewProj = proj * view;
    ts.valid = haveMatrices;
}

PlaneView AoPipeline::aoRaw() const {
    const AoFrame& f = mImpl->frame;
    return {f.aoRaw, f.w, f.h, f.stride};
}
PlaneView AoPipeline::aoHalf() const {
    const AoFrame& f = mImpl->frame;
    return {f.aoBlur, f.w, f.h, f.stride};
}
PlaneView AoPipeline::ao() const {
    const AoFrame& f = mImpl->frame;
    if (mImpl->temporal.valid && mImpl->lastTemporal) return {mImpl->temporal.history.data(), f.fullW, f.fullH, f.fullW};
    return {f.aoFull, f.fullW, f.fullH, f.fullW};
}

void AoPipeline::resetHistory() { mImpl->temporal.valid = false; }

}  // namespace obscura
