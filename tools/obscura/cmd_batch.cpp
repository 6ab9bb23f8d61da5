// obscura batch MANIFEST.jsonl [SCENE] -o DIR: many views in one process, each
// scene loaded once, the next view rendered while the last one's files are written.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "obscura/tbb_scheduler.h"
#include "options.h"
#include "outputs.h"

namespace obscura::cli {
namespace {

using Json = nlohmann::json;

struct BatchOptions {
    std::string manifest;
    int shardIndex = 0, shardCount = 1;
    bool skipExisting = false;
    std::string results;  // --results FILE; default DIR/results.jsonl
    bool shardAuto = false;
    int autoCount = 0;    // --shard-count N, for Kubernetes' JOB_COMPLETION_INDEX
};

double msSince(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

// --shard I/N, or auto (resolved by resolveAutoShard once every option is read).
bool parseShard(const std::string& text, BatchOptions* out) {
    if (text == "auto") {
        out->shardAuto = true;
        return true;
    }
    const size_t slash = text.find('/');
    if (slash == std::string::npos) return false;
    char* end = nullptr;
    const long i = std::strtol(text.c_str(), &end, 10);
    if (end != text.c_str() + slash) return false;
    const long n = std::strtol(text.c_str() + slash + 1, &end, 10);
    if (*end != '\0' || n < 1 || i < 0 || i >= n) return false;
    out->shardIndex = int(i);
    out->shardCount = int(n);
    return true;
}

int parseBatchOption(int ac, char** av, int i, void* ctx, std::string* expected) {
    auto* b = static_cast<BatchOptions*>(ctx);
    const std::string a = av[i];
    if (a == "--skip-existing") {
        b->skipExisting = true;
        return 1;
    }
    if (a == "--results") {
        *expected = "a file name";
        if (i + 1 >= ac) return -1;
        b->results = av[i + 1];
        return 2;
    }
    if (a == "--shard-count") {
        *expected = "a positive integer";
        char* end = nullptr;
        const long n = i + 1 < ac ? std::strtol(av[i + 1], &end, 10) : 0;
        if (i + 1 >= ac || *end != '\0' || n < 1 || n > (1 << 30)) return -1;
        b->autoCount = int(n);
        return 2;
    }
    if (a != "--shard") return 0;
    *expected = "I/N (0 <= I < N) or auto (SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT, or JOB_COMPLETION_INDEX with --shard-count)";
    if (i + 1 >= ac || !parseShard(av[i + 1], b)) return -1;
    return 2;
}

// --shard auto: a Slurm array task (SLURM_ARRAY_TASK_ID of SLURM_ARRAY_TASK_COUNT), else a
// Kubernetes Indexed Job (JOB_COMPLETION_INDEX of --shard-count). An error message, or empty.
std::string resolveAutoShard(BatchOptions* b) {
    if (!b->shardAuto) return "";
    if (const char* id = std::getenv("SLURM_ARRAY_TASK_ID"); id && std::getenv("SLURM_ARRAY_TASK_COUNT")) {
        if (!parseShard(std::string(id) + "/" + std::getenv("SLURM_ARRAY_TASK_COUNT"), b))
            return "--shard auto: SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT are not I and N with 0 <= I < N";
        return "";
    }
    if (const char* index = std::getenv("JOB_COMPLETION_INDEX")) {
        if (b->autoCount < 1) return "--shard auto: JOB_COMPLETION_INDEX is set; give the job's completions with --shard-count N";
        if (!parseShard(std::string(index) + "/" + std::to_string(b->autoCount), b))
            return "--shard auto: JOB_COMPLETION_INDEX is not an index below --shard-count";
        return "";
    }
    return "--shard auto: neither SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT nor JOB_COMPLETION_INDEX is set";
}

glm::vec3 vec3(const Json& j, const char* field) {
    if (!j.is_array() || j.size() != 3) throw std::runtime_error(std::string("camera.") + field + ": expected 3 numbers");
    return {j[0].get<float>(), j[1].get<float>(), j[2].get<float>()};
}

// The view's camera: eye/target/up, or "pose" (16 numbers, row-major
// camera-to-world, OpenGL axes), or "intrinsics" (fx, fy, cx, cy in pixels,
// origin at the top-left corner) with an optional pose; fov, near and far as given.
Camera parseCamera(const Json& c, int width, int height) {
    Camera cam;
    cam.fovYDegrees = c.value("fov", 50.0f);
    cam.nearPlane = c.value("near", 0.1f);
    cam.farPlane = c.value("far", 100.0f);
    if (c.contains("intrinsics")) {
        const Json& k = c["intrinsics"];
        const float fx = k.at("fx").get<float>(), fy = k.at("fy").get<float>(), cx = k.at("cx").get<float>(), cy = k.at("cy").get<float>();
        if (!(fy > 0.0f) || std::fabs(fx - fy) > 1e-3f * fy) throw std::runtime_error("camera.intrinsics: fx must equal fy (square pixels)");
        if (!std::isfinite(cx) || !std::isfinite(cy)) throw std::runtime_error("camera.intrinsics: cx and cy must be finite");
        cam.fovYDegrees = fovYFromFocal(float(height), fy);
        cam.principalShift = {2.0f * cx / float(width) - 1.0f, 1.0f - 2.0f * cy / float(height)};
    }
    if (c.contains("pose")) {
        const Json& p = c["pose"];
        if (!p.is_array() || p.size() != 16) throw std::runtime_error("camera.pose: expected 16 numbers (row-major camera-to-world)");
        auto m = [&](int r, int col) { return p[size_t(4 * r + col)].get<float>(); };
        cam.eye = {m(0, 3), m(1, 3), m(2, 3)};
        cam.target = cam.eye - glm::vec3(m(0, 2), m(1, 2), m(2, 2));
        cam.up = {m(0, 1), m(1, 1), m(2, 1)};
    } else if (c.contains("eye")) {
        cam.eye = vec3(c["eye"], "eye");
        cam.target = vec3(c.at("target"), "target");
        if (c.contains("up")) cam.up = vec3(c["up"], "up");
    } else if (!c.contains("intrinsics")) {
        throw std::runtime_error("camera: needs eye and target, or pose, or intrinsics");
    }
    return cam;
}

// Writes queued files on its own thread, in order; the batch waits for it at the end.
class Writer {
public:
    Writer() : mThread([this] { run(); }) {}
    ~Writer() { finish(); }
    void push(std::string view, std::vector<OutputFile> files, Json result) {
        std::lock_guard<std::mutex> lock(mMutex);
        mQueue.push_back({std::move(view), std::move(files), std::move(result)});
        mWake.notify_one();
    }
    // Waits for every queued file; returns the results in order.
    std::vector<Json> finish() {
        {
            std::lock_guard<std::mutex> lock(mMutex);
            mDone = true;
            mWake.notify_one();
        }
        if (mThread.joinable()) mThread.join();
        return std::move(mResults);
    }

private:
    struct Job {
        std::string view;
        std::vector<OutputFile> files;
        Json result;
    };
    void run() {
        for (;;) {
            Job job;
            {
                std::unique_lock<std::mutex> lock(mMutex);
                mWake.wait(lock, [this] { return mDone || !mQueue.empty(); });
                if (mQueue.empty()) return;
                job = std::move(mQueue.front());
                mQueue.pop_front();
            }
            const auto start = std::chrono::steady_clock::now();
            for (const OutputFile& f : job.files)
                if (Status s = writeOutput(f); !s.ok()) {
                    job.result["status"] = "error";
                    job.result["message"] = s.message;
                    break;
                }
            job.result["write_ms"] = msSince(start);
            mResults.push_back(std::move(job.result));
        }
    }
    std::mutex mMutex;
    std::condition_variable mWake;
    std::deque<Job> mQueue;
    std::vector<Json> mResults;
    bool mDone = false;
    std::thread mThread;
};

struct View {
    int line = 0;
    Json spec;
};

// The manifest's views of this shard (line numbers from 1; blank lines skipped).
std::vector<View> readManifest(const BatchOptions& b, std::string* error) {
    std::ifstream in(b.manifest);
    if (!in) {
        *error = b.manifest + ": cannot open";
        return {};
    }
    std::vector<View> views;
    std::string text;
    int index = 0;
    for (int line = 1; std::getline(in, text); ++line) {
        if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
        if (index++ % b.shardCount != b.shardIndex) continue;
        View v;
        v.line = line;
        v.spec = Json::parse(text, nullptr, false);
        views.push_back(std::move(v));
    }
    return views;
}

// The scenes loaded so far (each once), the one renderer, and the scene it holds.
struct Renderers {
    std::map<std::string, std::unique_ptr<LoadedScene>> scenes;
    std::unique_ptr<FrameRenderer> renderer;
    const LoadedScene* current = nullptr;
};

// Renders one view into `files` (queued for the writer); throws std::runtime_error with the reason.
Json renderView(const View& v, const CommonOptions& base, const BatchOptions& b, const std::string& dir, Renderers& r,
                Scheduler& scheduler, std::vector<OutputFile>* files) {
    const Json& j = v.spec;
    if (j.is_discarded() || !j.is_object()) throw std::runtime_error("not a JSON object");
    CommonOptions opt = base;
    opt.scene = j.value("scene", base.scene);
    opt.width = j.value("width", base.width);
    opt.height = j.value("height", base.height);
    const std::string name = j.value("name", std::to_string(v.line));
    if (name.empty() || name.find('/') != std::string::npos) throw std::runtime_error("name: must be a file name, without '/'");
    const std::string imagePath = (std::filesystem::path(dir) / (name + ".png")).string();
    Json result{{"name", name}, {"line", v.line}, {"status", "ok"}};
    if (b.skipExisting && std::filesystem::exists(imagePath)) {
        result["status"] = "skipped";
        return result;
    }
    auto& slot = r.scenes[opt.scene];
    if (!slot) {
        auto loaded = std::make_unique<LoadedScene>();
        if (loadScene(opt, loaded.get()) != kExitOk) throw std::runtime_error(opt.scene + ": cannot load (see above)");
        slot = std::move(loaded);
    }
    Camera camera = slot->scene.defaultCamera ? *slot->scene.defaultCamera : frameSphere(slot->scene.bounds());
    if (j.contains("camera")) camera = parseCamera(j["camera"], opt.width, opt.height);
    if (const char* problem = cameraProblem(camera)) throw std::runtime_error(std::string("camera: ") + problem);
    const auto start = std::chrono::steady_clock::now();
    FrameSettings settings = frameSettings(opt);
    if (!r.renderer) r.renderer = std::make_unique<FrameRenderer>(settings);
    if (Status s = r.renderer->resize(opt.width, opt.height); !s.ok()) throw std::runtime_error(s.message);
    if (r.current != slot.get()) {
        if (Status s = r.renderer->setScene(slot->scene); !s.ok()) throw std::runtime_error(opt.scene + ": " + s.message);
        r.current = slot.get();
    }
    FrameTimings t;
    if (Status s = r.renderer->render(camera, scheduler, &t); !s.ok()) throw std::runtime_error(s.message);
    files->push_back(imageOutput(imagePath, *r.renderer));
    files->push_back(cameraOutput((std::filesystem::path(dir) / (name + ".camera.json")).string(), camera, opt.width, opt.height));
    const IdSource ids{&slot->scene, &slot->instances};
    bool anyIds = false;
    for (const Json& aov : j.value("aov", Json::array())) {
        const std::string a = aov.is_string() ? aov.get<std::string>() : "";
        if (!isAovName(a)) throw std::runtime_error("aov: unknown pass '" + aov.dump() + "' (" + kAovNames + ")");
        files->push_back(aovOutput(a, aovPath(imagePath, a), *r.renderer, nullptr, &ids));
        anyIds = anyIds || isIdAov(a);
    }
    if (anyIds) files->push_back(idsOutput(aovPath(imagePath, "ids"), ids));
    result["render_ms"] = msSince(start);
    result["frame_ms"] = t.frameMs;
    return result;
}

void progress(bool terminal, size_t done, size_t total, const Json& result) {
    if (terminal) {
        std::fprintf(stderr, "\r[%-30s] %zu/%zu %s", std::string(total ? 30 * done / total : 30, '#').c_str(), done, total,
                     result.value("name", "").c_str());
        if (done == total) std::fprintf(stderr, "\n");
    } else {
        std::printf("%s\n", Json{{"progress", done}, {"total", total}, {"name", result.value("name", "")},
                                 {"status", result.value("status", "")}}.dump().c_str());
        std::fflush(stdout);
    }
}

}  // namespace

int runBatch(int argc, char** argv) {
    BatchOptions b;
    CommonOptions opt;
    if (argc < 3 || argv[2][0] == '-') {
        std::printf("usage: obscura batch MANIFEST.jsonl [SCENE] -o DIR [--shard I/N|auto [--shard-count N]] [--skip-existing]\n"
                    "                     [--results FILE] [options]\n\n"
                    "Renders one view per line of MANIFEST, a JSON object such as\n"
                    "  {\"scene\": \"model.glb\", \"width\": 640, \"height\": 480, \"name\": \"view0001\",\n"
                    "   \"camera\": {\"eye\": [4, 2, 6], \"target\": [0, 0.5, 0], \"up\": [0, 1, 0], \"fov\": 50, \"near\": 0.1, \"far\": 100},\n"
                    "   \"aov\": [\"depth\", \"normal\"]}\n"
                    "(a camera may give \"pose\": 16 numbers, row-major camera-to-world, OpenGL axes, or \"intrinsics\":\n"
                    "{\"fx\", \"fy\", \"cx\", \"cy\"} (pixels, origin at the top-left corner); scene defaults to SCENE, name to the\n"
                    "line number, width and height to --width and --height). Writes DIR/NAME.png (and NAME.AOV.exr),\n"
                    "DIR/results.jsonl or --results FILE (status and timings per view); each scene is loaded once. Exit status 3 if\n"
                    "any view failed (the others are still written).\n\n%s",
                    commonOptionsHelp());
        return argc < 3 ? kExitUsage : kExitOk;
    }
    b.manifest = argv[2];
    if (const std::string err = parseCommon(argc, argv, 3, opt, parseBatchOption, &b); !err.empty()) {
        std::fprintf(stderr, "obscura batch: %s\n", err.c_str());
        return kExitUsage;
    }
    if (opt.output.empty()) {
        std::fprintf(stderr, "obscura batch: -o DIR is required\n");
        return kExitUsage;
    }
    if (const std::string err = resolveAutoShard(&b); !err.empty()) {
        std::fprintf(stderr, "obscura batch: %s\n", err.c_str());
        return kExitUsage;
    }
    std::error_code ec;
    std::filesystem::create_directories(opt.output, ec);
    if (!std::filesystem::is_directory(opt.output, ec)) {
        std::fprintf(stderr, "obscura batch: cannot create folder %s\n", opt.output.c_str());
        return kExitOutput;
    }
    std::string error;
    const std::vector<View> views = readManifest(b, &error);
    if (!error.empty()) {
        std::fprintf(stderr, "obscura batch: %s\n", error.c_str());
        return kExitBadInput;
    }
    TbbScheduler scheduler(opt.threads);
    Renderers renderers;
    Writer writer;
    // A bar for a person at a terminal; JSON lines for whatever reads stdout otherwise.
    const bool terminal = isatty(STDOUT_FILENO) && isatty(STDERR_FILENO);
    size_t done = 0, failed = 0;
    for (const View& v : views) {
        std::vector<OutputFile> files;
        Json result;
        try {
            result = renderView(v, opt, b, opt.output, renderers, scheduler, &files);
        } catch (const std::exception& e) {
            result = Json{{"name", v.spec.is_object() ? v.spec.value("name", std::to_string(v.line)) : std::to_string(v.line)},
                          {"line", v.line}, {"status", "error"}, {"message", b.manifest + ":" + std::to_string(v.line) + ": " + e.what()}};
            std::fprintf(stderr, "obscura batch: %s\n", result["message"].get<std::string>().c_str());
        }
        progress(terminal, ++done, views.size(), result);
        writer.push(result["name"], std::move(files), result);
    }
    const std::vector<Json> results = writer.finish();
    const std::string resultsPath = b.results.empty() ? (std::filesystem::path(opt.output) / "results.jsonl").string() : b.results;
    std::ofstream out(resultsPath);
    for (const Json& r : results) {
        out << r.dump() << "\n";
        if (r.value("status", "") == "error") ++failed;
    }
    out.close();
    std::fprintf(stderr, "obscura batch: %zu views, %zu failed; results in %s\n", results.size(), failed, resultsPath.c_str());
    return failed ? kExitBadInput : (out ? kExitOk : kExitOutput);
}

}  // namespace obscura::cli
