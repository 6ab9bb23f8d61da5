// `obscura diff`: compare two images (across versions, where bit identity is not promised).
#include <cstdio>
#include <cstdlib>
#include <string>
#include <tuple>
#include <vector>

#include "commands.h"
#include "obscura/ao_metrics.h"
#include "obscura/image_compare.h"
#include "obscura/image_io.h"
#include "options.h"

namespace obscura::cli {

int runDiff(int argc, char** argv) {
    std::string a, b, heatmap, mask;
    double failAbove = -1.0;
    bool aoMode = false;
    for (int i = 2; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "-h" || arg == "--help") {
            std::printf("usage: obscura diff A B [--fail-above MAX] [-o heatmap.png]\n"
                        "       obscura diff --ao A B [--mask M]\n\n"
                        "--ao: A is an AO estimate and B the reference (channel 0 of each); reports RMSE,\n"
                        "mean bias, Pearson correlation, SSIM (11x11 Gaussian, sigma 1.5) and the RMSE after the\n"
                        "best affine fit of A to B, over the pixels where M (e.g. a depth AOV) is > 0.\n\n"
                        "Compares two images of the same size (values in [0, 1]): max and mean absolute error,\n"
                        "differing pixels, PSNR; the last line is machine-readable. Exit 1 when the max error\n"
                        "exceeds MAX. -o writes a heat map of the per-pixel error.\n");
            return kExitOk;
        }
        if (arg == "--ao") {
            aoMode = true;
            continue;
        }
        if (arg == "--mask" && i + 1 < argc) {
            mask = argv[++i];
            continue;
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
    if (aoMode) {
        std::vector<float> pa, pb, pm;
        int wa = 0, ha = 0, wb = 0, hb = 0, wm = 0, hm = 0;
        for (auto [path, buf, w, h] : {std::tuple{&a, &pa, &wa, &ha}, std::tuple{&b, &pb, &wb, &hb}}) {
            if (Status s = readChannel0(*path, buf, w, h); !s.ok()) {
                std::fprintf(stderr, "obscura diff: %s\n", s.message.c_str());
                return kExitBadInput;
            }
        }
        if (!mask.empty()) {
            if (Status s = readChannel0(mask, &pm, &wm, &hm); !s.ok()) {
                std::fprintf(stderr, "obscura diff: %s\n", s.message.c_str());
                return kExitBadInput;
            }
        }
        if (wa != wb || ha != hb || (!mask.empty() && (wm != wa || hm != ha))) {
            std::fprintf(stderr, "obscura diff: the images (and mask) must have the same size\n");
            return kExitBadInput;
        }
        const AoErrorMetrics m = aoErrorMetrics(pa.data(), pb.data(), mask.empty() ? nullptr : pm.data(), wa, ha);
        std::printf("pixels %llu\nRMSE %.5f\nbias %.5f\nPearson %.5f\nSSIM %.5f\nfit RMSE %.5f (B = %.4f A + %.4f)\n",
                    (unsigned long long)m.pixels, m.rmse, m.bias, m.pearson, m.ssim, m.fitRmse, m.fitScale, m.fitOffset);
        std::printf("AODIFF pixels=%llu rmse=%.5f bias=%.5f pearson=%.5f ssim=%.5f fit_rmse=%.5f\n",
                    (unsigned long long)m.pixels, m.rmse, m.bias, m.pearson, m.ssim, m.fitRmse);
        return kExitOk;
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
