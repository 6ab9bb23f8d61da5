#pragma once
// Built-in procedural scenes, generated in code (nothing is loaded from disk).
#include <optional>
#include <string>
#include <vector>

#include "obscura/scene.h"

namespace obscura {

struct BuiltinSceneInfo {
    const char* name;
    const char* description;
};

//! Every built-in scene, the default one ("default") first.
const std::vector<BuiltinSceneInfo>& builtinScenes();

//! Builds the named scene. `detail` scales tessellation: 1 gives the documented
//! triangle counts (the default scene has >= 250k triangles), 8 about 2M.
//! Returns nullopt for an unknown name.
std::optional<Scene> makeBuiltinScene(const std::string& name, float detail = 1.0f);

}  // namespace obscura
