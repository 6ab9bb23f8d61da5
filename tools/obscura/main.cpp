// The `obscura` command-line tool.
#include <cstdio>
#include <cstring>

#include "commands.h"
#include "obscura/builtin_scenes.h"
#include "options.h"

namespace {

void usage(FILE* f) {
    std::fprintf(f,
                 "usage: obscura COMMAND [options]\n\n"
                 "commands:\n"
                 "  render   render one frame to an image file\n"
                 "  batch    render the views of a JSON-lines manifest in one process\n"
                 "  bench    time every stage over many frames\n"
                 "  diff     compare two images (errors, PSNR, heat map)\n"
                 "  info     describe a scene (a .gltf/.glb file or a built-in name)\n"
                 "  gallery  render the SSAO article's figure sequence and a contact sheet\n"
                 "  kernel   generate SSAO sample kernels\n"
                 "  scenes   list the built-in scenes\n"
#ifdef OBSCURA_HAVE_VIEWER
                 "  view     live window with an orbit camera (SDL2)\n"
#endif
                 "\n"
                 "`obscura COMMAND --help` describes each command.\n"
                 "exit status: 0 success, 2 bad usage, 3 bad input, 4 output error\n");
}

int listScenes() {
    for (const obscura::BuiltinSceneInfo& s : obscura::builtinScenes()) std::printf("%-16s %s\n", s.name, s.description);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    using namespace obscura::cli;
    if (argc < 2) {
        usage(stderr);
        return kExitUsage;
    }
    const char* cmd = argv[1];
    if (!std::strcmp(cmd, "-h") || !std::strcmp(cmd, "--help") || !std::strcmp(cmd, "help")) {
        usage(stdout);
        return kExitOk;
    }
    if (!std::strcmp(cmd, "render")) return runRender(argc, argv);
    if (!std::strcmp(cmd, "batch")) return runBatch(argc, argv);
    if (!std::strcmp(cmd, "bench")) return runBench(argc, argv);
    if (!std::strcmp(cmd, "info")) return runInfo(argc, argv);
    if (!std::strcmp(cmd, "diff")) return runDiff(argc, argv);
    if (!std::strcmp(cmd, "kernel")) return runKernel(argc, argv);
    if (!std::strcmp(cmd, "gallery")) return runGallery(argc, argv);
    if (!std::strcmp(cmd, "scenes")) return listScenes();
#ifdef OBSCURA_HAVE_VIEWER
    if (!std::strcmp(cmd, "view")) return runView(argc, argv);
#else
    if (!std::strcmp(cmd, "view")) {
        std::fprintf(stderr, "obscura: this build has no viewer (SDL2 was not found at configure time)\n");
        return kExitUsage;
    }
#endif
    std::fprintf(stderr, "obscura: unknown command '%s'\n", cmd);
    usage(stderr);
    return kExitUsage;
}
