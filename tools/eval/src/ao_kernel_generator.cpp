#include "obscura/ao_kernel_generator.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace obscura {
namespace {

// SplitMix64 (Steele et al. 2014): a counter-based generator, the same on every platform.
uint64_t splitmix(uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

double uniform01(uint64_t counter) { return double(splitmix(counter) >> 11) * (1.0 / 9007199254740992.0); }

struct P {
    double x, y, z;
};

}  // namespace

std::vector<glm::vec3> generateAoKernel(int n) {
    n = std::max(n, 1);
    std::vector<P> p;
    uint64_t counter = 0x0B5C0A0ull * uint64_t(n);
    while (int(p.size()) < n) {  // rejection sampling in the cube
        const double x = 2 * uniform01(counter++) - 1, y = 2 * uniform01(counter++) - 1, z = 2 * uniform01(counter++) - 1;
        if (x * x + y * y + z * z < 0.81) p.push_back({x, y, z});
    }
    std::vector<P> force(static_cast<size_t>(n));
    const double step0 = 0.05 / std::cbrt(double(n));
    for (int iter = 0; iter < 200; ++iter) {
        for (int i = 0; i < n; ++i) {
            P f{0, 0, 0};
            for (int j = 0; j < n; ++j) {
                if (j == i) continue;
                const double dx = p[size_t(i)].x - p[j].x, dy = p[size_t(i)].y - p[j].y, dz = p[size_t(i)].z - p[j].z;
                const double d2 = dx * dx + dy * dy + dz * dz + 1e-12;
                const double inv = 1.0 / (d2 * std::sqrt(d2));
                f.x += dx * inv; f.y += dy * inv; f.z += dz * inv;
            }
            // The boundary pushes back: a mirror charge at the sphere.
            const double r = std::sqrt(p[size_t(i)].x * p[size_t(i)].x + p[size_t(i)].y * p[size_t(i)].y + p[size_t(i)].z * p[size_t(i)].z) + 1e-12;
            const double gap = std::max(1.0 - r, 1e-3);
            const double push = 0.02 * double(n) / (gap * gap);
            f.x -= p[size_t(i)].x / r * push; f.y -= p[size_t(i)].y / r * push; f.z -= p[size_t(i)].z / r * push;
            force[size_t(i)] = f;
        }
        const double step = step0 * (1.0 - double(iter) / 200.0);
        for (int i = 0; i < n; ++i) {
            const P& f = force[size_t(i)];
            const double len = std::sqrt(f.x * f.x + f.y * f.y + f.z * f.z) + 1e-12;
            p[size_t(i)].x += f.x / len * step; p[size_t(i)].y += f.y / len * step; p[size_t(i)].z += f.z / len * step;
            const double r = std::sqrt(p[size_t(i)].x * p[size_t(i)].x + p[size_t(i)].y * p[size_t(i)].y + p[size_t(i)].z * p[size_t(i)].z);
            if (r > 0.98) { p[size_t(i)].x *= 0.98 / r; p[size_t(i)].y *= 0.98 / r; p[size_t(i)].z *= 0.98 / r; }
        }
    }
    std::vector<glm::vec3> out;
    for (const P& q : p) {
        const double r = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
        const double s = r > 0 ? std::pow(r, 1.25) / r : 0.0;
        out.emplace_back(float(q.x * s), float(q.y * s), float(q.z * s));
    }
    return out;
}

double kernelEnergy(const std::vector<glm::vec3>& pts) {
    double e = 0;
    for (size_t i = 0; i < pts.size(); ++i)
        for (size_t j = i + 1; j < pts.size(); ++j) {
            const glm::vec3 d = pts[i] - pts[j];
            e += 1.0 / std::sqrt(double(d.x) * d.x + double(d.y) * d.y + double(d.z) * d.z);
        }
    return e;
}

double kernelMinDistance(const std::vector<glm::vec3>& pts) {
    double m = std::numeric_limits<double>::max();
    for (size_t i = 0; i < pts.size(); ++i)
        for (size_t j = i + 1; j < pts.size(); ++j) {
            const glm::vec3 d = pts[i] - pts[j];
            m = std::min(m, std::sqrt(double(d.x) * d.x + double(d.y) * d.y + double(d.z) * d.z));
        }
    return m;
}

}  // namespace obscura
