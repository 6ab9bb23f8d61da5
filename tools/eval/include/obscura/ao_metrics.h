#pragma once
// Error metrics between an AO estimate A and a reference B over a pixel mask.
#include <cstdint>
#include <string>
#include <vector>

#include "obscura/status.h"

namespace obscura {

struct AoErrorMetrics {
    uint64_t pixels = 0;  //!< pixels in the mask
    double rmse = 0;      //!< sqrt(mean((A - B)^2))
    double bias = 0;      //!< mean(A - B)
    double pearson = 0;   //!< correlation of A and B
    double ssim = 0;      //!< mean SSIM (Wang et al. 2004), 11x11 Gaussian window, sigma 1.5, over the mask
    double fitRmse = 0;   //!< RMSE after the least-squares affine fit a*A + b of A to B
    double fitScale = 1, fitOffset = 0;
};

//! a, b: width x height planes (tightly packed); mask: nullptr = every pixel,
//! else pixels whose mask value is > 0.
AoErrorMetrics aoErrorMetrics(const float* a, const float* b, const float* mask, int width, int height);

}  // namespace obscura
