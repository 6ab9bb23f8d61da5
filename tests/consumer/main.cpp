// Renders one triangle through the public API only and checks the pixels.
#include <cstdio>

#include <obscura/obscura.h>

int main() {
    obscura::Scene scene;
    obscura::Mesh mesh;
    mesh.positions = {-1, -1, 0, 1, -1, 0, 0, 1, 0};
    mesh.normals = {0, 0, 1, 0, 0, 1, 0, 0, 1};
    mesh.indices = {0, 1, 2};
    scene.meshes.push_back(mesh);
    scene.materials.push_back({});
    scene.instances.push_back({0, 0, glm::mat4(1.0f)});
    obscura::FrameSettings settings;
    settings.width = 64;
    settings.height = 64;
    obscura::FrameRenderer renderer(settings);
    if (!renderer.setScene(scene).ok()) return 1;
    obscura::Camera camera;
    camera.eye = {0, 0, 3};
    obscura::SerialScheduler scheduler;
    const obscura::Status s = renderer.render(camera, scheduler);
    if (!s.ok()) {
        std::fprintf(stderr, "render failed: %s\n", s.message.c_str());
        return 1;
    }
    const auto gb = renderer.gbuffer().view();
    int covered = 0;
    for (int i = 0; i < 64 * 64; ++i) covered += gb.primId[i] != obscura::kNoPrimitive;
    std::printf("consumer: %d of 4096 pixels covered\n", covered);
    return covered > 300 && covered < 3000 ? 0 : 1;
}
