#pragma once
// The generator of post-fx's built-in SSAO kernels (`obscura kernel` prints
// them as postfx/src/ao_kernel_tables.inc): points inside the unit ball,
// spread by energy minimization and pulled towards the centre, because near
// occluders matter most.
#include <vector>

#include <glm/vec3.hpp>

namespace obscura {

//! Deterministic (fixed seed, fixed iteration count, no FMA):
//! 1. seeded points uniform in the ball (counter-based hash, not std::random);
//! 2. 200 steps of repulsion, energy sum 1/|pi - pj|, with each point's distance
//!    to the sphere also repelling it, so points stay strictly inside;
//! 3. a radial warp r -> r^1.25, which keeps the angular spread but moves points
//!    inwards (radial density ~ r^(-0.4) relative to uniform).
//! The 4x4 tile rotates this one kernel (docs/performance.md says why not 16).
std::vector<glm::vec3> generateAoKernel(int numSamples);

//! Energy (sum over pairs of 1/distance) and smallest pairwise distance.
double kernelEnergy(const std::vector<glm::vec3>& points);
double kernelMinDistance(const std::vector<glm::vec3>& points);

}  // namespace obscura
