// `obscura diff`: compare two images (across versions, where bit identity is not promised).
#include <cstdio>
#include <cstdlib>
#include <string>

#include "commands.h"
#include "obscura/image_io.h"
#include "options.h"

namespace obscura::cli {

int runDiff(int argc, char** argv) {
    std::string a, b, heatmap;
    double failAbove = -1.0;
    for (int i = 2; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "-h" || arg == "--help") {
            std::printf("usage: obscura diff A B [--fail-above MAX] [-o heatmap.png]\n\n"
                        "Compares two images of the same size (values in [0, 1]): max and mean absolute error,\n"
                        "differing pixels, PSNR; the last line is machine-readable. Exit 1 when the max error\n"
                        "exceeds MAX. -o writes a heat map of the per-pixel error.\n");
            return kExitOk;
        }
        if ((arg == "-o" || arg == "--fail-above") && i + 1 < argc) {
            const char* v = argv[++i];
            if (arg == "-o") {
                heatmap = v;
            } else {
                char* end = nullptr;
                failAbove = std::strtod(v, &end);
                if (*end != '\0' || !(failAbove >= 0)) {
                    std::fprintf(stderr, "obscura diff: --fail-above: expected a number >= 0\n");
                    return kExitUsage;
                }
            }
        } else if (!arg.empty() && arg[0] != '-' && a.empty()) {
            a = arg;
        } else if (!arg.empty() && arg[0] != '-' && b.empty()) {
            b = arg;
        } else {
            std::fprintf(stderr, "obscura diff: unexpected argument %s\n", arg.c_str());
            return kExitUsage;
        }
    }
    if (a.empty() || b.empty()) {
        std::fprintf(stderr, "obscura diff: needs two images (see --help)\n");
        return kExitUsage;
    }
    ImageDiff d;
    if (Status s = diffImages(a, b, heatmap, &d); !s.ok()) {
        std::fprintf(stderr, "obscura diff: %s\n", s.message.c_str());
        return s.code == StatusCode::kIoError ? kExitOutput : kExitBadInput;
    }
    std::printf("%dx%d, %d channels\nmax error %.6g\nmean error %.6g\ndiffering pixels %llu\nPSNR %.3f dB\n", d.width,
                d.height, d.channels, d.maxError, d.meanError, (unsigned long long)d.differingPixels, d.psnr);
    if (!heatmap.empty()) std::printf("wrote %s\n", heatmap.c_str());
    std::printf("DIFF max=%.6g mean=%.6g differing=%llu psnr=%.3f\n", d.maxError, d.meanError,
                (unsigned long long)d.differingPixels, d.psnr);
    return failAbove >= 0 && d.maxError > failAbove ? kExitFailure : kExitOk;
}

}  // namespace obscura::cli
