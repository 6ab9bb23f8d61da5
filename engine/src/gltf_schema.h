#pragma once
// What tinygltf passes over in silence: a field of the wrong JSON type is
// skipped as if absent, and an extension it does not know is kept as opaque
// JSON. These checks read the document itself and name every such field by its
// JSON path, with what the loader does instead, as warnings.
#include <string>
#include <vector>

namespace obscura::detail {

//! What the file's JSON says before tinygltf parses it (tinygltf fails on some
//! files, Draco-compressed or glTF 1.0, before it reports what they need). The
//! JSON is read once: the whole .gltf, or the header and JSON chunk of a .glb.
struct GltfPreflight {
    //! glTF 1.0: the binary header says 1, asset.version starts with "1.", or
    //! (1.0 made "asset" optional) the top-level collections are objects keyed by id.
    bool gltf1 = false;
    std::vector<std::string> extensionsRequired;
    //! Fields of the glTF 2.0 schema whose JSON type (or, for indices, range) is
    //! wrong, extensions in extensionsUsed that Obscura does not implement,
    //! material features it does not draw. None for a document that is not
    //! JSON (tinygltf reports it).
    std::vector<std::string> warnings;
    //! Problems that stop the load before tinygltf sees the file: an image's buffer
    //! view reaching past its buffer's byteLength (tinygltf hands such a view's bytes
    //! to the image decoder unchecked).
    std::vector<std::string> errors;
};
GltfPreflight preflightGltf(const std::string& path, bool binary);

}  // namespace obscura::detail
