#pragma once
// Bounds-checked reading of glTF accessors into float or uint32 arrays.
#include <cstdint>
#include <string>
#include <vector>

#include <tiny_gltf.h>

#include "obscura/status.h"

namespace obscura::gltf {

//! Reads accessor `index` as `components` floats per element (normalized
//! integer components are converted per the glTF spec; sparse substitution is
//! applied). Fails with a message naming `accessors[index]`.
Status readFloats(const tinygltf::Model& model, int index, int components, std::vector<float>* out);

//! Reads a SCALAR unsigned-integer accessor (u8, u16, u32) as indices.
Status readIndices(const tinygltf::Model& model, int index, std::vector<uint32_t>* out);

//! Number of elements of accessor `index`, or an error when it does not exist.
Status accessorCount(const tinygltf::Model& model, int index, size_t* count);

}  // namespace obscura::gltf
