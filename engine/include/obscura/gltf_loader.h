#pragma once
// glTF 2.0 loading (tinygltf): .gltf with external or base64 buffers, and .glb.
//
// Errors name the file, the glTF object (e.g. `accessors[3]`) and the problem.
// Memory: buffers are read by tinygltf (at most the sizes the file declares and
// holds); every accessor is bounds-checked against its buffer before anything is
// allocated for it, so decoded geometry is at most ~4x the buffer bytes (u8
// indices and quantized attributes widen to 32-bit); images are not decoded yet.
#include <string>
#include <vector>

#include "obscura/log.h"
#include "obscura/scene.h"
#include "obscura/status.h"

namespace obscura {

struct GltfLoadOptions {
    int sceneIndex = -1;  //!< glTF scene to load; -1 = the file's default scene (or scene 0)
    LogSink log;          //!< gets each of GltfLoadResult::warnings, and the failure's reason
};

struct GltfCamera {
    std::string name;
    Camera camera;  //!< perspective or orthographic; world-space pose from the node
};

//! Where an instance of the scene came from (for data passes: ids to names).
struct GltfInstanceInfo {
    int node = -1;          //!< glTF node index
    std::string nodeName;   //!< its name, or empty
    std::string meshName;   //!< the glTF mesh's name, or empty
    //! The class of `extras.semantic_id` (an integer >= 0) on the node, else on its
    //! mesh, else the nearest ancestor node's; -1 where none says.
    int semanticId = -1;
};

struct GltfLoadResult {
    Scene scene;
    std::vector<GltfInstanceInfo> instances;  //!< one per scene.instances entry, in its order
    std::vector<GltfCamera> cameras;    //!< in the order the node traversal meets them
    std::vector<std::string> warnings;  //!< every problem that did not stop the load
    size_t numNodes = 0, numTextures = 0;
};

//! True when `path` names a file with a .gltf or .glb extension.
bool isGltfPath(const std::string& path);

//! Loads `path`. On failure the status is kBadInput (malformed file) or
//! kUnsupported (glTF 1.0, or an extension in extensionsRequired we lack).
Status loadGltf(const std::string& path, const GltfLoadOptions& options, GltfLoadResult* out);

}  // namespace obscura
