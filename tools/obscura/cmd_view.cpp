// `obscura view`: a live SDL2 window over the public API, as a game would use it.
// Mouse drag orbits, the wheel zooms; keys: A AO on/off, S blur stride 1-3,
// R AO resolution full/half/quarter, V lit/AO view, Esc quits. The frame time is
// in the title. --frames N --screenshot FILE renders N frames, reads the window
// back, writes it and exits (CI runs this under Xvfb).
#include <SDL.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "commands.h"
#include "obscura/image_io.h"
#include "obscura/tbb_scheduler.h"
#include "options.h"

namespace obscura::cli {
namespace {

struct ViewOptions {
    int frames = 0;  // 0: until closed
    std::string screenshot;
};

int parseViewOption(int argc, char** argv, int i, void* ctx, std::string* expected) {
    auto* o = static_cast<ViewOptions*>(ctx);
    const std::string a = argv[i];
    if (a != "--frames" && a != "--screenshot") return 0;
    if (i + 1 >= argc) return -1;
    if (a == "--screenshot") {
        o->screenshot = argv[i + 1];
    } else {
        *expected = "an integer in [1, 1000000]";
        char* end = nullptr;
        const long n = std::strtol(argv[i + 1], &end, 10);
        if (*end != '\0' || n < 1 || n > 1000000) return -1;
        o->frames = int(n);
    }
    return 2;
}

// Orbit: the camera's offset from the target in spherical coordinates.
struct Orbit {
    glm::vec3 target;
    float distance, yaw, pitch;
    explicit Orbit(const Camera& c) : target(c.target) {
        const glm::vec3 d = c.eye - c.target;
        distance = glm::length(d);
        yaw = std::atan2(d.x, d.z);
        pitch = std::asin(std::clamp(d.y / std::max(distance, 1e-6f), -1.0f, 1.0f));
    }
    glm::vec3 eye() const {
        return target + distance * glm::vec3(std::cos(pitch) * std::sin(yaw), std::sin(pitch), std::cos(pitch) * std::cos(yaw));
    }
};

}  // namespace

int runView(int argc, char** argv) {
    CommonOptions opt;
    opt.width = 960;
    opt.height = 540;
    ViewOptions view;
    const std::string err = parseCommon(argc, argv, 2, opt, parseViewOption, &view);
    if (!err.empty()) {
        std::fprintf(stderr, "obscura view: %s\n", err.c_str());
        return kExitUsage;
    }
    if (opt.help) {
        std::printf("usage: obscura view [SCENE] [options] [--frames N --screenshot FILE]\n\n"
                    "Live window: drag to orbit, wheel to zoom; A toggles AO, S cycles the blur stride,\n"
                    "R cycles the AO resolution, V switches lit/AO view, Esc quits.\n\n%s",
                    commonOptionsHelp());
        return kExitOk;
    }
    LoadedScene loaded;
    if (int rc = loadScene(opt, &loaded); rc != kExitOk) return rc;
    Camera camera;
    if (int rc = resolveCamera(loaded, opt, &camera); rc != kExitOk) return rc;

    if (SDL_Init(SDL_INIT_VIDEO) != 0) {
        std::fprintf(stderr, "obscura view: cannot open a display: %s\n", SDL_GetError());
        return kExitFailure;
    }
    SDL_Window* window = SDL_CreateWindow("obscura view", SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED, opt.width,
                                          opt.height, 0);
    SDL_Renderer* sdl = window ? SDL_CreateRenderer(window, -1, SDL_RENDERER_SOFTWARE) : nullptr;
    SDL_Texture* texture =
        sdl ? SDL_CreateTexture(sdl, SDL_PIXELFORMAT_RGBA32, SDL_TEXTUREACCESS_STREAMING, opt.width, opt.height) : nullptr;
    if (!texture) {
        std::fprintf(stderr, "obscura view: %s\n", SDL_GetError());
        SDL_Quit();
        return kExitFailure;
    }

    const FrameSettings settings = frameSettings(opt);
    FrameRenderer renderer(settings);
    if (Status s = renderer.setScene(loaded.scene); !s.ok()) {
        std::fprintf(stderr, "obscura view: %s\n", s.message.c_str());
        SDL_Quit();
        return kExitBadInput;
    }
    TbbScheduler scheduler(opt.threads);
    Orbit orbit(camera);
    AoSettings ao = opt.ao;
    CompositeSettings composite = settings.composite;
    int rc = kExitOk;
    bool running = true, dragging = false, moved = false;
    for (int frame = 0; running; ++frame) {
        SDL_Event e;
        while (SDL_PollEvent(&e)) {
            if (e.type == SDL_QUIT) running = false;
            if (e.type == SDL_MOUSEBUTTONDOWN) dragging = true;
            if (e.type == SDL_MOUSEBUTTONUP) dragging = false;
            if (e.type == SDL_MOUSEMOTION && dragging) {
                orbit.yaw -= float(e.motion.xrel) * 0.01f;
                orbit.pitch = std::clamp(orbit.pitch + float(e.motion.yrel) * 0.01f, -1.5f, 1.5f);
                moved = true;
            }
            if (e.type == SDL_MOUSEWHEEL) {
                orbit.distance *= e.wheel.y > 0 ? 0.9f : 1.1f;
                moved = true;
            }
            if (e.type == SDL_KEYDOWN) {
                switch (e.key.keysym.sym) {
                    case SDLK_ESCAPE: running = false; break;
                    case SDLK_a: ao.enabled = !ao.enabled; break;
                    case SDLK_s: ao.blurStride = ao.blurStride % 3 + 1; break;
                    case SDLK_r:
                        ao.resolution = ao.resolution == AoResolution::kFull ? AoResolution::kHalf
                                        : ao.resolution == AoResolution::kHalf ? AoResolution::kQuarter : AoResolution::kFull;
                        break;
                    case SDLK_v: composite.aoOnly = !composite.aoOnly; break;
                    default: break;
                }
                (void)renderer.setAoSettings(ao);
                renderer.setCompositeSettings(composite);
            }
        }
        if (!running) break;
        if (moved) camera.eye = orbit.eye();  // until the user moves, exactly the CLI's view
        FrameTimings t;
        if (Status s = renderer.render(camera, scheduler, &t); !s.ok()) {
            std::fprintf(stderr, "obscura view: %s\n", s.message.c_str());
            rc = kExitFailure;
            break;
        }
        SDL_UpdateTexture(texture, nullptr, renderer.image().data(), opt.width * 4);
        SDL_RenderClear(sdl);
        SDL_RenderCopy(sdl, texture, nullptr, nullptr);
        if (view.frames && frame + 1 == view.frames) {
            if (!view.screenshot.empty()) {
                std::vector<uint32_t> shot(size_t(opt.width) * size_t(opt.height));
                if (SDL_RenderReadPixels(sdl, nullptr, SDL_PIXELFORMAT_RGBA32, shot.data(), opt.width * 4) != 0) {
                    std::fprintf(stderr, "obscura view: cannot read the window back: %s\n", SDL_GetError());
                    rc = kExitOutput;
                } else if (Status s = writeRgba8(view.screenshot, opt.width, opt.height, shot.data(), opt.width); !s.ok()) {
                    std::fprintf(stderr, "obscura view: %s\n", s.message.c_str());
                    rc = kExitOutput;
                } else {
                    std::printf("wrote %s\n", view.screenshot.c_str());
                }
            }
            running = false;
        }
        SDL_RenderPresent(sdl);
        char title[160];
        std::snprintf(title, sizeof title, "obscura view - %s - frame %.1f ms (gbuffer %.1f, post-fx %.1f) - AO %s", loaded.scene.name.c_str(),
                      t.frameMs, t.gbufferMs, t.postfxMs, ao.enabled ? "on" : "off");
        SDL_SetWindowTitle(window, title);
    }
    SDL_DestroyTexture(texture);
    SDL_DestroyRenderer(sdl);
    SDL_DestroyWindow(window);
    SDL_Quit();
    return rc;
}

}  // namespace obscura::cli
