#include "options.h"

#include <cstdio>
#include <cstdlib>
#include <chrono>
#include <filesystem>

#include <glm/geometric.hpp>

#include "obscura/builtin_scenes.h"
#include "obscura/frame_renderer.h"

namespace obscura::cli {

bool isAovName(const std::string& name) {
    for (const char* n : {"depth", "normal", "albedo", "ao", "ao-raw", "ao-half", "coverage", "instance", "semantic", "mesh", "material",
                          "node", "primitive"})
        if (name == n) return true;
    return false;
}


bool parseVec3(const std::string& text, glm::vec3* out) {
    float v[3];
    size_t pos = 0;
    for (int i = 0; i < 3; ++i) {
        const size_t comma = text.find(',', pos);
        const std::string part = text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
        char* end = nullptr;
        v[i] = std::strtof(part.c_str(), &end);
        if (part.empty() || *end != '\0' || !std::isfinite(v[i])) return false;
        if (i < 2) {
            if (comma == std::string::npos) return false;
            pos = comma + 1;
        } else if (comma != std::string::npos) {
            return false;
        }
    }
    *out = glm::vec3(v[0], v[1], v[2]);
    return true;
}

namespace {

bool parseFloat(const char* text, float* out) {
    char* end = nullptr;
    const float v = std::strtof(text, &end);
    if (end == text || *end != '\0' || !std::isfinite(v)) return false;
    *out = v;
    return true;
}

bool parseInt(const char* text, long lo, long hi, long* out) {
    char* end = nullptr;
    const long v = std::strtol(text, &end, 10);
    if (end == text || *end != '\0' || v < lo || v > hi) return false;
    *out = v;
    return true;
}

struct OptionResult {
    int used = 0;       // arguments consumed: 0 = not this group's option
    std::string error;  // empty: fine
};

// Output, size, threads, SIMD target, scene detail and camera options.
// Returns how many arguments it used (0: not one of its options) and an error.
OptionResult parseFrameOption(const std::string& a, const char* value, bool hasValue, CommonOptions& out) {
    long n = 0;
    float f = 0;
    glm::vec3 v;
    if (a == "-o" || a == "--output") {
        if (!hasValue) return {1, a + " needs a value"};
        out.output = value;
        return {2, ""};
    }
    if (a == "--width" || a == "--height") {
        if (!hasValue) return {1, a + " needs a value"};
        if (!parseInt(value, 1, kMaxImageSize, &n)) return {2, a + ": expected an integer in [1, 16384], got '" + value + "'"};
        (a == "--width" ? out.width : out.height) = int(n);
        return {2, ""};
    }
    if (a == "--threads") {
        if (!hasValue) return {1, a + " needs a value"};
        if (!parseInt(value, 1, 256, &n)) return {2, a + ": expected an integer in [1, 256], got '" + value + "'"};
        out.threads = unsigned(n);
        return {2, ""};
    }
    if (a == "--simd") {
        if (!hasValue) return {1, a + " needs a value"};
        if (!parseSimdTarget(value, &out.simd))
            return {2, a + ": expected scalar, sse4, avx2, avx512 or best, got '" + value + "'"};
        if (!simdTargetSupported(out.simd)) return {2, a + ": this CPU cannot run the " + value + " target"};
        return {2, ""};
    }
    if (a == "--detail") {
        if (!hasValue) return {1, a + " needs a value"};
        if (!parseFloat(value, &f) || f < 0.05f || f > 64.0f) return {2, a + ": expected a number in [0.05, 64]"};
        out.detail = f;
        return {2, ""};
    }
    if (a == "--eye" || a == "--target" || a == "--up") {
        if (!hasValue) return {1, a + " needs a value"};
        if (!parseVec3(value, &v)) return {2, a + ": expected x,y,z, got '" + value + "'"};
        (a == "--eye" ? out.camera.eye : a == "--target" ? out.camera.target : out.camera.up) = v;
        return {2, ""};
    }
    if (a == "--hash") {
        out.hash = true;
        return {1, ""};
    }
    if (a == "--aa") {
        if (!hasValue) return {1, a + " needs a value"};
        const std::string mode = value;
        if (mode != "on" && mode != "off") return {2, a + ": expected on or off, got '" + mode + "'"};
        out.antialias = mode == "on";
        return {2, ""};
    }
    if (a == "--lod") {
        if (!hasValue) return {1, a + " needs a value"};
        float px = 0.0f;
        if (!parseFloat(value, &px) || px < 0.0f || px > 1e6f)
            return {2, a + ": expected a number of pixels >= 0 (0 = full meshes), got '" + std::string(value) + "'"};
        out.lodPixelError = px;
        return {2, ""};
    }
    if (a == "--cluster-culling") {
        out.clusterCulling = true;
        return {1, ""};
    }
    if (a == "--no-cluster-culling") {
        out.clusterCulling = false;
        return {1, ""};
    }
    if (a == "--scene" || a == "--camera") {
        if (!hasValue) return {1, a + " needs a value"};
        if (!parseInt(value, 0, 1 << 30, &n)) return {2, a + ": expected a non-negative integer, got '" + value + "'"};
        (a == "--scene" ? out.gltfScene : out.gltfCamera) = int(n);
        return {2, ""};
    }
    if (a == "--fov" || a == "--near" || a == "--far" || a == "--ortho") {
        if (!hasValue) return {1, a + " needs a value"};
        if (!parseFloat(value, &f) || !(f > 0.0f) || !(f < 1e30f)) return {2, a + ": expected a positive number, got '" + value + "'"};
        if (a == "--fov" && !(f < 180.0f)) return {2, "--fov: expected degrees in (0, 180)"};
        (a == "--fov" ? out.camera.fov : a == "--near" ? out.camera.nearPlane : a == "--far" ? out.camera.farPlane : out.camera.orthoHalfHeight) = f;
        return {2, ""};
    }
    return {};
}

// AO, AOV and view-mode options: a flat list, one branch per option.
// Returns how many arguments it used (0: not one of its options) and an error.
OptionResult parseAoOption(const std::string& a, const char* value, bool hasValue, CommonOptions& out) {
    long n = 0;
    float f = 0;
    if (a == "--ao") {
        if (!hasValue) return {1, a + " needs a value"};
        const std::string text = value;
        if (text != "ssao" && text != "reference") return {2, "--ao: expected ssao or reference"};
        out.aoReference = text == "reference";
        return {2, ""};
    }
    if (a == "--ao-reference-rays") {
        if (!hasValue) return {1, a + " needs a value"};
        if (!parseInt(value, 1, 65536, &n)) return {2, a + ": expected 1..65536"};
        out.referenceRays = int(n);
        return {2, ""};
    }
    if (a == "--no-ao") {
        out.ao.enabled = false;
        return {1, ""};
    }
    if (a == "--ao-temporal") {
        out.ao.temporal = true;
        return {1, ""};
    }
    if (a == "--blur-jitter") {
        out.ao.blurJitter = true;
        return {1, ""};
    }
    if (a == "--blur-importance") {
        out.ao.blurImportance = true;
        return {1, ""};
    }
    if (a == "--no-ao-flip") {
        out.ao.debug.flipKernel = false;
        return {1, ""};
    }
    if (a == "--preset") {
        if (!hasValue) return {1, a + " needs a value"};
        const std::string text = value;
        const AoSettings p = aoPreset(text == "quality" ? AoPreset::kQuality : text == "low" ? AoPreset::kLow : AoPreset::kBalanced);
        if (text != "quality" && text != "balanced" && text != "low") return {2, "--preset: expected quality, balanced or low"};
        out.ao.resolution = p.resolution;
        out.ao.sampleCount = p.sampleCount;
        out.ao.blurTaps = p.blurTaps;
        out.ao.blurStride = p.blurStride;
        // low: the cheapest frame, for small targets on one core (docs/cli.md).
        out.lodPixelError = text == "low" ? 1.0f : 0.0f;
        out.antialias = text != "low";
        return {2, ""};
    }
    if (a == "--view" || a == "--ao-res" || a == "--ao-method" || a == "--ao-noise" || a == "--blur-mode" || a == "--upsample" ||
               a == "--aov") {
        if (!hasValue) return {1, a + " needs a value"};
        const std::string text = value;
        bool ok = true;
        if (a == "--view") {
            ok = text == "lit" || text == "ao";
            out.aoOnly = text == "ao";
        } else if (a == "--ao-res") {
            ok = text == "full" || text == "half" || text == "quarter";
            out.ao.resolution = text == "full" ? AoResolution::kFull : text == "half" ? AoResolution::kHalf : AoResolution::kQuarter;
        } else if (a == "--ao-method") {
            ok = text == "hemisphere" || text == "horizon";
            out.ao.method = text == "horizon" ? AoMethod::kHorizon : AoMethod::kHemisphere;
        } else if (a == "--ao-noise") {
            ok = text == "tile4" || text == "ign" || text == "none";
            out.ao.noise = text == "tile4" ? AoNoise::kTile4 : text == "ign" ? AoNoise::kIgn : AoNoise::kNone;
        } else if (a == "--blur-mode") {
            ok = text == "bilateral" || text == "discard" || text == "off";
            out.ao.blurMode = text == "bilateral" ? AoBlurMode::kBilateral : text == "discard" ? AoBlurMode::kDiscard : AoBlurMode::kOff;
        } else if (a == "--upsample") {
            ok = text == "joint" || text == "bilinear" || text == "nearest";
            out.ao.upsample = text == "joint" ? AoUpsample::kJoint : text == "bilinear" ? AoUpsample::kBilinear : AoUpsample::kNearest;
        } else {
            size_t pos = 0;
            while (pos <= text.size()) {
                const size_t comma = text.find(',', pos);
                const std::string item = text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
                if (!isAovName(item)) return {2, "--aov: unknown pass '" + item + "' (" + kAovNames + ")"};
                out.aovs.push_back(item);
                if (comma == std::string::npos) break;
                pos = comma + 1;
            }
        }
        if (!ok) return {2, a + ": unexpected value '" + text + "'"};
        return {2, ""};
    }
    if (a == "--ao-samples" || a == "--blur-taps" || a == "--blur-stride") {
        if (!hasValue) return {1, a + " needs a value"};
        if (!parseInt(value, 1, 64, &n)) return {2, a + ": expected an integer in [1, 64], got '" + value + "'"};
        (a == "--ao-samples" ? out.ao.sampleCount : a == "--blur-taps" ? out.ao.blurTaps : out.ao.blurStride) = int(n);
        if (Status st = validateAoSettings(out.ao); !st.ok()) return {2, a + ": " + st.message};
        return {2, ""};
    }
    if (a == "--ao-radius" || a == "--ao-intensity" || a == "--ao-power" || a == "--ao-bias") {
        if (!hasValue) return {1, a + " needs a value"};
        if (!parseFloat(value, &f) || f < 0.0f) return {2, a + ": expected a non-negative number, got '" + value + "'"};
        (a == "--ao-radius" ? out.ao.radius : a == "--ao-intensity" ? out.ao.intensity : a == "--ao-power" ? out.ao.power : out.ao.bias) = f;
        return {2, ""};
    }
    if (a == "--blur-depth-sigma" || a == "--blur-normal-power") {
        if (!hasValue) return {1, a + " needs a value"};
        if (!parseFloat(value, &f)) return {2, a + ": expected a number, got '" + value + "'"};
        (a == "--blur-depth-sigma" ? out.ao.blurDepthSigma : out.ao.blurNormalPower) = f;
        if (Status st = validateAoSettings(out.ao); !st.ok()) return {2, a + ": " + st.message};
        return {2, ""};
    }
    return {};
}

}  // namespace

std::string parseCommon(int argc, char** argv, int first, CommonOptions& out,
                        int (*extra)(int argc, char** argv, int i, void* ctx, std::string* expected), void* ctx) {
    bool haveScene = false;
    // OBSCURA_SIMD picks the target for scripts that cannot pass --simd; the flag wins.
    if (const char* env = std::getenv("OBSCURA_SIMD")) {
        SimdTarget t;
        if (parseSimdTarget(env, &t) && simdTargetSupported(t)) out.simd = t;
    }
    for (int i = first; i < argc; ++i) {
        const std::string a = argv[i];
        const bool hasValue = i + 1 < argc;
        const char* value = hasValue ? argv[i + 1] : "";
        if (a == "-h" || a == "--help") {
            out.help = true;
            continue;
        }
        OptionResult r = parseFrameOption(a, value, hasValue, out);
        if (r.used == 0) r = parseAoOption(a, value, hasValue, out);
        if (!r.error.empty()) return r.error;
        if (r.used > 0) {
            i += r.used - 1;
            continue;
        }
        if (extra) {
            std::string expected = "a value";
            const int used = extra(argc, argv, i, ctx, &expected);
            if (used < 0) return hasValue ? a + ": expected " + expected + ", got '" + value + "'" : a + " needs a value";
            if (used > 0) {
                i += used - 1;
                continue;
            }
        }
        if (!a.empty() && a[0] == '-') return "unknown option " + a;
        if (haveScene) return "more than one scene given ('" + out.scene + "' and '" + a + "')";
        out.scene = a;
        haveScene = true;
    }
    return "";
}

const char* commonOptionsHelp() {
    return "  SCENE                 a .gltf/.glb file or a built-in scene name (see `obscura scenes`); default: default\n"
           "  --scene N             glTF scene index (default: the file's default scene)\n"
           "  --camera N            use the N-th camera found in the glTF node hierarchy\n"
           "  -o, --output FILE     output image (.png, .jpg, .tif, .exr)\n"
           "  --width W --height H  image size in pixels, 1..16384 (default 1280x720)\n"
           "  --eye x,y,z --target x,y,z --up x,y,z\n"
           "                        camera position, look-at point and up vector (world units)\n"
           "  --fov DEG             vertical field of view in degrees\n"
           "  --ortho H             orthographic camera: H world units from the image centre to its top edge\n"
           "  --near N --far F      clip distances (world units)\n"
           "  --threads N           worker threads (default: all hardware threads)\n"
           "  --simd T              scalar | sse4 | avx2 | avx512 | neon | best (default best)\n"
           "  --detail D            tessellation scale of procedural scenes (default 1; 8 = ~2M triangles)\n"
           "  --aa on|off           anti-aliasing of the image (default on; data AOVs are never anti-aliased)\n"
           "  --lod PIXELS          draw meshes simplified where that moves them at most PIXELS on screen\n"
           "                        (default 0: the full meshes; --preset low sets 1)\n"
           "ambient occlusion:\n"
           "  --no-ao               disable SSAO\n"
           "  --no-cluster-culling  skip the cull of 32-triangle clusters before vertex processing\n"
           "                        (on by default; --cluster-culling turns it back on; same pixels)\n"
           "  --ao ssao|reference   reference: ray-traced ground truth (Embree) instead of SSAO\n"
           "  --ao-reference-rays N rays per pixel for the reference (default 256)\n"
           "  --preset quality|balanced|low   AO resolution, samples and blur taps; low also sets\n"
           "                        --lod 1 --aa off (later flags override)\n"
           "  --ao-res full|half|quarter   AO resolution (default half)\n"
           "  --ao-samples N        depth taps (horizon) or kernel points: 4, 8, 12, 16, 24, 32, 64 (default 8)\n"
           "  --ao-radius R         world units (default 3% of the scene's bounding radius)\n"
           "  --ao-intensity I --ao-power P --ao-bias B   strength, contrast, bias (fraction of radius)\n"
           "  --ao-method horizon|hemisphere   horizon-based (GTAO) or flipped-hemisphere kernel (default horizon)\n"
           "  --ao-noise tile4|ign|none     per-pixel kernel rotation (default tile4)\n"
           "  --no-ao-flip          do not flip kernel offsets into the normal's hemisphere\n"
           "  --blur-mode bilateral|discard|off   (default bilateral)\n"
           "  --blur-taps K --blur-stride S       taps per direction (odd, default 5), pixels between taps (1-4, default 2)\n"
           "  --blur-depth-sigma D --blur-normal-power P   depth difference (relative, to the local plane) that\n"
           "                        halves a blur tap's weight (default 0.04); normal weight max(0, dot)^P (1-16, default 8)\n"
           "  --blur-jitter --blur-importance     jittered / importance-sampled taps\n"
           "  --upsample joint|bilinear|nearest   (default joint)\n"
           "  --ao-temporal         accumulate AO over frames (kernel rotated per frame, history reprojected)\n"
           "  --view lit|ao         final image or AO only\n"
           "  --hash                print a SHA-256 of each output's pixel data (with its size and format)\n"
           "  --aov LIST            extra passes beside the image: depth,normal,albedo,ao,ao-raw,ao-half,coverage\n"
           "                        (for -o DIR/NAME.png: DIR/NAME.P.exr, albedo as DIR/NAME.albedo.png)\n";
}

int loadScene(const CommonOptions& opt, LoadedScene* out, bool printWarnings) {
    const auto start = std::chrono::steady_clock::now();
    if (isGltfPath(opt.scene) || std::filesystem::is_regular_file(opt.scene)) {
        GltfLoadOptions lo;
        lo.sceneIndex = opt.gltfScene;
        GltfLoadResult r;
        const Status s = loadGltf(opt.scene, lo, &r);
        if (printWarnings)
            for (const std::string& w : r.warnings) std::fprintf(stderr, "warning: %s: %s\n", opt.scene.c_str(), w.c_str());
        if (!s.ok()) {
            std::fprintf(stderr, "obscura: %s\n", s.message.c_str());
            return kExitBadInput;
        }
        out->scene = std::move(r.scene);
        out->cameras = std::move(r.cameras);
        out->warnings = std::move(r.warnings);
        out->instances = std::move(r.instances);
        out->numNodes = r.numNodes;
        out->numTextures = r.numTextures;
    } else {
        std::optional<Scene> scene = makeBuiltinScene(opt.scene, opt.detail);
        if (!scene) {
            std::fprintf(stderr, "obscura: %s: not a file and not a built-in scene (run `obscura scenes` for the list)\n",
                         opt.scene.c_str());
            return kExitBadInput;
        }
        out->scene = std::move(*scene);
    }
    out->loadMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return kExitOk;
}

int resolveCamera(const LoadedScene& s, const CommonOptions& opt, Camera* out) {
    const BoundingSphere sphere = s.scene.bounds();
    Camera c = s.scene.defaultCamera ? *s.scene.defaultCamera : frameSphere(sphere);
    if (opt.gltfCamera >= 0) {
        if (size_t(opt.gltfCamera) >= s.cameras.size()) {
            std::fprintf(stderr, "obscura: --camera %d: the scene has %zu camera(s)\n", opt.gltfCamera, s.cameras.size());
            return kExitUsage;
        }
        c = s.cameras[size_t(opt.gltfCamera)].camera;
        if (!(c.farPlane > c.nearPlane))  // infinite in the file: enclose the scene
            c.farPlane = std::max(c.nearPlane * 2.0f, (glm::length(c.eye - sphere.center) + sphere.radius) * 1.01f);
    }
    // A camera the scene gives (its own, or one framing its bounds) can be
    // unusable: coordinates near the float range put the framing eye at
    // infinity. That is the input's fault, not the flags'.
    const char* fromScene = cameraProblem(c);
    const CameraOverrides& o = opt.camera;
    if (o.eye) c.eye = *o.eye;
    if (o.target) c.target = *o.target;
    if (o.up) c.up = *o.up;
    if (o.fov) c.fovYDegrees = *o.fov;
    if (o.fov) c.orthographic = false;
    if (o.orthoHalfHeight) {
        c.orthographic = true;
        c.orthoHalfHeight = *o.orthoHalfHeight;
    }
    // Clip planes that framed the bounds from the framing eye clip them from
    // another: they follow a moved eye unless given.
    if ((o.eye || o.target) && !s.scene.defaultCamera && opt.gltfCamera < 0) {
        const float d = glm::length(c.eye - sphere.center), r = sphere.radius > 0.0f ? sphere.radius : 1.0f;
        c.nearPlane = std::max(d - r, std::max(d, r) * 1e-3f) * 0.99f;
        c.farPlane = (d + r) * 1.01f;
    }
    if (o.nearPlane) c.nearPlane = *o.nearPlane;
    if (o.farPlane) c.farPlane = *o.farPlane;
    if (const char* problem = cameraProblem(c)) {
        if (fromScene) {
            std::fprintf(stderr,
                         "obscura: %s: no usable camera from the scene (%s; bounding sphere centre %g,%g,%g radius %g): "
                         "give one with --eye, --target, --near and --far\n",
                         opt.scene.c_str(), problem, sphere.center.x, sphere.center.y, sphere.center.z, sphere.radius);
            return kExitBadInput;
        }
        std::fprintf(stderr, "obscura: %s (got --eye %g,%g,%g --target %g,%g,%g --up %g,%g,%g --fov %g --near %g --far %g)\n", problem,
                     c.eye.x, c.eye.y, c.eye.z, c.target.x, c.target.y, c.target.z, c.up.x, c.up.y, c.up.z, c.fovYDegrees, c.nearPlane,
                     c.farPlane);
        return kExitUsage;
    }
    *out = c;
    return kExitOk;
}

FrameSettings frameSettings(const CommonOptions& opt) {
    FrameSettings settings;
    settings.width = opt.width;
    settings.height = opt.height;
    settings.simd = opt.simd;
    settings.ao = opt.ao;
    settings.clusterCulling = opt.clusterCulling;
    settings.antialias = opt.antialias;
    settings.lodPixelError = opt.lodPixelError;
    settings.composite.aoOnly = opt.aoOnly;
    return settings;
}

std::string cameraFlags(const Camera& c) {
    char buf[512];
    char lens[64];
    if (c.orthographic) std::snprintf(lens, sizeof lens, "--ortho %.9g", c.orthoHalfHeight);
    else std::snprintf(lens, sizeof lens, "--fov %.9g", c.fovYDegrees);
    std::snprintf(buf, sizeof buf, "--eye %.9g,%.9g,%.9g --target %.9g,%.9g,%.9g --up %.9g,%.9g,%.9g %s --near %.9g --far %.9g",
                  c.eye.x, c.eye.y, c.eye.z, c.target.x, c.target.y, c.target.z, c.up.x, c.up.y, c.up.z, lens, c.nearPlane,
                  c.farPlane);
    return buf;
}

}  // namespace obscura::cli
