#include "obscura/builtin_scenes.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "corpus_scenes.h"
#include "mesh_builder.h"

namespace obscura {
namespace {

using scenes::addMaterial;
using scenes::addMesh;
using scenes::MeshBuilder;
using scenes::Tessellation;

// A closed room, 24 x 9 x 20 metres, furnished to show ambient occlusion:
// a colonnade with bases and capitals, stairs against the back wall, boxes and
// spheres resting on the floor and against the walls, and a half-open crate.
// Tessellation scales with sqrt(detail) along each axis.
// How far the room's surfaces reach past the seams where they meet (metres):
// far above the rasterizer's 1/256-pixel snapping at any distance in the room.
constexpr float kSeamOverlap = 0.02f;

Scene makeDefaultScene(float detail) {
    Scene s;
    s.name = "default";
    const float k = std::sqrt(std::max(detail, 0.05f));
    const Tessellation n{k};

    const uint32_t floorMat = addMaterial(s, {0.62f, 0.58f, 0.52f});
    const uint32_t wallMat = addMaterial(s, {0.78f, 0.76f, 0.72f});
    const uint32_t stoneMat = addMaterial(s, {0.70f, 0.68f, 0.64f});
    const uint32_t redMat = addMaterial(s, {0.70f, 0.22f, 0.16f});
    const uint32_t blueMat = addMaterial(s, {0.20f, 0.34f, 0.62f});
    const uint32_t goldMat = addMaterial(s, {0.80f, 0.62f, 0.26f});
    const uint32_t crateMat = addMaterial(s, {0.55f, 0.40f, 0.24f}, /*doubleSided=*/true);

    const float x0 = -12, x1 = 12, z0 = -10, z1 = 10, h = 9;
    // Floor, walls and ceiling face into the room. Each is tessellated on its
    // own, so where two meet their vertices do not match (T-junctions, which no
    // fill rule closes); each therefore reaches 2 cm past its edges, behind the
    // surface it meets, and no ray from inside passes between them.
    addMesh(s, floorMat, [&](MeshBuilder& b) { b.overlappingGrid({x0, 0, z1}, {x1 - x0, 0, 0}, {0, 0, z0 - z1}, n(200), n(170), kSeamOverlap); });
    addMesh(s, wallMat, [&](MeshBuilder& b) {
        b.overlappingGrid({x0, 0, z0}, {x1 - x0, 0, 0}, {0, h, 0}, n(120), n(45), kSeamOverlap);  // back
        b.overlappingGrid({x0, 0, z1}, {0, 0, z0 - z1}, {0, h, 0}, n(100), n(45), kSeamOverlap);  // left
        b.overlappingGrid({x1, 0, z0}, {0, 0, z1 - z0}, {0, h, 0}, n(100), n(45), kSeamOverlap);  // right
        b.overlappingGrid({x1, 0, z1}, {x0 - x1, 0, 0}, {0, h, 0}, n(60), n(25), kSeamOverlap);   // front
        b.overlappingGrid({x0, h, z0}, {x1 - x0, 0, 0}, {0, 0, z1 - z0}, n(60), n(50), kSeamOverlap);  // ceiling
    });
    // Colonnade along x at z = -4.
    addMesh(s, stoneMat, [&](MeshBuilder& b) {
        for (int i = 0; i < 7; ++i) {
            const float cx = -9.0f + 3.0f * float(i), cz = -4.0f;
            b.box({cx - 0.75f, 0.0f, cz - 0.75f}, {cx + 0.75f, 0.35f, cz + 0.75f}, 8.0f * k);   // plinth
            b.cylinder({cx, 0.35f, cz}, 0.25f, 0.62f, 0.5f, n(96), n(4));                  // torus-like base
            b.cylinder({cx, 0.6f, cz}, 5.6f, 0.45f, 0.4f, n(96), n(60));                   // shaft
            b.cylinder({cx, 6.2f, cz}, 0.5f, 0.4f, 0.7f, n(96), n(6));                     // echinus
            b.box({cx - 0.85f, 6.7f, cz - 0.85f}, {cx + 0.85f, 7.05f, cz + 0.85f}, 8.0f * k); // abacus
        }
        // Architrave resting on the capitals.
        b.box({-10.0f, 7.05f, -4.9f}, {10.0f, 7.7f, -3.1f}, 6.0f * k);
    });
    // Stairs against the back wall, rising to the right.
    addMesh(s, stoneMat, [&](MeshBuilder& b) {
        for (int i = 0; i < 10; ++i) {
            const float x = 3.0f + 0.45f * float(i);
            b.box({x, 0.0f, -10.0f}, {7.5f, 0.3f * float(i + 1), -7.6f}, 6.0f * k);
        }
    });
    // Boxes on the floor and against the walls.
    addMesh(s, redMat, [&](MeshBuilder& b) {
        b.box({-11.9f, 0.0f, 1.0f}, {-10.1f, 1.8f, 2.8f}, 10.0f * k);  // against the left wall
        b.box({-11.9f, 1.8f, 1.3f}, {-10.7f, 3.0f, 2.5f}, 10.0f * k);  // stacked
        b.box({-2.5f, 0.0f, 2.0f}, {-1.0f, 1.5f, 3.5f}, 10.0f * k);
        b.box({-0.9f, 0.0f, 2.4f}, {-0.1f, 0.8f, 3.2f}, 10.0f * k);    // small one beside it
    });
    addMesh(s, blueMat, [&](MeshBuilder& b) {
        b.box({8.0f, 0.0f, -2.0f}, {11.95f, 1.2f, 0.0f}, 10.0f * k);   // long box against the right wall
        b.box({-8.6f, 0.0f, 5.0f}, {-7.4f, 2.4f, 6.2f}, 10.0f * k);
    });
    // Spheres resting on the floor, one against a wall, one on a box.
    addMesh(s, goldMat, [&](MeshBuilder& b) {
        const int seg = n(160), rings = n(80);
        b.sphere({0.0f, 1.0f, 0.0f}, 1.0f, seg, rings);
        b.sphere({-6.0f, 0.7f, 1.5f}, 0.7f, seg, rings);
        b.sphere({-11.2f, 0.8f, -3.0f}, 0.8f, seg, rings);  // touching the left wall
        b.sphere({9.0f, 1.7f, -1.0f}, 0.5f, seg, rings);    // on the blue box
        b.sphere({2.5f, 0.45f, 1.5f}, 0.45f, seg, rings);
        b.sphere({-3.8f, 0.35f, 4.5f}, 0.35f, seg, rings);
    });
    // Half-open crate: no lid, one side wall cut down.
    addMesh(s, crateMat, [&](MeshBuilder& b) {
        b.openBox({-6.5f, 0.0f, -8.5f}, {-3.5f, 1.6f, -6.5f}, 10.0f * k);
        b.sphere({-5.6f, 0.5f, -7.5f}, 0.5f, n(64), n(32));  // something inside it
    });

    s.defaultCamera = {.eye = {7.5f, 2.6f, 7.5f}, .target = {-2.0f, 1.6f, -4.0f}, .fovYDegrees = 60.0f, .nearPlane = 0.1f, .farPlane = 60.0f};
    return s;
}

Scene makeTriangleScene() {
    Scene s;
    s.name = "triangle";
    const uint32_t mat = addMaterial(s, {0.9f, 0.5f, 0.2f});
    addMesh(s, mat, [](MeshBuilder& b) {
        const glm::vec3 n(0, 0, 1);
        b.triangle(b.vertex({-1.0f, -0.8f, 0}, n), b.vertex({1.0f, -0.6f, 0}, n), b.vertex({-0.1f, 0.9f, 0}, n));
    });
    s.defaultCamera = {.eye = {0, 0, 3}, .target = {0, 0, 0}, .fovYDegrees = 50.0f, .nearPlane = 0.1f, .farPlane = 10.0f};
    return s;
}

// A quad that exactly fills the default view: at distance 1 with a 90 degree
// vertical field of view, the view spans [-aspect, aspect] x [-1, 1]; the quad
// is wider than any aspect up to 4:1.
Scene makeQuadScene() {
    Scene s;
    s.name = "quad";
    const uint32_t mat = addMaterial(s, {0.5f, 0.7f, 0.4f});
    addMesh(s, mat, [](MeshBuilder& b) { b.grid({-4, -1.5f, 0}, {8, 0, 0}, {0, 3, 0}, 1, 1); });
    s.defaultCamera = {.eye = {0, 0, 1}, .target = {0, 0, 0}, .fovYDegrees = 90.0f, .nearPlane = 0.1f, .farPlane = 10.0f};
    return s;
}

Scene makeSpherePlaneScene(float detail) {
    Scene s;
    s.name = "sphere-plane";
    const float k = std::sqrt(std::max(detail, 0.05f));
    const uint32_t floorMat = addMaterial(s, {0.7f, 0.7f, 0.7f});
    const uint32_t ballMat = addMaterial(s, {0.75f, 0.3f, 0.25f});
    addMesh(s, floorMat, [&](MeshBuilder& b) { b.grid({-5, 0, 5}, {10, 0, 0}, {0, 0, -10}, 40, 40); });
    addMesh(s, ballMat, [&](MeshBuilder& b) {
        b.sphere({0, 1, 0}, 1.0f, std::max(8, int(96 * k)), std::max(4, int(48 * k)));
    });
    s.defaultCamera = {.eye = {3.2f, 2.4f, 4.0f}, .target = {0, 0.7f, 0}, .fovYDegrees = 50.0f, .nearPlane = 0.1f, .farPlane = 30.0f};
    return s;
}

// About 1M triangles in a 1000 x 500 grid that fills the default view: at
// 1920x1080 each triangle covers about 2 pixels (1 at 1280x720).
Scene makeTinyTrianglesScene(float detail) {
    Scene s;
    s.name = "tiny-triangles";
    const float k = std::sqrt(std::max(detail, 0.05f));
    const uint32_t mat = addMaterial(s, {0.6f, 0.6f, 0.65f});
    const int nx = int(1000 * k), ny = int(500 * k);
    addMesh(s, mat, [&](MeshBuilder& b) { b.grid({-1.8f, -1.05f, 0}, {3.6f, 0, 0}, {0, 2.1f, 0}, nx, ny); });
    s.defaultCamera = {.eye = {0, 0, 1}, .target = {0, 0, 0}, .fovYDegrees = 90.0f, .nearPlane = 0.1f, .farPlane = 10.0f};
    return s;
}

// Fill rate: eight screen-covering quads (16 triangles), drawn back to front
// so that every layer passes the depth test and writes every pixel.
Scene makeFillScene() {
    Scene s;
    s.name = "fill";
    const uint32_t mat = addMaterial(s, {0.8f, 0.8f, 0.8f});
    addMesh(s, mat, [](MeshBuilder& b) {
        for (int layer = 0; layer < 8; ++layer) {
            const float z = -float(7 - layer) * 0.1f;
            const float half = 1.0f - z;  // covers the 90-degree view at distance 1 - z
            b.grid({-4 * half, -1.5f * half, z}, {8 * half, 0, 0}, {0, 3 * half, 0}, 1, 1);
        }
    });
    s.defaultCamera = {.eye = {0, 0, 1}, .target = {0, 0, 0}, .fovYDegrees = 90.0f, .nearPlane = 0.05f, .farPlane = 10.0f};
    return s;
}

// The material model on show: a row of spheres from rough dielectric to
// polished metal, a row of metals rough to smooth, an emissive, an unlit and
// an alpha-blended sphere, under a warm key spot, a cool point light and a dim directional
// fill, on a grey floor against a back wall.
Scene makeMaterialsScene(float detail) {
    Scene s;
    s.name = "materials";
    const float k = std::sqrt(std::max(detail, 0.05f));
    auto pbr = [&](glm::vec3 color, float metallic, float roughness) {
        const uint32_t m = addMaterial(s, color);
        s.materials[m].metallicRoughness = true;
        s.materials[m].metallic = metallic;
        s.materials[m].roughness = roughness;
        return m;
    };
    const uint32_t floorMat = pbr({0.45f, 0.45f, 0.47f}, 0.0f, 0.9f);
    addMesh(s, floorMat, [&](MeshBuilder& b) {
        b.grid({-8, 0, 10}, {16, 0, 0}, {0, 0, -14}, 64, 56);
        b.grid({-8, 0, -4}, {16, 0, 0}, {0, 6, 0}, 64, 24);
    });
    const int seg = std::max(12, int(64 * k)), rings = std::max(6, int(32 * k));
    for (int i = 0; i < 5; ++i) {
        const float t = float(i) / 4.0f;
        const float x = -4.0f + 2.0f * float(i);
        addMesh(s, pbr({0.85f, 0.3f, 0.2f}, 0.0f, 1.0f - 0.85f * t), [&](MeshBuilder& b) { b.sphere({x, 0.7f, 1.2f}, 0.7f, seg, rings); });
        addMesh(s, pbr({0.95f, 0.75f, 0.35f}, 1.0f, 1.0f - 0.85f * t), [&](MeshBuilder& b) { b.sphere({x, 0.7f, -1.2f}, 0.7f, seg, rings); });
    }
    const uint32_t glow = addMaterial(s, {0.05f, 0.05f, 0.05f});
    s.materials[glow].emissive = glm::vec3(1.6f, 1.0f, 0.4f);
    addMesh(s, glow, [&](MeshBuilder& b) { b.sphere({-1.0f, 0.35f, 3.0f}, 0.35f, seg, rings); });
    const uint32_t flat = addMaterial(s, {0.2f, 0.55f, 0.9f});
    s.materials[flat].unlit = true;
    addMesh(s, flat, [&](MeshBuilder& b) { b.sphere({1.0f, 0.35f, 3.0f}, 0.35f, seg, rings); });
    const uint32_t glass = pbr({0.05f, 0.4f, 0.35f}, 0.0f, 0.1f);
    s.materials[glass].baseColor.a = 0.5f;
    s.materials[glass].alphaBlend = true;
    addMesh(s, glass, [&](MeshBuilder& b) { b.sphere({0.0f, 0.5f, 2.6f}, 0.5f, seg, rings); });
    Light key;
    key.type = Light::Type::kSpot;
    key.color = {1.0f, 0.92f, 0.8f};
    key.intensity = 60.0f;
    key.position = {-3.0f, 6.0f, 5.0f};
    key.direction = glm::normalize(glm::vec3(2.5f, -6.0f, -5.0f));
    key.outerConeAngle = 0.6f;
    key.innerConeAngle = 0.35f;
    Light fill;
    fill.type = Light::Type::kPoint;
    fill.color = {0.6f, 0.75f, 1.0f};
    fill.intensity = 8.0f;
    fill.range = 12.0f;
    fill.position = {5.0f, 2.5f, 3.0f};
    Light sky;
    sky.direction = glm::normalize(glm::vec3(-0.3f, -1.0f, -0.4f));
    sky.intensity = 0.25f;
    s.lights = {key, fill, sky};
    s.defaultCamera = {.eye = {0.0f, 3.2f, 8.5f}, .target = {0.0f, 0.6f, 0.0f}, .fovYDegrees = 45.0f, .nearPlane = 0.1f, .farPlane = 40.0f};
    return s;
}

}  // namespace

const std::vector<BuiltinSceneInfo>& builtinScenes() {
    static const std::vector<BuiltinSceneInfo> kScenes = {
        {"default", "furnished room made to show ambient occlusion (>= 250k triangles; --detail scales it)"},
        {"triangle", "one triangle facing the camera"},
        {"quad", "a quad that fills the whole view"},
        {"sphere-plane", "a sphere resting on a plane"},
        {"tiny-triangles", "about 1M triangles of 1-4 pixels each (benchmark)"},
        {"fill", "eight full-screen layers drawn back to front (fill-rate benchmark)"},
        {"materials", "metallic-roughness spheres, an emissive, an unlit and a blended one, under a spot, a point and a directional light"},
        {"colonnade", "AO corpus: a 32 m hall with two rows of columns, beams, a dais and benches"},
        {"stairwell", "AO corpus: switchback stairs with thin balusters in a 12 m shaft"},
        {"heatsink", "AO corpus: a 10 cm heat sink with 1.5 mm fins and bored bosses"},
        {"bracket", "AO corpus: a 16 cm ribbed bracket with square cut-outs and a hollow hub"},
        {"tabletop", "AO corpus: a table, chairs with thin legs, cups, fruit and books"},
        {"corridor", "AO corpus: a 60 m corridor with pilasters, beams and door frames"},
        {"city", "AO corpus: a kilometre of city blocks and towers"},
        {"harbour", "AO corpus: a container harbour with gantry cranes, 1.4 km wide"},
    };
    return kScenes;
}

std::optional<Scene> makeBuiltinScene(const std::string& name, float detail) {
    if (name == "default") return makeDefaultScene(detail);
    if (name == "triangle") return makeTriangleScene();
    if (name == "quad") return makeQuadScene();
    if (name == "sphere-plane") return makeSpherePlaneScene(detail);
    if (name == "tiny-triangles") return makeTinyTrianglesScene(detail);
    if (name == "fill") return makeFillScene();
    if (name == "materials") return makeMaterialsScene(detail);
    const float k = std::sqrt(std::max(detail, 0.05f));
    if (name == "colonnade") return scenes::makeColonnadeScene(k);
    if (name == "stairwell") return scenes::makeStairwellScene(k);
    if (name == "heatsink") return scenes::makeHeatsinkScene(k);
    if (name == "bracket") return scenes::makeBracketScene(k);
    if (name == "tabletop") return scenes::makeTabletopScene(k);
    if (name == "corridor") return scenes::makeCorridorScene(k);
    if (name == "city") return scenes::makeCityScene(k);
    if (name == "harbour") return scenes::makeHarbourScene(k);
    return std::nullopt;
}

}  // namespace obscura
