#include "obscura/composite.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/geometric.hpp>

namespace obscura {

float srgbToLinear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }
float linearToSrgb(float c) {
    c = std::clamp(c, 0.0f, 1.0f);
    return c <= 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

namespace {

// 8-bit sRGB -> linear; built once, immutable afterwards.
const std::array<float, 256>& decodeTable() {
    static const std::array<float, 256> table = [] {
        std::array<float, 256> t{};
        for (int i = 0; i < 256; ++i) t[i] = srgbToLinear(float(i) / 255.0f);
        return t;
    }();
    return table;
}

// Linear -> 8-bit sRGB through a 4096-entry table: exact to the nearest code
// for every input, since 4096 steps are finer than sRGB's smallest code step.
const std::array<uint8_t, 4097>& encodeTable() {
    static const std::array<uint8_t, 4097> table = [] {
        std::array<uint8_t, 4097> t{};
        for (int i = 0; i <= 4096; ++i) t[i] = uint8_t(std::lround(linearToSrgb(float(i) / 4096.0f) * 255.0f));
        return t;
    }();
    return table;
}

struct CompositeJob {
    const GBufferConstView* gb;
    const float* ao;
    int aoStride;
    const CompositeSettings* s;
    glm::vec3 light;
    uint32_t* out;
    int outStride;
    int rowsPerTask;
};

void compositeRows(void* ctx, uint32_t task) {
    const CompositeJob& j = *static_cast<const CompositeJob*>(ctx);
    const auto& dec = decodeTable();
    const auto& enc = encodeTable();
    const GBufferConstView& gb = *j.gb;
    const int y0 = int(task) * j.rowsPerTask, y1 = std::min(gb.height, y0 + j.rowsPerTask);
    for (int y = y0; y < y1; ++y) {
        for (int x = 0; x < gb.width; ++x) {
            const size_t i = size_t(y) * gb.stride + x;
            uint32_t& o = j.out[size_t(y) * j.outStride + x];
            if (gb.primId[i] == kNoPrimitive) {
                o = j.s->background;
                continue;
            }
            const glm::vec3 n = decodeOctahedral(gb.normal[i]);
            const float ao = j.ao ? j.ao[size_t(y) * j.aoStride + x] : 1.0f;
            const float ndotl = std::max(0.0f, glm::dot(n, j.light));
            const glm::vec3 light = j.s->ambientColor * ao + j.s->lightColor * ndotl;
            const uint32_t a = gb.albedo[i];
            uint32_t rgb = 0;
            for (int c = 0; c < 3; ++c) {
                const float lin = dec[(a >> (8 * c)) & 0xFF] * light[c];
                const int code = int(std::min(lin, 1.0f) * 4096.0f + 0.5f);
                rgb |= uint32_t(enc[std::clamp(code, 0, 4096)]) << (8 * c);
            }
            o = rgb | 0xFF000000u;
        }
    }
}

}  // namespace

void composite(const GBufferConstView& gbuffer, const float* ao, int aoStride, const CompositeSettings& settings,
               uint32_t* out, int outStride, Scheduler& scheduler) {
    CompositeJob job{&gbuffer, ao, aoStride, &settings, glm::normalize(settings.lightDirView), out, outStride, 16};
    const uint32_t tasks = uint32_t((gbuffer.height + job.rowsPerTask - 1) / job.rowsPerTask);
    scheduler.parallelFor(tasks, compositeRows, &job);
}

}  // namespace obscura
