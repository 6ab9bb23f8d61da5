#include "obscura/ao_metrics.h"

#include <algorithm>
#include <cmath>

namespace obscura {
namespace {

// Separable Gaussian blur (11 taps, sigma 1.5) with clamped edges: the SSIM window.
std::vector<double> gaussian11(const std::vector<double>& in, int w, int h) {
    double k[11], sum = 0;
    for (int i = 0; i < 11; ++i) sum += (k[i] = std::exp(-double((i - 5) * (i - 5)) / (2.0 * 1.5 * 1.5)));
    for (double& v : k) v /= sum;
    std::vector<double> tmp(in.size()), out(in.size());
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double s = 0;
            for (int i = 0; i < 11; ++i) s += k[i] * in[size_t(y) * size_t(w) + size_t(std::clamp(x + i - 5, 0, w - 1))];
            tmp[size_t(y) * size_t(w) + size_t(x)] = s;
        }
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double s = 0;
            for (int i = 0; i < 11; ++i) s += k[i] * tmp[size_t(std::clamp(y + i - 5, 0, h - 1)) * size_t(w) + size_t(x)];
            out[size_t(y) * size_t(w) + size_t(x)] = s;
        }
    return out;
}

}  // namespace

AoErrorMetrics aoErrorMetrics(const float* a, const float* b, const float* mask, int w, int h) {
    AoErrorMetrics m;
    const size_t n = size_t(w) * size_t(h);
    double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0, sd = 0, sdd = 0;
    for (size_t i = 0; i < n; ++i) {
        if (mask && !(mask[i] > 0.0f)) continue;
        const double x = a[i], y = b[i];
        sa += x; sb += y; saa += x * x; sbb += y * y; sab += x * y;
        sd += x - y; sdd += (x - y) * (x - y);
        ++m.pixels;
    }
    if (m.pixels == 0) return m;
    const double N = double(m.pixels);
    m.rmse = std::sqrt(sdd / N);
    m.bias = sd / N;
    const double va = saa / N - (sa / N) * (sa / N), vb = sbb / N - (sb / N) * (sb / N), cov = sab / N - (sa / N) * (sb / N);
    m.pearson = va > 0 && vb > 0 ? cov / std::sqrt(va * vb) : (va == vb ? 1.0 : 0.0);
    // Least squares: B ~ s*A + o; residual variance = vb - cov^2 / va.
    m.fitScale = va > 0 ? cov / va : 0.0;
    m.fitOffset = sb / N - m.fitScale * sa / N;
    m.fitRmse = std::sqrt(std::max(0.0, vb - (va > 0 ? cov * cov / va : 0.0)));
    // SSIM map from Gaussian-windowed local statistics, averaged over the mask.
    std::vector<double> A(n), B(n), AA(n), BB(n), AB(n);
    for (size_t i = 0; i < n; ++i) {
        A[i] = a[i]; B[i] = b[i]; AA[i] = A[i] * A[i]; BB[i] = B[i] * B[i]; AB[i] = A[i] * B[i];
    }
    const auto mA = gaussian11(A, w, h), mB = gaussian11(B, w, h), mAA = gaussian11(AA, w, h), mBB = gaussian11(BB, w, h),
               mAB = gaussian11(AB, w, h);
    const double C1 = 0.01 * 0.01, C2 = 0.03 * 0.03;
    double ssim = 0;
    for (size_t i = 0; i < n; ++i) {
        if (mask && !(mask[i] > 0.0f)) continue;
        const double ma = mA[i], mb = mB[i];
        const double sa2 = mAA[i] - ma * ma, sb2 = mBB[i] - mb * mb, sab2 = mAB[i] - ma * mb;
        ssim += ((2 * ma * mb + C1) * (2 * sab2 + C2)) / ((ma * ma + mb * mb + C1) * (sa2 + sb2 + C2));
    }
    m.ssim = ssim / N;
    return m;
}

}  // namespace obscura
