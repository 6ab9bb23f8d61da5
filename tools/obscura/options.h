#pragma once
// Command-line options shared by `obscura render` and `obscura bench`.
#include <optional>
#include <string>
#include <vector>

#include "obscura/frame_renderer.h"
#include "obscura/gltf_loader.h"
#include "obscura/scene.h"

namespace obscura::cli {

enum ExitCode { kExitOk = 0, kExitFailure = 1, kExitUsage = 2, kExitBadInput = 3, kExitOutput = 4 };

struct CameraOverrides {
    std::optional<glm::vec3> eye, target, up;
    std::optional<float> fov, nearPlane, farPlane;
    std::optional<float> orthoHalfHeight;  //!< --ortho: an orthographic camera of this half height
};

// The library's AO defaults with radius 0: the renderer then scales it to the scene.
inline AoSettings sceneScaledAo() {
    AoSettings s;
    s.radius = 0.0f;
    return s;
}

struct CommonOptions {
    std::string scene = "default";  // built-in name or a .gltf/.glb path
    int gltfScene = -1;             // --scene N
    int gltfCamera = -1;            // --camera N
    std::string output;  // empty: command default
    int width = 1280, height = 720;
    unsigned threads = 0;  // 0: all hardware threads
    SimdTarget simd = SimdTarget::kBest;
    float detail = 1.0f;
    CameraOverrides camera;
    AoSettings ao = sceneScaledAo();  // --ao-* / --blur-* / --upsample / --no-ao
    bool aoOnly = false;   // --view ao
    std::vector<std::string> aovs;  // --aov LIST
    bool hash = false;     // --hash
    bool clusterCulling = true;  // --no-cluster-culling, --cluster-culling
    bool antialias = true;       // --aa on|off
    float lodPixelError = 0.0f;  // --lod PIXELS (--preset low: 1)
    bool aoReference = false;  // --ao reference
    int referenceRays = 256;   // --ao-reference-rays
    int frames = 1;            // render --frames N (temporal accumulation)
    float orbitStep = 0.0f;    // render --orbit-step DEG: turn the eye about the target each frame, write every frame
    std::string cameraJson;    // render --camera-json FILE
    bool hashOnly = false;     // render --hash-only: the hash lines, no files
    bool help = false;
};

//! The AOV names, comma-separated, as the usage messages list them.
inline constexpr const char* kAovNames =
    "depth, normal, albedo, ao, ao-raw, ao-half, coverage, instance, semantic, mesh, material, node, primitive";
bool isAovName(const std::string& name);

//! Parses argv[first..]; `extra` is called for options the command adds
//! (returns the number of arguments it consumed, 0 if unknown, -1 on a bad value,
//! after writing what it expected to *expected, e.g. "an integer in [1, 4096]").
//! Returns an error message, or an empty string on success.
std::string parseCommon(int argc, char** argv, int first, CommonOptions& out,
                        int (*extra)(int argc, char** argv, int i, void* ctx, std::string* expected) = nullptr, void* ctx = nullptr);

//! Help text for the shared options.
const char* commonOptionsHelp();

struct LoadedScene {
    Scene scene;
    std::vector<GltfCamera> cameras;
    std::vector<std::string> warnings;
    std::vector<GltfInstanceInfo> instances;  //!< a glTF file's, one per instance; empty for built-in scenes
    size_t numNodes = 0, numTextures = 0;
    double loadMs = 0;
};

//! Loads a built-in scene or a glTF file; prints the error and returns the exit code (kExitOk on success).
int loadScene(const CommonOptions& opt, LoadedScene* out, bool printWarnings = true);

//! The chosen camera (--camera N, else the scene's default, else the
//! bounding-sphere view) with the flag overrides applied. Prints the error and
//! returns the exit code: kExitUsage for --camera naming a camera the file does
//! not have or flags giving an invalid camera, kExitBadInput when the scene's
//! own camera is unusable and the flags do not replace it.
int resolveCamera(const LoadedScene& scene, const CommonOptions& opt, Camera* out);

//! The renderer settings the shared options describe (size, SIMD target, AO, view).
FrameSettings frameSettings(const CommonOptions& opt);

//! The camera as flags that reproduce it.
std::string cameraFlags(const Camera& camera);

bool parseVec3(const std::string& text, glm::vec3* out);

}  // namespace obscura::cli
