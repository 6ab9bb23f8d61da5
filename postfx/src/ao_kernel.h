#pragma once
// The built-in SSAO kernels, one per size in kAoKernelSizes (ao.h).
namespace obscura {

struct AoKernelView {
    const float* xyz = nullptr;  //!< numSamples * 3 floats
    int numSamples = 0;
};
//! The table for numSamples, or an empty view for sizes without one.
AoKernelView builtinAoKernel(int numSamples);

}  // namespace obscura
