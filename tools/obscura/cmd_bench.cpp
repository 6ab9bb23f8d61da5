// `obscura bench`: per-stage min / median / max over N frames after warm-up.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "obscura/tbb_scheduler.h"
#include "options.h"

namespace obscura::cli {
namespace {

struct BenchOptions {
    int frames = 30;
    int warmup = 5;
    std::string compare;  // --compare "OPTIONS": a second configuration, frames alternated
};

int parseBenchOption(int argc, char** argv, int i, void* ctx, std::string* expected) {
    auto* o = static_cast<BenchOptions*>(ctx);
    const std::string a = argv[i];
    if (a == "--compare") {
        if (i + 1 >= argc) return -1;
        o->compare = argv[i + 1];
        return 2;
    }
    if (a != "--frames" && a != "--warmup") return 0;
    const long lo = a == "--frames" ? 1 : 0, hi = 100000;
    *expected = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    if (i + 1 >= argc) return -1;
    char* end = nullptr;
    const long v = std::strtol(argv[i + 1], &end, 10);
    if (*end != '\0' || v < lo || v > hi) return -1;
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

// One frame's stage times, in the order of kStageNames.
constexpr int kStages = 14, kGbufferStage = 4;
constexpr const char* kStageNames[kStages] = {"vertex", "setup",     "raster",    "coverage", "gbuffer", "downsample", "ao",
                                              "blur",   "upsample",  "postfx",    "composite", "antialias", "blend", "frame"};
void appendStages(const FrameTimings& t, std::vector<double> (&out)[kStages]) {
    const double v[kStages] = {t.vertexMs,  t.setupMs,       t.rasterMs,  t.raster.coverageMs, t.gbufferMs,
                               t.ao.downsampleMs, t.ao.aoMs, t.ao.blurMs, t.ao.upsampleMs,     t.postfxMs,
                               t.compositeMs, t.antialiasMs, t.blendMs, t.frameMs};
    for (int k = 0; k < kStages; ++k) out[k].push_back(v[k]);
}

// The base options with `compare`'s words appended (later flags override).
std::string parseCompared(int argc, char** argv, const std::string& compare, CommonOptions* out) {
    std::vector<std::string> words;
    for (int i = 0; i < argc; ++i) {
        if (i >= 2 && std::string(argv[i]) == "--compare") {
            ++i;
            continue;
        }
        words.emplace_back(argv[i]);
    }
    std::istringstream split(compare);
    for (std::string word; split >> word;) words.push_back(word);
    std::vector<char*> args;
    for (std::string& w : words) args.push_back(w.data());
    BenchOptions ignored;
    return parseCommon(int(args.size()), args.data(), 2, *out, parseBenchOption, &ignored);
}

// --compare: frames of the two configurations alternate (A B, then B A), so a
// drift of the machine's speed reaches both alike; per stage, each one's
// median and in how many frame pairs B was faster.
int runComparison(const CommonOptions& optA, const CommonOptions& optB, const BenchOptions& bench, const LoadedScene& loaded) {
    FrameRenderer a(frameSettings(optA)), b(frameSettings(optB));
    for (FrameRenderer* r : {&a, &b}) {
        if (Status s = r->setScene(loaded.scene); !s.ok()) {
            std::fprintf(stderr, "obscura bench: %s\n", s.message.c_str());
            return kExitBadInput;
        }
    }
    Camera camA, camB;
    for (auto [o, c] : {std::pair{&optA, &camA}, std::pair{&optB, &camB}})
        if (int rc = resolveCamera(loaded, *o, c); rc != kExitOk) return rc;
    // One arena when the thread counts agree: with two, the workers move between
    // arenas every frame, and B's first stage pays for it.
    TbbScheduler schedA(optA.threads);
    std::optional<TbbScheduler> ownB;
    if (optB.threads != optA.threads) ownB.emplace(optB.threads);
    TbbScheduler& schedB = ownB ? *ownB : schedA;
    std::vector<double> stagesA[kStages], stagesB[kStages];
    FrameTimings t;
    for (int i = 0; i < bench.warmup + bench.frames; ++i) {
        for (int k = 0; k < 2; ++k) {
            const bool runA = (k == 0) == (i % 2 == 0);
            if (Status s = runA ? a.render(camA, schedA, &t) : b.render(camB, schedB, &t); !s.ok()) {
                std::fprintf(stderr, "obscura bench: %s\n", s.message.c_str());
                return kExitUsage;
            }
            if (i >= bench.warmup) appendStages(t, runA ? stagesA : stagesB);
        }
    }
    std::printf("scene '%s': A = the options, B = the options then --compare '%s'; %d frame pairs, alternated\n",
                loaded.scene.name.c_str(), bench.compare.c_str(), bench.frames);
    std::printf("%-10s %11s %11s %8s %8s\n", "stage", "A median", "B median", "B/A", "B faster");
    for (int k = 0; k < kStages; ++k) {
        int faster = 0;
        for (int f = 0; f < bench.frames; ++f) faster += stagesB[k][size_t(f)] < stagesA[k][size_t(f)] ? 1 : 0;
        const double ma = summarize(stagesA[k]).median, mb = summarize(stagesB[k]).median;
        std::printf("%-10s %11.3f %11.3f %+7.2f%% %5d/%d\n", kStageNames[k], ma, mb, ma > 0 ? 100.0 * (mb / ma - 1.0) : 0.0, faster,
                    bench.frames);
    }
    for (int k = 0; k < kStages; ++k) {
        const Summary sa = summarize(stagesA[k]), sb = summarize(stagesB[k]);
        std::printf("BENCHCMP scene=%s stage=%s a_median_ms=%.3f b_median_ms=%.3f a_min_ms=%.3f b_min_ms=%.3f\n",
                    loaded.scene.name.c_str(), kStageNames[k], sa.median, sb.median, sa.min, sb.min);
    }
    return kExitOk;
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
        std::printf("usage: obscura bench [SCENE] [options] [--frames N] [--warmup N] [--compare \"OPTIONS\"]\n\n"
                    "Renders N frames (default 30) after warm-up frames (default 5) and prints\n"
                    "min / median / max per stage, then one machine-readable BENCH line per stage.\n"
                    "--compare renders each frame twice, with the options (A) and with OPTIONS added (B),\n"
                    "alternating which goes first, and prints both medians per stage and in how many\n"
                    "frames B was faster (BENCHCMP lines): on a machine whose speed drifts, runs minutes\n"
                    "apart compare the minutes. OPTIONS may not change the scene.\n\n%s",
                    commonOptionsHelp());
        return kExitOk;
    }
    CommonOptions optB = opt;
    if (!bench.compare.empty()) {
        optB = CommonOptions{};
        if (const std::string e = parseCompared(argc, argv, bench.compare, &optB); !e.empty()) {
            std::fprintf(stderr, "obscura bench: --compare: %s\n", e.c_str());
            return kExitUsage;
        }
        if (optB.scene != opt.scene || optB.gltfScene != opt.gltfScene || optB.detail != opt.detail) {
            std::fprintf(stderr, "obscura bench: --compare: the options may not change the scene\n");
            return kExitUsage;
        }
    }
    LoadedScene loaded;
    if (int rc = loadScene(opt, &loaded); rc != kExitOk) return rc;
    if (!bench.compare.empty()) return runComparison(opt, optB, bench, loaded);
    const Scene* scene = &loaded.scene;
    FrameRenderer renderer(frameSettings(opt));
    if (Status s = renderer.setScene(*scene); !s.ok()) {
        std::fprintf(stderr, "obscura bench: %s\n", s.message.c_str());
        return kExitBadInput;
    }
    Camera camera;
    if (int rc = resolveCamera(loaded, opt, &camera); rc != kExitOk) return rc;
    TbbScheduler scheduler(opt.threads);

    std::vector<double> stages[kStages];
    FrameTimings t;
    for (int i = 0; i < bench.warmup + bench.frames; ++i) {
        if (Status s = renderer.render(camera, scheduler, &t); !s.ok()) {
            std::fprintf(stderr, "obscura bench: %s\n", s.message.c_str());
            return kExitUsage;
        }
        if (i >= bench.warmup) appendStages(t, stages);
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
    if (t.raster.edgePixels)
        std::printf("anti-aliasing: %llu edge pixels (%.1f%%) given coverage samples\n", (unsigned long long)t.raster.edgePixels,
                    100.0 * double(t.raster.edgePixels) / pixels);
    std::printf("%-10s %9s %9s %9s\n", "stage", "min_ms", "median_ms", "max_ms");  // downsample..upsample: post-fx passes
    for (int k = 0; k < kStages; ++k) {
        const Summary s = summarize(stages[k]);
        std::printf("%-10s %9.3f %9.3f %9.3f\n", kStageNames[k], s.min, s.median, s.max);
    }
    const Summary g = summarize(stages[kGbufferStage]);
    std::printf("throughput at median gbuffer: %.1f Mtri/s, %.1f Mpixel/s\n", tris / (g.median * 1e3),
                pixels / (g.median * 1e3));
    for (int k = 0; k < kStages; ++k) {
        const Summary s = summarize(stages[k]);
        std::printf("BENCH scene=%s stage=%s width=%d height=%d threads=%u median_ms=%.3f min_ms=%.3f max_ms=%.3f\n",
                    scene->name.c_str(), kStageNames[k], opt.width, opt.height, threads, s.median, s.min, s.max);
    }
    return kExitOk;
}

}  // namespace obscura::cli
