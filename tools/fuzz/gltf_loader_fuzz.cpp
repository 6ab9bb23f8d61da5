// Fuzz target: the glTF/GLB loader on arbitrary bytes. Any Status is fine;
// a crash, a sanitizer report or a hang is a finding.
#include "fuzz_util.h"
#include "obscura/gltf_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    obscura::GltfLoadResult result;
    (void)obscura::loadGltf(obscura::fuzz::writeInput(data, size), {}, &result);
    return 0;
}
