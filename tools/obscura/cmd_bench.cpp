// `obscura bench`: per-stage min / median / max over N frames after warm-up.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "commands.h"
#include "obscura/tbb_scheduler.h"
#include "options.h"

namespace obscura::cli {
namespace {

struct BenchOptions {
    int frames = 30;
    int warmup = 5;
};

int parseBenchOption(int argc, char** argv, int i, void* ctx) {
    auto* o = static_cast<BenchOptions*>(ctx);
    const std::string a = argv[i];
    if (a != "--frames" && a != "--warmup") return 0;
    if (i + 1 >= argc) return -1;
    char* end = nullptr;
    const long v = std::strtol(argv[i + 1], &end, 10);
    if (*end != '\0' || v < (a == "--frames" ? 1 : 0) || v > 100000) return -1;
    (a == "--frames" ? o->frames : o->warmup) = int(v);
    return 2;
}

struct Summary {
    double min, median, max;
};

Summary summarize(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    const double median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    return {v.front(), median, v.back()};
}

}  // namespace

int runBench(int argc, char** argv) {
    CommonOptions opt;
    BenchOptions bench;
    const std::string err = parseCommon(argc, argv, 2, opt, parseBenchOption, &bench);
    if (!err.empty()) {
        std::fprintf(stderr, "obscura bench: %s\n", err.c_str());
        return kExitUsage;
    }
    if (opt.help) {
        std::printf("usage: obscura bench [SCENE] [options] [--frames N] [--warmup N]\n\n"
                    "Renders N frames (default 30) after warm-up frames (default 5) and prints\n"
                    "min / median / max per stage, then one machine-readable BENCH line per stage.\n\n%s",
                    commonOptionsHelp());
        return kExitOk;
    }
    LoadedScene loaded;
    if (int rc = loadScene(opt, &loaded); rc != kExitOk) return rc;
    const Scene* scene = &loaded.scene;
    FrameRenderer renderer(frameSettings(opt));
    if (Status s = renderer.setScene(*scene); !s.ok()) {
        std::fprintf(stderr, "obscura bench: %s\n", s.message.c_str());
        return kExitBadInput;
    }
    Camera camera;
    if (!resolveCamera(loaded, opt, &camera)) return kExitUsage;
    TbbScheduler scheduler(opt.threads);

    std::vector<double> vertex, setup, raster, gbuffer, downsample, ao, blur, upsample, postfx, composite, frame;
    FrameTimings t;
    for (int i = 0; i < bench.warmup + bench.frames; ++i) {
        if (Status s = renderer.render(camera, scheduler, &t); !s.ok()) {
            std::fprintf(stderr, "obscura bench: %s\n", s.message.c_str());
            return kExitUsage;
        }
        if (i < bench.warmup) continue;
        vertex.push_back(t.vertexMs);
        setup.push_back(t.setupMs);
        raster.push_back(t.rasterMs);
        gbuffer.push_back(t.gbufferMs);
        downsample.push_back(t.ao.downsampleMs);
        ao.push_back(t.ao.aoMs);
        blur.push_back(t.ao.blurMs);
        upsample.push_back(t.ao.upsampleMs);
        postfx.push_back(t.postfxMs);
        composite.push_back(t.compositeMs);
        frame.push_back(t.frameMs);
    }
    const unsigned threads = scheduler.concurrency();
    const double tris = double(t.raster.trianglesIn), pixels = double(opt.width) * opt.height;
    std::printf("scene '%s' %dx%d, %llu vertices, %.0f triangles in, %llu set up, %llu bin entries, %u threads, simd %s, %d frames\n",
                scene->name.c_str(), opt.width, opt.height, (unsigned long long)t.raster.verticesIn, tris, (unsigned long long)t.raster.trianglesSetUp,
                (unsigned long long)t.raster.binEntries, threads, simdTargetName(resolveSimdTarget(opt.simd)),
                bench.frames);
    std::printf("clusters: %llu of %llu culled (%llu triangles skipped before set-up); vertices: those transformed\n",
                (unsigned long long)t.raster.clustersCulled, (unsigned long long)t.raster.clustersIn,
                (unsigned long long)t.raster.trianglesInCulledClusters);
    struct Row {
        const char* name;
        const std::vector<double>* samples;
    };
    const Row rows[] = {{"vertex", &vertex},         {"setup", &setup},   {"raster", &raster},
                        {"gbuffer", &gbuffer},       {"downsample", &downsample}, {"ao", &ao},
                        {"blur", &blur},             {"upsample", &upsample},     {"postfx", &postfx},
                        {"composite", &composite},   {"frame", &frame}};
    std::printf("%-10s %9s %9s %9s\n", "stage", "min_ms", "median_ms", "max_ms");  // downsample..upsample: post-fx passes
    for (const Row& r : rows) {
        const Summary s = summarize(*r.samples);
        std::printf("%-10s %9.3f %9.3f %9.3f\n", r.name, s.min, s.median, s.max);
    }
    const Summary g = summarize(gbuffer);
    std::printf("throughput at median gbuffer: %.1f Mtri/s, %.1f Mpixel/s\n", tris / (g.median * 1e3),
                pixels / (g.median * 1e3));
    for (const Row& r : rows) {
        const Summary s = summarize(*r.samples);
        std::printf("BENCH scene=%s stage=%s width=%d height=%d threads=%u median_ms=%.3f min_ms=%.3f max_ms=%.3f\n",
                    scene->name.c_str(), r.name, opt.width, opt.height, threads, s.median, s.min, s.max);
    }
    return kExitOk;
}

}  // namespace obscura::cli
