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
#include "core/portable_math.h"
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
        yaw = portable::atan2(d.x, d.z);
        pitch = portable::asin(std::clamp(d.y / std::max(distance, 1e-6f), -1.0f, 1.0f));
    }
    glm::vec3 eye() const {
        return target + distance * glm::vec3(portable::cos(pitch) * portable::sin(yaw), portable::sin(pitch), portable::cos(pitch) * portable::cos(yaw));
    }
};

// The window, its renderer and its streaming texture; closed with SDL.
struct Window {
    SDL_Window* window = nullptr;
    SDL_Renderer* renderer = nullptr;
    SDL_Texture* texture = nullptr;

    bool open(int width, int height) {
        if (SDL_Init(SDL_INIT_VIDEO) != 0) return false;
        window = SDL_CreateWindow("obscura view", SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED, width, height, 0);
        renderer = window ? SDL_CreateRenderer(window, -1, SDL_RENDERER_SOFTWARE) : nullptr;
        texture = renderer ? SDL_CreateTexture(renderer, SDL_PIXELFORMAT_RGBA32, SDL_TEXTUREACCESS_STREAMING, width, height) : nullptr;
        return texture != nullptr;
    }
    ~Window() {
        if (texture) SDL_DestroyTexture(texture);
        if (renderer) SDL_DestroyRenderer(renderer);
        if (window) SDL_DestroyWindow(window);
        SDL_Quit();
    }
};

// What the user changed since the last frame.
struct ViewState {
    Orbit orbit;
    AoSettings ao;
    CompositeSettings composite;
    bool dragging = false, moved = false, settingsChanged = false;
};

// Drains the event queue; false when the user quits.
bool handleEvents(ViewState& v) {
    SDL_Event e;
    while (SDL_PollEvent(&e)) {
        if (e.type == SDL_QUIT) return false;
        if (e.type == SDL_MOUSEBUTTONDOWN) v.dragging = true;
        if (e.type == SDL_MOUSEBUTTONUP) v.dragging = false;
        if (e.type == SDL_MOUSEMOTION && v.dragging) {
            v.orbit.yaw -= float(e.motion.xrel) * 0.01f;
            v.orbit.pitch = std::clamp(v.orbit.pitch + float(e.motion.yrel) * 0.01f, -1.5f, 1.5f);
            v.moved = true;
        }
        if (e.type == SDL_MOUSEWHEEL) {
            v.orbit.distance *= e.wheel.y > 0 ? 0.9f : 1.1f;
            v.moved = true;
        }
        if (e.type != SDL_KEYDOWN) continue;
        switch (e.key.keysym.sym) {
            case SDLK_ESCAPE: return false;
            case SDLK_a: v.ao.enabled = !v.ao.enabled; break;
            case SDLK_s: v.ao.blurStride = v.ao.blurStride % 3 + 1; break;
            case SDLK_r:
                v.ao.resolution = v.ao.resolution == AoResolution::kFull   ? AoResolution::kHalf
                                  : v.ao.resolution == AoResolution::kHalf ? AoResolution::kQuarter
                                                                           : AoResolution::kFull;
                break;
            case SDLK_v: v.composite.aoOnly = !v.composite.aoOnly; break;
            default: break;
        }
        v.settingsChanged = true;
    }
    return true;
}

// Reads the window back (what was presented, not the renderer's buffer) and writes it.
int saveScreenshot(const Window& w, int width, int height, const std::string& path) {
    std::vector<uint32_t> shot(size_t(width) * size_t(height));
    if (SDL_RenderReadPixels(w.renderer, nullptr, SDL_PIXELFORMAT_RGBA32, shot.data(), width * 4) != 0) {
        std::fprintf(stderr, "obscura view: cannot read the window back: %s\n", SDL_GetError());
        return kExitOutput;
    }
    if (Status s = writeRgba8(path, width, height, shot.data(), width, true); !s.ok()) {
        std::fprintf(stderr, "obscura view: %s\n", s.message.c_str());
        return kExitOutput;
    }
    std::printf("wrote %s\n", path.c_str());
    return kExitOk;
}

}  // namespace

int runView(int argc, char** argv) {
    CommonOptions opt;
    opt.width = 960;
    opt.height = 540;
    ViewOptions view;
    if (const std::string err = parseCommon(argc, argv, 2, opt, parseViewOption, &view); !err.empty()) {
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
    Window w;
    if (!w.open(opt.width, opt.height)) {
        std::fprintf(stderr, "obscura view: cannot open a window: %s\n", SDL_GetError());
        return kExitFailure;
    }
    const FrameSettings settings = frameSettings(opt);
    FrameRenderer renderer(settings);
    if (Status s = renderer.setScene(loaded.scene); !s.ok()) {
        std::fprintf(stderr, "obscura view: %s\n", s.message.c_str());
        return kExitBadInput;
    }
    TbbScheduler scheduler(opt.threads);
    ViewState state{Orbit(camera), opt.ao, settings.composite};
    for (int frame = 0; handleEvents(state); ++frame) {
        if (state.settingsChanged) {
            (void)renderer.setAoSettings(state.ao);
            renderer.setCompositeSettings(state.composite);
            state.settingsChanged = false;
        }
        if (state.moved) camera.eye = state.orbit.eye();  // until the user moves, exactly the CLI's view
        FrameTimings t;
        if (Status s = renderer.render(camera, scheduler, &t); !s.ok()) {
            std::fprintf(stderr, "obscura view: %s\n", s.message.c_str());
            return kExitFailure;
        }
        SDL_UpdateTexture(w.texture, nullptr, renderer.image().data(), opt.width * 4);
        SDL_RenderClear(w.renderer);
        SDL_RenderCopy(w.renderer, w.texture, nullptr, nullptr);
        if (view.frames && frame + 1 == view.frames)
            return view.screenshot.empty() ? kExitOk : saveScreenshot(w, opt.width, opt.height, view.screenshot);
        SDL_RenderPresent(w.renderer);
        char title[160];
        std::snprintf(title, sizeof title, "obscura view - %s - frame %.1f ms (gbuffer %.1f, post-fx %.1f) - AO %s",
                      loaded.scene.name.c_str(), t.frameMs, t.gbufferMs, t.postfxMs, state.ao.enabled ? "on" : "off");
        SDL_SetWindowTitle(w.window, title);
    }
    return kExitOk;
}

}  // namespace obscura::cli
