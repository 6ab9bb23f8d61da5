// `obscura gallery`: the figures of "Strided blur and other tips for SSAO"
// (Pranckevičius 2009), rendered by Obscura on one view, plus a contact sheet.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "commands.h"
#include "obscura/image_compare.h"
#include "obscura/image_io.h"
#include "obscura/tbb_scheduler.h"
#include "options.h"

namespace obscura::cli {

int runGallery(int argc, char** argv) {
    CommonOptions opt;
    opt.output = "gallery";
    opt.width = 960;
    opt.height = 540;
    const std::string err = parseCommon(argc, argv, 2, opt);
    if (!err.empty()) {
        std::fprintf(stderr, "obscura gallery: %s\n", err.c_str());
        return kExitUsage;
    }
    if (opt.help) {
        std::printf("usage: obscura gallery [SCENE] [-o DIR] [options]\n\n"
                    "Renders the article's sequence as AO-only images into DIR (default ./gallery):\n"
                    "raw AO at 8 samples with increased contrast; a 9x9 depth/normal-aware blur; stride 2\n"
                    "(17x17); stride 3 (25x25); raw AO at half resolution; half resolution blurred with\n"
                    "stride 3; and that with jittered and with importance-sampled taps; plus contact-sheet.png.\n\n%s",
                    commonOptionsHelp());
        return kExitOk;
    }
    LoadedScene loaded;
    if (int rc = loadScene(opt, &loaded); rc != kExitOk) return rc;
    Camera camera;
    if (int rc = resolveCamera(loaded, opt, &camera); rc != kExitOk) return rc;
    std::error_code ec;
    std::filesystem::create_directories(opt.output, ec);
    if (!std::filesystem::is_directory(opt.output, ec)) {
        std::fprintf(stderr, "obscura gallery: cannot create folder %s\n", opt.output.c_str());
        return kExitOutput;
    }

    struct Figure {
        const char* file;
        const char* label;
        AoResolution res;
        AoBlurMode blur;
        int stride;
        bool jitter, importance;
    };
    const Figure figures[] = {
        {"1-raw", "raw AO, 8 samples", AoResolution::kFull, AoBlurMode::kOff, 1, false, false},
        {"2-blur-9x9", "9x9 blur (depth + normal aware)", AoResolution::kFull, AoBlurMode::kBilateral, 1, false, false},
        {"3-stride2", "stride 2 (17x17)", AoResolution::kFull, AoBlurMode::kBilateral, 2, false, false},
        {"4-stride3", "stride 3 (25x25)", AoResolution::kFull, AoBlurMode::kBilateral, 3, false, false},
        {"5-half-raw", "raw AO at half resolution", AoResolution::kHalf, AoBlurMode::kOff, 1, false, false},
        {"6-half-stride3", "half resolution, stride 3", AoResolution::kHalf, AoBlurMode::kBilateral, 3, false, false},
        {"7-half-stride3-jitter", "half, stride 3, jittered taps", AoResolution::kHalf, AoBlurMode::kBilateral, 3, true, false},
        {"8-half-stride3-importance", "half, stride 3, importance taps", AoResolution::kHalf, AoBlurMode::kBilateral, 3, false, true},
    };
    TbbScheduler scheduler(opt.threads);
    std::vector<std::vector<uint32_t>> images;
    std::vector<SheetImage> sheet;
    for (const Figure& fig : figures) {
        FrameSettings settings = frameSettings(opt);
        settings.ao.method = AoMethod::kHemisphere;  // the article's figures
        settings.ao.sampleCount = 8;
        settings.ao.power = opt.ao.power == 1.0f ? 2.0f : opt.ao.power;  // "increased contrast"
        settings.ao.noise = AoNoise::kTile4;
        settings.ao.resolution = fig.res;
        settings.ao.blurMode = fig.blur;
        settings.ao.blurStride = fig.stride;
        settings.ao.blurTaps = 9;
        settings.ao.blurJitter = fig.jitter;
        settings.ao.blurImportance = fig.importance;
        settings.composite.aoOnly = true;
        FrameRenderer renderer(settings);
        if (Status s = renderer.setScene(loaded.scene); !s.ok()) {
            std::fprintf(stderr, "obscura gallery: %s\n", s.message.c_str());
            return kExitBadInput;
        }
        if (Status s = renderer.render(camera, scheduler); !s.ok()) {
            std::fprintf(stderr, "obscura gallery: %s\n", s.message.c_str());
            return kExitUsage;
        }
        const std::string path = (std::filesystem::path(opt.output) / (std::string(fig.file) + ".png")).string();
        if (Status s = writeRgba8(path, opt.width, opt.height, renderer.image().data(), opt.width, true); !s.ok()) {
            std::fprintf(stderr, "obscura gallery: %s\n", s.message.c_str());
            return kExitOutput;
        }
        std::printf("wrote %s\n", path.c_str());
        images.push_back(renderer.image());
    }
    for (size_t i = 0; i < images.size(); ++i) sheet.push_back({images[i].data(), opt.width, opt.height, figures[i].label});
    const std::string sheetPath = (std::filesystem::path(opt.output) / "contact-sheet.png").string();
    if (Status s = writeContactSheet(sheetPath, sheet, 2); !s.ok()) {
        std::fprintf(stderr, "obscura gallery: %s\n", s.message.c_str());
        return kExitOutput;
    }
    std::printf("wrote %s\n", sheetPath.c_str());
    return kExitOk;
}

}  // namespace obscura::cli
