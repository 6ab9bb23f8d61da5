// `obscura render`: one frame of a scene to an image file.
#include <cstdio>
#include <chrono>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <filesystem>
#include <vector>

#include "commands.h"
#include <glm/trigonometric.hpp>

#include "core/portable_math.h"
#include "obscura/image_compare.h"
#include "obscura/image_io.h"
#include "obscura/reference_ao.h"
#include "obscura/tbb_scheduler.h"
#include "options.h"
#include "outputs.h"
#include "progress.h"

namespace obscura::cli {

// "WxH FORMAT SHA256" of one pass, over the pixels as the renderer holds them.
std::string aovHash(const FrameRenderer& r, const std::string& aov) {
    const GBufferConstView gb = r.gbuffer().view();
    auto line = [](int w, int h, const std::string& format, const void* data, size_t rowBytes, size_t stride) {
        return std::to_string(w) + "x" + std::to_string(h) + " " + format + " " + pixelHash(w, h, format, data, rowBytes, stride);
    };
    const size_t gbStride = size_t(gb.stride) * 4;
    if (aov == "depth") return line(gb.width, gb.height, "f32", gb.depth, size_t(gb.width) * 4, gbStride);
    if (aov == "normal") return line(gb.width, gb.height, "oct-snorm16x2", gb.normal, size_t(gb.width) * 4, gbStride);
    if (aov == "albedo") return line(gb.width, gb.height, "rgba8-srgb", gb.albedo, size_t(gb.width) * 4, gbStride);
    const PlaneView p = aov == "ao" ? r.ao().ao() : aov == "ao-raw" ? r.ao().aoRaw() : r.ao().aoHalf();
    return line(p.width, p.height, "f32", p.data, size_t(p.width) * 4, size_t(p.stride) * 4);
}

namespace {

// The options of `render` beyond the common ones: --frames, --orbit-step, --camera-json, --hash-only.
int parseRenderOption(int ac, char** av, int i, void* ctx, std::string* expected) {
    const std::string a = av[i];
    if (a == "--hash-only") {
        static_cast<CommonOptions*>(ctx)->hashOnly = true;
        static_cast<CommonOptions*>(ctx)->hash = true;
        return 1;
    }
    if (a == "--camera-json") {
        *expected = "a file name";
        if (i + 1 >= ac) return -1;
        static_cast<CommonOptions*>(ctx)->cameraJson = av[i + 1];
        return 2;
    }
    if (a != "--frames" && a != "--orbit-step") return 0;
    *expected = a == "--frames" ? "an integer in [1, 4096]" : "a finite number of degrees";
    if (i + 1 >= ac) return -1;
    char* end = nullptr;
    if (a == "--orbit-step") {
        const float deg = std::strtof(av[i + 1], &end);
        if (*end != '\0' || !std::isfinite(deg)) return -1;
        static_cast<CommonOptions*>(ctx)->orbitStep = deg;
        return 2;
    }
    const long n = std::strtol(av[i + 1], &end, 10);
    if (*end != '\0' || n < 1 || n > 4096) return -1;
    static_cast<CommonOptions*>(ctx)->frames = int(n);
    return 2;
}

int fail(int exitCode, const std::string& message) {
    std::fprintf(stderr, "obscura render: %s\n", message.c_str());
    return exitCode;
}

// A failed frame: out of memory is the scene or size asking too much (bad
// input), anything else a setting the renderer refused.
int renderFailure(const Status& s, const CommonOptions& opt) {
    if (s.code != StatusCode::kOutOfMemory) return fail(kExitUsage, s.message);
    return fail(kExitBadInput, s.message + " (a " + std::to_string(opt.width) + "x" + std::to_string(opt.height) + " frame of " +
                                   opt.scene + " needs more memory than this process may allocate)");
}

// opt.frames frames; with --orbit-step the eye turns about the target and
// every frame is written as NAME.fNNN.EXT. Leaves the last frame's camera.
int renderFrames(const CommonOptions& opt, FrameRenderer& renderer, Scheduler& scheduler, Camera* camera, FrameTimings* t) {
    ProgressTicker progress("rendering");
    const Camera base = *camera;
    for (int f = 0; f < opt.frames; ++f) {
        if (opt.orbitStep != 0.0f) {
            const float a = glm::radians(opt.orbitStep * float(f));
            const glm::vec3 d = base.eye - base.target;
            const float c = portable::cos(a), s = portable::sin(a);
            camera->eye = base.target + glm::vec3(d.x * c + d.z * s, d.y, -d.x * s + d.z * c);
        }
        if (Status s = renderer.render(*camera, scheduler, t); !s.ok()) return renderFailure(s, opt);
        if (opt.orbitStep == 0.0f || opt.hashOnly) continue;
        const std::filesystem::path out(opt.output);
        char suffix[32];
        std::snprintf(suffix, sizeof suffix, ".f%03d", f);
        const std::string path = ((out.parent_path() / out.stem()).string() + suffix) + out.extension().string();
        if (Status w = writeRgba8(path, opt.width, opt.height, renderer.image().data(), opt.width, true); !w.ok())
            return fail(kExitOutput, w.message);
    }
    return kExitOk;
}

// --ao reference: ray-traced AO for every pixel; the renderer's image is lit with it.
struct ReferenceFrame {
    std::vector<float> ao;
};

int traceReference(const CommonOptions& opt, const LoadedScene& loaded, FrameRenderer& renderer, const Camera& camera,
                   Scheduler& scheduler, ReferenceFrame* out) {
    if (!referenceAoAvailable()) return fail(kExitUsage, "--ao reference needs Embree 3 (libembree-dev); this build has none");
    ProgressTicker progress("tracing reference AO");
    const auto start = std::chrono::steady_clock::now();
    ReferenceAoTracer tracer;
    if (Status s = tracer.build(loaded.scene); !s.ok()) return fail(kExitUsage, s.message);
    ReferenceAoSettings rs;
    rs.radius = renderer.aoRadius();
    rs.rays = opt.referenceRays;
    out->ao.resize(size_t(opt.width) * size_t(opt.height));
    (void)tracer.renderImage(renderer.gbuffer().view(), camera, rs, out->ao.data(), scheduler);
    if (Status s = renderer.composeWithAo(PlaneView{out->ao.data(), opt.width, opt.height, opt.width}, scheduler); !s.ok())
        return fail(kExitUsage, s.message);
    std::printf("reference AO: %d rays per pixel, radius %g, %.1f ms\n", rs.rays, rs.radius,
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    return kExitOk;
}

// The image and the AOVs; with --hash, one line per output into `hashes`.
int writeOutputs(const CommonOptions& opt, const LoadedScene& loaded, const FrameRenderer& renderer, const ReferenceFrame& reference,
                 std::vector<std::string>* hashes) {
    const IdSource ids{&loaded.scene, &loaded.instances};
    const uint32_t* finalImage = renderer.image().data();
    const bool write = !opt.hashOnly;
    if (write)
        if (Status s = writeRgba8(opt.output, opt.width, opt.height, finalImage, opt.width, true); !s.ok()) return fail(kExitOutput, s.message);
    const PlaneView referenceAo{reference.ao.data(), opt.width, opt.height, opt.width};
    auto hashLine = [](int w, int h, const std::string& format, const void* data) {
        return std::to_string(w) + "x" + std::to_string(h) + " " + format + " " +
               pixelHash(w, h, format, data, size_t(w) * 4, size_t(w) * 4);
    };
    if (opt.hash) hashes->push_back("hash image " + hashLine(opt.width, opt.height, "rgba8-srgb", finalImage));
    for (const std::string& aov : opt.aovs) {
        const std::string path = aovPath(opt.output, aov);
        const bool fromReference = aov == "ao" && opt.aoReference;
        const OutputFile file = aovOutput(aov, path, renderer, opt.aoReference ? &referenceAo : nullptr, &ids);
        if (write) {
            if (Status s = writeOutput(file); !s.ok()) return fail(kExitOutput, s.message);
            std::printf("wrote %s\n", path.c_str());
        }
        if (opt.hash)
            hashes->push_back("hash " + aov + " " +
                              (fromReference ? hashLine(opt.width, opt.height, "f32", reference.ao.data())
                               : isIdAov(aov) ? hashLine(opt.width, opt.height, "u32", file.ids.data())
                                              : aovHash(renderer, aov)));
    }
    if (write && std::any_of(opt.aovs.begin(), opt.aovs.end(), isIdAov)) {
        const std::string path = aovPath(opt.output, "ids");
        if (Status s = writeOutput(idsOutput(path, ids)); !s.ok()) return fail(kExitOutput, s.message);
        std::printf("wrote %s\n", path.c_str());
    }
    return kExitOk;
}

}  // namespace

int runRender(int argc, char** argv) {
    CommonOptions opt;
    opt.output = "obscura.png";
    if (const std::string err = parseCommon(argc, argv, 2, opt, parseRenderOption, &opt); !err.empty()) return fail(kExitUsage, err);
    if (opt.help) {
        std::printf("usage: obscura render [SCENE] [-o FILE] [options] [--frames N] [--hash-only]\n\n"
                    "Renders one frame and writes it to FILE (default obscura.png). --frames N renders N\n"
                    "frames of the same view with temporal AO accumulation and writes the last; with\n"
                    "--orbit-step DEG the eye turns about the target each frame and every frame is written\n"
                    "as NAME.fNNN.EXT (to look for ghosting). --camera-json FILE writes the camera as data\n"
                    "(image size, intrinsics K, world-to-camera in OpenGL and OpenCV axes, near, far).\n"
                    "--hash-only prints the --hash lines and writes no file (golden checks; builds without\n"
                    "image files).\n\n%s",
                    commonOptionsHelp());
        return kExitOk;
    }
    LoadedScene loaded;
    {
        ProgressTicker progress("loading " + opt.scene);
        if (int rc = loadScene(opt, &loaded); rc != kExitOk) return rc;
    }
    FrameSettings settings = frameSettings(opt);
    if (opt.frames > 1) settings.ao.temporal = true;  // --frames N: accumulate over a static camera
    FrameRenderer renderer(settings);
    if (Status s = renderer.setScene(loaded.scene); !s.ok()) return fail(kExitBadInput, opt.scene + ": " + s.message);
    Camera camera;
    if (int rc = resolveCamera(loaded, opt, &camera); rc != kExitOk) return rc;
    TbbScheduler scheduler(opt.threads);
    FrameTimings t;
    if (int rc = renderFrames(opt, renderer, scheduler, &camera, &t); rc != kExitOk) return rc;
    ReferenceFrame reference;
    if (opt.aoReference)
        if (int rc = traceReference(opt, loaded, renderer, camera, scheduler, &reference); rc != kExitOk) return rc;
    const auto writeStart = std::chrono::steady_clock::now();
    std::vector<std::string> hashes;
    if (int rc = writeOutputs(opt, loaded, renderer, reference, &hashes); rc != kExitOk) return rc;
    if (!opt.cameraJson.empty() && !opt.hashOnly)
        if (Status s = writeOutput(cameraOutput(opt.cameraJson, camera, opt.width, opt.height)); !s.ok()) return fail(kExitOutput, s.message);
    const double writeMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - writeStart).count();

    std::error_code ec;
    const std::string shown = std::filesystem::absolute(opt.output, ec).string();
    std::printf("%s (%dx%d, scene '%s', %llu triangles, %u threads, simd %s)\n",
                opt.hashOnly ? "rendered, no file written" : ("wrote " + shown).c_str(), opt.width,
                opt.height, loaded.scene.name.c_str(), (unsigned long long)loaded.scene.numTriangles(), scheduler.concurrency(),
                simdTargetName(resolveSimdTarget(opt.simd)));
    std::printf("camera: %s\n", cameraFlags(camera).c_str());
    for (const std::string& h : hashes) std::printf("%s\n", h.c_str());
    std::printf("timings (ms, %s): load %.2f | vertex %.2f  setup+bin %.2f  raster %.2f  coverage %.2f  = gbuffer %.2f | downsample %.2f"
                "  ao %.2f  blur %.2f  upsample %.2f  = postfx %.2f | composite %.2f | antialias %.2f | blend %.2f | frame %.2f | write %.2f\n",
                opt.frames > 1 ? "last frame" : "first frame: includes one-time allocation, see obscura bench", loaded.loadMs,
                t.vertexMs, t.setupMs, t.rasterMs, t.raster.coverageMs, t.gbufferMs, t.ao.downsampleMs, t.ao.aoMs, t.ao.blurMs, t.ao.upsampleMs,
                t.postfxMs, t.compositeMs, t.antialiasMs, t.blendMs, t.frameMs, writeMs);
    return kExitOk;
}

}  // namespace obscura::cli
