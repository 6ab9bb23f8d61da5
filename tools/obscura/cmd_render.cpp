// `obscura render`: one frame of a scene to an image file.
#include <cstdio>
#include <chrono>
#include <filesystem>

#include "commands.h"
#include "obscura/image_io.h"
#include "obscura/tbb_scheduler.h"
#include "options.h"

namespace obscura::cli {

int runRender(int argc, char** argv) {
    CommonOptions opt;
    opt.output = "obscura.png";
    const std::string err = parseCommon(argc, argv, 2, opt);
    if (!err.empty()) {
        std::fprintf(stderr, "obscura render: %s\n", err.c_str());
        return kExitUsage;
    }
    if (opt.help) {
        std::printf("usage: obscura render [SCENE] [-o FILE] [options]\n\n"
                    "Renders one frame and writes it to FILE (default obscura.png).\n\n%s",
                    commonOptionsHelp());
        return kExitOk;
    }
    LoadedScene loaded;
    if (int rc = loadScene(opt, &loaded); rc != kExitOk) return rc;
    const Scene* scene = &loaded.scene;
    const double loadMs = loaded.loadMs;

    FrameSettings settings;
    settings.width = opt.width;
    settings.height = opt.height;
    settings.simd = opt.simd;
    settings.ao = opt.ao;
    settings.composite.aoOnly = opt.aoOnly;
    FrameRenderer renderer(settings);
    if (Status s = renderer.setScene(*scene); !s.ok()) {
        std::fprintf(stderr, "obscura render: %s: %s\n", opt.scene.c_str(), s.message.c_str());
        return kExitBadInput;
    }
    Camera camera;
    if (!resolveCamera(loaded, opt, &camera)) return kExitUsage;
    TbbScheduler scheduler(opt.threads);
    FrameTimings t;
    if (Status s = renderer.render(camera, scheduler, &t); !s.ok()) {
        std::fprintf(stderr, "obscura render: %s\n", s.message.c_str());
        return kExitUsage;
    }
    const auto writeStart = std::chrono::steady_clock::now();
    if (Status s = writeRgba8(opt.output, opt.width, opt.height, renderer.image().data(), opt.width); !s.ok()) {
        std::fprintf(stderr, "obscura render: %s\n", s.message.c_str());
        return kExitOutput;
    }
    const double writeMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - writeStart).count();

    std::error_code ec;
    const std::string shown = std::filesystem::absolute(opt.output, ec).string();
    std::printf("wrote %s (%dx%d, scene '%s', %llu triangles, %u threads, simd %s)\n", shown.c_str(), opt.width,
                opt.height, scene->name.c_str(), (unsigned long long)scene->numTriangles(), scheduler.concurrency(),
                simdTargetName(resolveSimdTarget(opt.simd)));
    std::printf("camera: %s\n", cameraFlags(camera).c_str());
    std::printf("timings (ms): load %.2f | vertex %.2f  setup+bin %.2f  raster %.2f  = gbuffer %.2f | downsample %.2f"
                "  ao %.2f  blur %.2f  upsample %.2f  = postfx %.2f | composite %.2f | frame %.2f | write %.2f\n",
                loadMs, t.vertexMs, t.setupMs, t.rasterMs, t.gbufferMs, t.ao.downsampleMs, t.ao.aoMs, t.ao.blurMs,
                t.ao.upsampleMs, t.postfxMs, t.compositeMs, t.frameMs, writeMs);
    return kExitOk;
}

}  // namespace obscura::cli
