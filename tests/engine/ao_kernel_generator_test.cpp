// The SSAO kernel generator (tools/eval): the built-in tables are exactly what
// it generates, inside the unit ball, and better spread than random sets.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include <glm/geometric.hpp>

#include "ao_kernel.h"
#include "obscura/ao.h"
#include "obscura/ao_kernel_generator.h"

namespace obscura {
namespace {

TEST(AoKernelGenerator, BuiltInTablesRegenerateAndBeatRandomSets) {
    for (int n : kAoKernelSizes) {
        const std::vector<glm::vec3> k = generateAoKernel(n);
        const AoKernelView table = builtinAoKernel(n);
        ASSERT_EQ(table.numSamples, n);
        for (int i = 0; i < n; ++i) {
            EXPECT_EQ(table.xyz[3 * i], k[size_t(i)].x);
            EXPECT_EQ(table.xyz[3 * i + 1], k[size_t(i)].y);
            EXPECT_EQ(table.xyz[3 * i + 2], k[size_t(i)].z);
            EXPECT_LT(glm::length(k[size_t(i)]), 1.0f) << "inside the unit ball";
        }
        const double e = kernelEnergy(k), d = kernelMinDistance(k);
        for (uint32_t seed = 0; seed < 10; ++seed) {
            std::mt19937 rng(seed);
            std::uniform_real_distribution<float> u(-1, 1);
            std::vector<glm::vec3> r;
            while (int(r.size()) < n) {
                const glm::vec3 p(u(rng), u(rng), u(rng));
                if (glm::dot(p, p) < 1.0f) r.push_back(p);
            }
            EXPECT_LT(e, kernelEnergy(r)) << n << " samples, seed " << seed;
            EXPECT_GT(d, kernelMinDistance(r)) << n << " samples, seed " << seed;
        }
    }
}

}  // namespace
}  // namespace obscura
