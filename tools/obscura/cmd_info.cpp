// `obscura info`: what a scene holds, and every warning its loading produced.
#include <cstdio>

#include "commands.h"
#include "options.h"

namespace obscura::cli {

int runInfo(int argc, char** argv) {
    CommonOptions opt;
    const std::string err = parseCommon(argc, argv, 2, opt);
    if (!err.empty()) {
        std::fprintf(stderr, "obscura info: %s\n", err.c_str());
        return kExitUsage;
    }
    if (opt.help) {
        std::printf("usage: obscura info SCENE [--scene N] [--detail D]\n\n"
                    "Prints triangles, nodes, meshes, materials, textures, bounds, cameras and warnings.\n");
        return kExitOk;
    }
    LoadedScene loaded;
    if (int rc = loadScene(opt, &loaded, /*printWarnings=*/false); rc != kExitOk) return rc;
    const Scene& s = loaded.scene;
    const BoundingSphere b = s.bounds();
    std::printf("scene:      %s\n", s.name.c_str());
    std::printf("triangles:  %llu\n", (unsigned long long)s.numTriangles());
    std::printf("nodes:      %zu\n", loaded.numNodes);
    std::printf("instances:  %zu\n", s.instances.size());
    std::printf("meshes:     %zu\n", s.meshes.size());
    std::printf("materials:  %zu\n", s.materials.size());
    std::printf("textures:   %zu\n", loaded.numTextures);
    std::printf("bounds:     centre %g,%g,%g radius %g\n", b.center.x, b.center.y, b.center.z, b.radius);
    std::printf("cameras:    %zu\n", loaded.cameras.size());
    for (size_t i = 0; i < loaded.cameras.size(); ++i)
        std::printf("  camera %zu %s: %s\n", i, loaded.cameras[i].name.c_str(), cameraFlags(loaded.cameras[i].camera).c_str());
    std::printf("load time:  %.2f ms\n", loaded.loadMs);
    std::printf("warnings:   %zu\n", loaded.warnings.size());
    for (const std::string& w : loaded.warnings) std::printf("  %s\n", w.c_str());
    return kExitOk;
}

}  // namespace obscura::cli
