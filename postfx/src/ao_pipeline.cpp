#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include <hwy/aligned_allocator.h>

#include "ao_passes.h"
#include "obscura/ao.h"
#include "obscura/ao_kernel.h"

namespace obscura {
namespace {

using detail::AoFrame;

double msSince(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

Status invalid(const std::string& field, const std::string& what) {
    return Status::error(StatusCode::kInvalidArgument, "AoSettings." + field + ": " + what);
}

// Blur taps: positions and weights. Uniform: (i - K/2) * stride. Importance
// sampled (after icastano's comment on the article): positions t|t|R with
// t in [-1, 1] and R the uniform comb's reach, so taps crowd the centre; each
// weight is the Gaussian times the spacing around its tap, so the sum still
// approximates the same Gaussian integral.
void makeTaps(const AoSettings& s, AoFrame& f) {
    const int k = s.blurTaps, halfTaps = k / 2;
    const float reach = float(halfTaps * s.blurStride);
    const float sigma = std::max(1.0f, reach) * 0.5f;
    f.numTaps = k;
    float pos[detail::kMaxTaps];  // on the stack: run() allocates nothing per frame
    for (int i = 0; i < k; ++i) {
        if (s.blurImportance && halfTaps > 0) {
            const float t = float(i - halfTaps) / float(halfTaps);
            pos[i] = std::round(t * std::fabs(t) * reach);
        } else {
            pos[i] = float((i - halfTaps) * s.blurStride);
        }
    }
    for (int i = 0; i < k; ++i) {
        const float p = pos[i];
        float spacing = 1.0f;
        if (s.blurImportance && k > 1) {
            const float lo = i > 0 ? pos[i - 1] : p - (pos[1] - pos[0]);
            const float hi = i + 1 < k ? pos[i + 1] : p + (pos[k - 1] - pos[k - 2]);
            spacing = std::max(0.5f * (hi - lo), 1.0f);
        }
        f.tapOffset[i] = int(p);
        f.tapWeight[i] = std::exp(-p * p / (2.0f * sigma * sigma)) * spacing;
    }
}

}  // namespace

AoSettings aoPreset(AoPreset preset) {
    AoSettings s;
    switch (preset) {
        case AoPreset::kQuality:
            s.sampleCount = 32;
            s.blurTaps = 11;
            break;
        case AoPreset::kBalanced: break;
        case AoPreset::kLow:
            s.resolution = AoResolution::kQuarter;
            s.sampleCount = 8;
            s.blurTaps = 7;
            s.blurStride = 3;
            break;
    }
    return s;
}

Status validateAoSettings(const AoSettings& s) {
    if (!builtinAoKernel(s.sampleCount).xyz) return invalid("sampleCount", "must be 4, 8, 12, 16, 24, 32 or 64");
    if (!(s.radius > 0.0f) || !std::isfinite(s.radius)) return invalid("radius", "must be a positive number");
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

struct AoPipeline::Impl {
    detail::AoKernels kernels{};
    float rotCos[detail::kNumRotations], rotSin[detail::kNumRotations];
    hwy::AlignedFreeUniquePtr<float[]> lowPlanes;  // depth, nx, ny, nz, aoRaw, aoTmp, aoBlur
    size_t lowCapacity = 0;
    uint64_t lowLayout = 0;  // stride and height the margins were cleared for
    std::vector<float> full;
    AoFrame frame{};
    int bandRows = 8;
    bool haveOutput = false;
};

AoPipeline::AoPipeline(SimdTarget simd) : mImpl(std::make_unique<Impl>()) {
    SimdTarget t = resolveSimdTarget(simd);
    if (!simdTargetSupported(t)) t = resolveSimdTarget(SimdTarget::kBest);
    mImpl->kernels = detail::aoKernels(t);
    for (int i = 0; i < detail::kNumRotations; ++i) {
        const double a = 2.0 * 3.14159265358979323846 * double(i) / detail::kNumRotations;
        mImpl->rotCos[i] = float(std::cos(a));
        mImpl->rotSin[i] = float(std::sin(a));
    }
}

AoPipeline::~AoPipeline() = default;

Status AoPipeline::run(const GBufferConstView& gb, const AoCamera& camera, const AoSettings& s, Scheduler& scheduler,
                       AoTimings* timingsOut) {
    if (Status v = validateAoSettings(s); !v.ok()) return v;
    if (gb.width < 1 || gb.height < 1 || !gb.depth || !gb.normal)
        return Status::error(StatusCode::kInvalidArgument, "AoPipeline: empty G-buffer");
    if (!(camera.focalX > 0.0f) || !(camera.focalY > 0.0f))
        return Status::error(StatusCode::kInvalidArgument, "AoCamera: focal lengths must be positive");
    Impl& m = *mImpl;
    AoFrame& f = m.frame;
    const int factor = int(s.resolution);
    f.fullW = gb.width;
    f.fullH = gb.height;
    f.fullStride = gb.stride;
    f.fullDepth = gb.depth;
    f.fullNormal = gb.normal;
    f.factor = factor;
    f.w = (gb.width + factor - 1) / factor;
    f.h = (gb.height + factor - 1) / factor;
    f.stride = detail::kMargin + (f.w + detail::kPad - 1) / detail::kPad * detail::kPad + detail::kMargin;
    const size_t planeSize = size_t(f.stride) * size_t(f.h);
    if (m.lowCapacity < planeSize * 7) {
        m.lowPlanes = hwy::AllocateAligned<float>(planeSize * 7);
        m.lowCapacity = planeSize * 7;
        m.lowLayout = 0;
    }
    // Margins must read as background (depth 0). The passes never store into
    // them (rows are padded to kPad >= any vector length), so clearing once per
    // layout is enough.
    const uint64_t layout = (uint64_t(f.stride) << 32) | uint64_t(f.h);
    if (m.lowLayout != layout) {
        std::fill(m.lowPlanes.get(), m.lowPlanes.get() + planeSize * 7, 0.0f);
        m.lowLayout = layout;
    }
    float* base = m.lowPlanes.get() + detail::kMargin;
    f.depth = base;
    f.nx = base + planeSize;
    f.ny = base + 2 * planeSize;
    f.nz = base + 3 * planeSize;
    f.aoRaw = base + 4 * planeSize;
    f.aoTmp = base + 5 * planeSize;
    f.aoBlur = base + 6 * planeSize;
    m.full.resize(size_t(gb.width) * size_t(gb.height));
    f.aoFull = m.full.data();

    f.focalX = camera.focalX;
    f.focalY = camera.focalY;
    f.invFocalX = 1.0f / camera.focalX;
    f.invFocalY = 1.0f / camera.focalY;
    f.radius = s.radius;
    f.biasWorld = s.bias * s.radius;
    f.intensity = s.intensity;
    f.power = s.power;
    const AoKernelView kernel = builtinAoKernel(s.sampleCount);
    f.numSamples = kernel.numSamples;
    f.kernel = kernel.xyz;
    f.flip = s.flipKernel;
    f.noise = s.noise;
    f.rotCos = m.rotCos;
    f.rotSin = m.rotSin;
    f.blurMode = s.blurMode;
    f.blurStride = s.blurStride;
    f.blurJitter = s.blurJitter && s.blurStride > 1;
    f.depthSigma = s.blurDepthSigma;
    f.normalSquarings = int(std::lround(std::log2(std::clamp(s.blurNormalPower, 1.0f, 16.0f))));
    f.upsample = s.upsample;
    makeTaps(s, f);

    struct Job {
        const AoFrame* f;
        detail::AoRowsFn fn;
        int rows, bandRows;
    };
    auto runPass = [&](detail::AoRowsFn fn, int rows) {
        Job job{&f, fn, rows, m.bandRows};
        const uint32_t bands = uint32_t((rows + m.bandRows - 1) / m.bandRows);
        scheduler.parallelFor(
            bands,
            [](void* ctx, uint32_t band) {
                const Job& j = *static_cast<const Job*>(ctx);
                const int y0 = int(band) * j.bandRows;
                j.fn(*j.f, y0, std::min(j.rows, y0 + j.bandRows));
            },
            &job);
    };
    AoTimings t;
    auto t0 = std::chrono::steady_clock::now();
    if (!s.enabled) {
        std::fill(m.full.begin(), m.full.end(), 1.0f);
        for (float* p : {f.aoRaw, f.aoBlur})
            for (int y = 0; y < f.h; ++y) std::fill(p + size_t(y) * size_t(f.stride), p + size_t(y) * size_t(f.stride) + size_t(f.w), 1.0f);
    } else {
        runPass(m.kernels.downsample, f.h);
        t.downsampleMs = msSince(t0);
        t0 = std::chrono::steady_clock::now();
        runPass(m.kernels.ao, f.h);
        t.aoMs = msSince(t0);
        t0 = std::chrono::steady_clock::now();
        runPass(m.kernels.blurH, f.h);
        runPass(m.kernels.blurV, f.h);
        t.blurMs = msSince(t0);
        t0 = std::chrono::steady_clock::now();
        runPass(m.kernels.upsample, f.fullH);
        t.upsampleMs = msSince(t0);
    }
    m.haveOutput = true;
    if (timingsOut) *timingsOut = t;
    return Status::success();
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
    return {f.aoFull, f.fullW, f.fullH, f.fullW};
}

}  // namespace obscura
