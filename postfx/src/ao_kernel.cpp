#include "ao_kernel.h"

namespace obscura {
namespace {
#include "ao_kernel_tables.inc"
}  // namespace

AoKernelView builtinAoKernel(int numSamples) {
    for (const auto& t : kBuiltinKernels)
        if (t.numSamples == numSamples) return {t.xyz, t.numSamples};
    return {};
}

}  // namespace obscura
