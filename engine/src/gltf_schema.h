#pragma once
// What tinygltf passes over in silence: a field of the wrong JSON type is
// skipped as if absent, and an extension it does not know is kept as opaque
// JSON. These checks read the document itself and name every such field by its
// JSON path, with what the loader does instead, as warnings.
#include <string>
#include <vector>

namespace obscura::detail {

//! The JSON text of a .gltf file, or the JSON chunk of a .glb (its header and
//! that chunk are all that is read); empty when there is none.
std::string readGltfJson(const std::string& path, bool binary);

//! Warnings for the fields of the glTF 2.0 schema whose JSON type (or, for
//! indices, range) is wrong, for each extension in extensionsUsed that
//! Obscura does not implement, and for each material feature it does not draw.
//! A document that is not JSON gives no warnings (tinygltf reports it).
std::vector<std::string> gltfSchemaWarnings(const std::string& jsonText);

}  // namespace obscura::detail
