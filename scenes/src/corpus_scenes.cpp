#include "corpus_scenes.h"

#include <algorithm>
#include <cmath>

#include "core/hash.h"
#include "mesh_builder.h"

namespace obscura::scenes {
namespace {

// A deterministic sequence in [0, 1) for scattering objects (no libm, no seed state).
float hash01(uint32_t i) { return float(detail::hash32(i) >> 8) * (1.0f / 16777216.0f); }

}  // namespace

// A closed hall, 32 x 10 x 14 m: two rows of round columns on square plinths,
// a beamed ceiling, a raised dais with steps and benches along the walls.
Scene makeColonnadeScene(float k) {
    Scene s;
    s.name = "colonnade";
    const Tessellation n{k};
    const uint32_t floorMat = addMaterial(s, {0.60f, 0.57f, 0.52f});
    const uint32_t wallMat = addMaterial(s, {0.80f, 0.77f, 0.70f});
    const uint32_t stoneMat = addMaterial(s, {0.68f, 0.66f, 0.62f});
    const uint32_t woodMat = addMaterial(s, {0.45f, 0.30f, 0.18f});
    const float x0 = -16, x1 = 16, z0 = -7, z1 = 7, h = 10;
    addMesh(s, floorMat, [&](MeshBuilder& b) { b.grid({x0, 0, z1}, {x1 - x0, 0, 0}, {0, 0, z0 - z1}, n(64), n(28)); });
    addMesh(s, wallMat, [&](MeshBuilder& b) {
        b.grid({x0, 0, z0}, {x1 - x0, 0, 0}, {0, h, 0}, n(64), n(20));
        b.grid({x0, 0, z1}, {0, 0, z0 - z1}, {0, h, 0}, n(28), n(20));
        b.grid({x1, 0, z0}, {0, 0, z1 - z0}, {0, h, 0}, n(28), n(20));
        b.grid({x1, 0, z1}, {x0 - x1, 0, 0}, {0, h, 0}, n(64), n(20));
        b.grid({x0, h, z0}, {x1 - x0, 0, 0}, {0, 0, z1 - z0}, n(64), n(28));
    });
    addMesh(s, stoneMat, [&](MeshBuilder& b) {
        for (int row = 0; row < 2; ++row)
            for (int i = 0; i < 9; ++i) {
                const float cx = -12.0f + 3.0f * float(i), cz = row ? 3.0f : -3.0f;
                b.box({cx - 0.6f, 0.0f, cz - 0.6f}, {cx + 0.6f, 0.5f, cz + 0.6f}, 4.0f);
                b.cylinder({cx, 0.5f, cz}, 8.0f, 0.4f, 0.34f, n(48), n(16));
                b.box({cx - 0.6f, 8.5f, cz - 0.6f}, {cx + 0.6f, 8.9f, cz + 0.6f}, 4.0f);
            }
        // Beams across the hall on the capitals, and along each row.
        for (int i = 0; i < 9; ++i) {
            const float cx = -12.0f + 3.0f * float(i);
            b.box({cx - 0.25f, 8.9f, z0}, {cx + 0.25f, 10.0f, z1}, 2.0f);
        }
        for (int row = 0; row < 2; ++row) {
            const float cz = row ? 3.0f : -3.0f;
            b.box({x0, 8.9f, cz - 0.3f}, {x1, 9.4f, cz + 0.3f}, 2.0f);
        }
        // Dais with three steps at the far end.
        for (int i = 0; i < 3; ++i) b.box({12.0f + 0.5f * float(i), 0.0f, -5.0f}, {16.0f, 0.2f * float(i + 1), 5.0f}, 2.0f);
    });
    addMesh(s, woodMat, [&](MeshBuilder& b) {
        for (int i = 0; i < 6; ++i) {
            const float cx = -13.0f + 4.5f * float(i);
            for (int side = 0; side < 2; ++side) {
                const float z = side ? 6.2f : -6.8f;
                b.box({cx - 1.0f, 0.42f, z}, {cx + 1.0f, 0.48f, z + 0.6f}, 4.0f);  // seat
                for (int leg = 0; leg < 2; ++leg) {
                    const float lx = cx + (leg ? 0.85f : -0.95f);
                    b.box({lx, 0.0f, z + 0.05f}, {lx + 0.1f, 0.42f, z + 0.55f}, 4.0f);
                }
            }
        }
    });
    s.defaultCamera = Camera{.eye = {-14.0f, 1.7f, 0.0f}, .target = {4.0f, 3.0f, -1.5f}, .fovYDegrees = 60.0f, .nearPlane = 0.1f, .farPlane = 80.0f};
    return s;
}

// A stairwell, 6 x 12 x 6 m: switchback flights with landings, railings of thin
// balusters (2.5 cm square) and a handrail.
Scene makeStairwellScene(float k) {
    Scene s;
    s.name = "stairwell";
    const Tessellation n{k};
    const uint32_t wallMat = addMaterial(s, {0.82f, 0.80f, 0.76f});
    const uint32_t stepMat = addMaterial(s, {0.62f, 0.60f, 0.58f});
    const uint32_t railMat = addMaterial(s, {0.25f, 0.25f, 0.28f});
    const float h = 12.0f, rise = 0.18f, run = 0.28f;
    addMesh(s, wallMat, [&](MeshBuilder& b) {
        b.grid({-3, 0, 3}, {6, 0, 0}, {0, 0, -6}, n(24), n(24));                       // floor
        b.grid({-3, 0, -3}, {6, 0, 0}, {0, h, 0}, n(24), n(48));                       // back
        b.grid({-3, 0, 3}, {0, 0, -6}, {0, h, 0}, n(24), n(48));                       // left
        b.grid({3, 0, -3}, {0, 0, 6}, {0, h, 0}, n(24), n(48));                        // right
        b.grid({3, 0, 3}, {-6, 0, 0}, {0, h, 0}, n(24), n(48));                        // front
        b.grid({-3, h, -3}, {6, 0, 0}, {0, 0, 6}, n(24), n(24));                       // ceiling
    });
    addMesh(s, stepMat, [&](MeshBuilder& b) {
        // Flights of 12 steps (0.18 m rise, 0.28 m run), 1.4 m wide, alternating
        // direction along x, each ending on a landing.
        for (int flight = 0; flight < 4; ++flight) {
            const float y0 = float(flight) * 12.0f * rise;
            const bool east = flight % 2 == 0;
            const float zLo = east ? -3.0f : -1.4f, zHi = east ? -1.6f : 0.0f;
            for (int i = 0; i < 12; ++i) {
                const float xa = east ? -1.7f + run * float(i) : 1.7f - run * float(i + 1);
                b.box({xa, y0 + rise * float(i), zLo}, {xa + run, y0 + rise * float(i + 1), zHi}, 8.0f);
            }
            // Landing slab at the top of the flight.
            const float yTop = y0 + 12.0f * rise;
            b.box({east ? 1.66f : -3.0f, yTop - 0.2f, -3.0f}, {east ? 3.0f : -1.66f, yTop, 0.0f}, 6.0f);
        }
    });
    addMesh(s, railMat, [&](MeshBuilder& b) {
        for (int flight = 0; flight < 4; ++flight) {
            const float y0 = float(flight) * 12.0f * rise;
            const bool east = flight % 2 == 0;
            const float z = east ? -1.62f : -1.4f;
            for (int i = 0; i < 12; ++i) {
                const float xc = east ? -1.7f + run * (float(i) + 0.5f) : 1.7f - run * (float(i) + 0.5f);
                const float yb = y0 + rise * float(i + 1);
                b.box({xc - 0.0125f, yb, z - 0.0125f}, {xc + 0.0125f, yb + 0.9f, z + 0.0125f}, 20.0f);
            }
            // Handrail as a chain of short boxes following the pitch.
            for (int i = 0; i < 12; ++i) {
                const float xa = east ? -1.7f + run * float(i) : 1.7f - run * float(i + 1);
                const float yb = y0 + rise * float(i + 1) + 0.9f;
                b.box({xa, yb, z - 0.03f}, {xa + run, yb + 0.05f, z + 0.03f}, 20.0f);
            }
        }
    });
    s.defaultCamera = Camera{.eye = {2.6f, 1.6f, 2.6f}, .target = {-0.5f, 1.2f, -1.8f}, .fovYDegrees = 70.0f, .nearPlane = 0.05f, .farPlane = 40.0f};
    return s;
}

// A machined heat sink, 10 x 6 cm: a base plate, 14 fins 1.5 mm thick and
// 3 cm tall, four screw bosses with bores, on a bench plate.
Scene makeHeatsinkScene(float k) {
    Scene s;
    s.name = "heatsink";
    const Tessellation n{k};
    const uint32_t benchMat = addMaterial(s, {0.35f, 0.38f, 0.42f});
    const uint32_t aluMat = addMaterial(s, {0.78f, 0.78f, 0.80f});
    addMesh(s, benchMat, [&](MeshBuilder& b) { b.grid({-0.2f, 0, 0.15f}, {0.4f, 0, 0}, {0, 0, -0.3f}, n(20), n(15)); });
    addMesh(s, aluMat, [&](MeshBuilder& b) {
        b.box({-0.05f, 0.0f, -0.03f}, {0.05f, 0.006f, 0.03f}, 200.0f);
        for (int i = 0; i < 14; ++i) {
            const float x = -0.046f + 0.0069f * float(i);
            b.box({x, 0.006f, -0.026f}, {x + 0.0015f, 0.036f, 0.026f}, 400.0f);
        }
        for (int i = 0; i < 4; ++i) {
            const float x = i & 1 ? 0.056f : -0.056f, z = i & 2 ? 0.024f : -0.024f;
            b.tube({x, 0.0f, z}, 0.01f, 0.005f, 0.0022f, n(32));
        }
    });
    s.defaultCamera = Camera{.eye = {0.09f, 0.07f, 0.11f}, .target = {0.0f, 0.012f, 0.0f}, .fovYDegrees = 40.0f, .nearPlane = 0.005f, .farPlane = 2.0f};
    return s;
}

// A cast bracket, 16 cm: an L of two plates joined by triangular ribs, a plate
// with square cut-outs (walls on every side), and a hollow hub.
Scene makeBracketScene(float k) {
    Scene s;
    s.name = "bracket";
    const Tessellation n{k};
    const uint32_t benchMat = addMaterial(s, {0.40f, 0.40f, 0.38f});
    const uint32_t castMat = addMaterial(s, {0.55f, 0.58f, 0.62f});
    addMesh(s, benchMat, [&](MeshBuilder& b) { b.grid({-0.3f, 0, 0.3f}, {0.6f, 0, 0}, {0, 0, -0.6f}, n(20), n(20)); });
    addMesh(s, castMat, [&](MeshBuilder& b) {
        const float t = 0.008f;
        // Base plate, 16 x 10 cm, with a 3 x 2 grid of 2 cm square holes: built as
        // bars between the holes, so every hole has walls.
        const float bx0 = -0.08f, bx1 = 0.08f, bz0 = -0.05f, bz1 = 0.05f;
        const float holesX[3][2] = {{-0.06f, -0.04f}, {-0.01f, 0.01f}, {0.04f, 0.06f}};
        const float holesZ[2][2] = {{-0.035f, -0.015f}, {0.015f, 0.035f}};
        // Solid strips along z between and around the hole columns.
        const float stripX[4][2] = {{bx0, -0.06f}, {-0.04f, -0.01f}, {0.01f, 0.04f}, {0.06f, bx1}};
        for (const auto& sx : stripX) b.box({sx[0], 0.0f, bz0}, {sx[1], t, bz1}, 300.0f);
        for (const auto& hxr : holesX) {
            b.box({hxr[0], 0.0f, bz0}, {hxr[1], t, holesZ[0][0]}, 300.0f);
            b.box({hxr[0], 0.0f, holesZ[0][1]}, {hxr[1], t, holesZ[1][0]}, 300.0f);
            b.box({hxr[0], 0.0f, holesZ[1][1]}, {hxr[1], t, bz1}, 300.0f);
        }
        // Upright plate along the back edge.
        b.box({bx0, t, bz0}, {bx1, 0.09f, bz0 + t}, 300.0f);
        // Ribs: stacked thin slabs forming a triangle between the plates.
        for (int r = 0; r < 3; ++r) {
            const float x = -0.07f + 0.07f * float(r);
            for (int j = 0; j < 8; ++j) {
                const float y = t + 0.008f * float(j), depth = 0.07f * (1.0f - float(j) / 8.0f);
                b.box({x - 0.002f, y, bz0 + t}, {x + 0.002f, y + 0.008f, bz0 + t + depth}, 400.0f);
            }
        }
        // Hollow hub on the upright plate's top.
        b.tube({0.0f, 0.09f, bz0 + 0.004f}, 0.03f, 0.016f, 0.009f, n(48));
    });
    s.defaultCamera = Camera{.eye = {0.16f, 0.14f, 0.20f}, .target = {0.0f, 0.03f, 0.0f}, .fovYDegrees = 40.0f, .nearPlane = 0.01f, .farPlane = 3.0f};
    return s;
}

// A metre-scale table scene on a 4 x 4 m floor: a table with 3 cm legs, two
// chairs with slatted backs, cups, a bowl of fruit and a stack of books.
Scene makeTabletopScene(float k) {
    Scene s;
    s.name = "tabletop";
    const Tessellation n{k};
    const uint32_t floorMat = addMaterial(s, {0.55f, 0.50f, 0.44f});
    const uint32_t woodMat = addMaterial(s, {0.50f, 0.34f, 0.20f});
    const uint32_t ceramicMat = addMaterial(s, {0.85f, 0.85f, 0.82f});
    const uint32_t fruitMat = addMaterial(s, {0.75f, 0.45f, 0.15f});
    const uint32_t bookMat = addMaterial(s, {0.30f, 0.35f, 0.55f});
    addMesh(s, floorMat, [&](MeshBuilder& b) { b.grid({-2, 0, 2}, {4, 0, 0}, {0, 0, -4}, n(40), n(40)); });
    addMesh(s, woodMat, [&](MeshBuilder& b) {
        b.box({-0.6f, 0.72f, -0.4f}, {0.6f, 0.75f, 0.4f}, 20.0f);
        for (int i = 0; i < 4; ++i) {
            const float x = i & 1 ? 0.53f : -0.56f, z = i & 2 ? 0.33f : -0.36f;
            b.box({x, 0.0f, z}, {x + 0.03f, 0.72f, z + 0.03f}, 40.0f);
        }
        for (int c = 0; c < 2; ++c) {
            const float cz = c ? 0.55f : -0.55f, dir = c ? 1.0f : -1.0f, cx = c ? 0.15f : -0.2f;
            b.box({cx - 0.22f, 0.44f, cz - 0.2f}, {cx + 0.22f, 0.47f, cz + 0.2f}, 30.0f);
            for (int i = 0; i < 4; ++i) {
                const float x = cx + (i & 1 ? 0.18f : -0.21f), z = cz + (i & 2 ? 0.17f : -0.2f);
                b.box({x, 0.0f, z}, {x + 0.025f, 0.44f, z + 0.025f}, 40.0f);
            }
            // Back: two posts and three slats, on the side away from the table.
            const float bz = cz + dir * 0.18f;
            for (int i = 0; i < 2; ++i) {
                const float x = cx + (i ? 0.18f : -0.21f);
                b.box({x, 0.47f, bz - 0.0125f}, {x + 0.025f, 0.95f, bz + 0.0125f}, 40.0f);
            }
            for (int i = 0; i < 3; ++i) {
                const float y = 0.6f + 0.12f * float(i);
                b.box({cx - 0.19f, y, bz - 0.01f}, {cx + 0.18f, y + 0.05f, bz + 0.01f}, 40.0f);
            }
        }
    });
    addMesh(s, ceramicMat, [&](MeshBuilder& b) {
        b.tube({-0.3f, 0.75f, 0.1f}, 0.1f, 0.04f, 0.035f, n(40));
        b.cylinder({-0.3f, 0.75f, 0.1f}, 0.005f, 0.035f, 0.035f, n(40), 1);  // the cup's floor
        b.tube({0.35f, 0.75f, -0.15f}, 0.09f, 0.038f, 0.033f, n(40));
        b.cylinder({0.35f, 0.75f, -0.15f}, 0.005f, 0.033f, 0.033f, n(40), 1);
        b.tube({0.05f, 0.75f, 0.0f}, 0.07f, 0.14f, 0.13f, n(64));  // bowl wall
        b.cylinder({0.05f, 0.75f, 0.0f}, 0.008f, 0.13f, 0.13f, n(64), 1);
    });
    addMesh(s, fruitMat, [&](MeshBuilder& b) {
        for (int i = 0; i < 7; ++i) {
            const float r = i ? 0.075f : 0.0f;
            const float ox = r * (hash01(uint32_t(i)) - 0.5f) * 2.0f, oz = r * (hash01(uint32_t(i + 50)) - 0.5f) * 2.0f;
            b.sphere({0.05f + ox, 0.758f + 0.04f, oz}, 0.04f, n(24), n(12));
        }
    });
    addMesh(s, bookMat, [&](MeshBuilder& b) {
        for (int i = 0; i < 4; ++i) {
            const float y = 0.75f + 0.035f * float(i), sh = 0.01f * float(i % 2);
            b.box({0.25f + sh, y, 0.12f - sh}, {0.47f + sh, y + 0.035f, 0.28f - sh}, 40.0f);
        }
        b.box({1.2f, 0.0f, -1.9f}, {1.9f, 0.9f, -1.5f}, 10.0f);  // a low cabinet near the floor's edge
    });
    s.defaultCamera = Camera{.eye = {1.1f, 1.3f, 1.3f}, .target = {0.0f, 0.55f, 0.0f}, .fovYDegrees = 50.0f, .nearPlane = 0.02f, .farPlane = 20.0f};
    return s;
}

// A 60 m corridor, 3 m wide and 3.5 m high: pilasters every 4 m, a skirting
// board, door frames and ceiling beams, for grazing views along walls and floor.
Scene makeCorridorScene(float k) {
    Scene s;
    s.name = "corridor";
    const Tessellation n{k};
    const uint32_t floorMat = addMaterial(s, {0.50f, 0.48f, 0.45f});
    const uint32_t wallMat = addMaterial(s, {0.80f, 0.78f, 0.74f});
    const uint32_t trimMat = addMaterial(s, {0.60f, 0.55f, 0.50f});
    const float z0 = 0.0f, z1 = -60.0f, h = 3.5f;
    addMesh(s, floorMat, [&](MeshBuilder& b) { b.grid({-1.5f, 0, z0}, {3, 0, 0}, {0, 0, z1 - z0}, n(12), n(240)); });
    addMesh(s, wallMat, [&](MeshBuilder& b) {
        b.grid({-1.5f, 0, z0}, {0, 0, z1 - z0}, {0, h, 0}, n(240), n(14));  // left wall faces +x
        b.grid({1.5f, 0, z1}, {0, 0, z0 - z1}, {0, h, 0}, n(240), n(14));   // right wall faces -x
        b.grid({-1.5f, h, z1}, {3, 0, 0}, {0, 0, z0 - z1}, n(12), n(240));   // ceiling
        b.grid({-1.5f, 0, z1}, {3, 0, 0}, {0, h, 0}, n(12), n(14));          // end wall
        b.grid({1.5f, 0, z0}, {-3, 0, 0}, {0, h, 0}, n(12), n(14));    // wall behind the eye
    });
    addMesh(s, trimMat, [&](MeshBuilder& b) {
        for (int i = 0; i < 15; ++i) {
            const float z = -2.0f - 4.0f * float(i);
            b.box({-1.5f, 0.0f, z - 0.2f}, {-1.3f, h, z + 0.2f}, 4.0f);  // pilasters
            b.box({1.3f, 0.0f, z - 0.2f}, {1.5f, h, z + 0.2f}, 4.0f);
            b.box({-1.5f, 3.2f, z - 0.15f}, {1.5f, h, z + 0.15f}, 4.0f);  // beam
        }
        for (int side = 0; side < 2; ++side) {
            const float x = side ? 1.44f : -1.5f;
            b.box({x, 0.0f, z1}, {x + 0.06f, 0.12f, z0}, 2.0f);  // skirting
        }
        // Door frames standing proud of the wall between some pilasters.
        for (int i = 0; i < 7; ++i) {
            const float z = -4.0f - 8.0f * float(i);
            const float x = i % 2 ? 1.38f : -1.5f;
            b.box({x, 0.0f, z - 0.6f}, {x + 0.12f, 2.2f, z - 0.5f}, 8.0f);
            b.box({x, 0.0f, z + 0.5f}, {x + 0.12f, 2.2f, z + 0.6f}, 8.0f);
            b.box({x, 2.1f, z - 0.6f}, {x + 0.12f, 2.25f, z + 0.6f}, 8.0f);
        }
    });
    s.defaultCamera = Camera{.eye = {0.6f, 1.6f, -1.0f}, .target = {-0.2f, 1.2f, -20.0f}, .fovYDegrees = 60.0f, .nearPlane = 0.05f, .farPlane = 100.0f};
    return s;
}

// A kilometre of city: a 12 x 12 grid of blocks on a ground plane, each block a
// cluster of buildings of scattered heights, with a few towers.
Scene makeCityScene(float k) {
    Scene s;
    s.name = "city";
    const Tessellation n{k};
    const uint32_t groundMat = addMaterial(s, {0.40f, 0.40f, 0.40f});
    const uint32_t buildingMat = addMaterial(s, {0.72f, 0.68f, 0.62f});
    const uint32_t towerMat = addMaterial(s, {0.55f, 0.60f, 0.66f});
    addMesh(s, groundMat, [&](MeshBuilder& b) { b.grid({-600, 0, 600}, {1200, 0, 0}, {0, 0, -1200}, n(60), n(60)); });
    addMesh(s, buildingMat, [&](MeshBuilder& b) {
        for (int bz = 0; bz < 12; ++bz)
            for (int bx = 0; bx < 12; ++bx) {
                const float x0 = -480.0f + 80.0f * float(bx), z0 = -480.0f + 80.0f * float(bz);
                for (int j = 0; j < 2; ++j)
                    for (int i = 0; i < 2; ++i) {
                        const uint32_t id = uint32_t(((bz * 12 + bx) * 4 + j * 2 + i));
                        const float hgt = 8.0f + 30.0f * hash01(id) * hash01(id + 1000);
                        const float lx = x0 + 6.0f + 30.0f * float(i), lz = z0 + 6.0f + 30.0f * float(j);
                        b.box({lx, 0.0f, lz}, {lx + 26.0f + 4.0f * hash01(id + 7), hgt, lz + 26.0f}, 0.1f);
                    }
            }
    });
    addMesh(s, towerMat, [&](MeshBuilder& b) {
        for (int i = 0; i < 9; ++i) {
            const float x = -400.0f + 100.0f * float(i % 3) * 3.0f + 40.0f * hash01(uint32_t(i + 300));
            const float z = -400.0f + 300.0f * float(i / 3) + 40.0f * hash01(uint32_t(i + 400));
            b.box({x, 0.0f, z}, {x + 24.0f, 60.0f + 100.0f * hash01(uint32_t(i + 500)), z + 24.0f}, 0.05f);
        }
    });
    s.defaultCamera = Camera{.eye = {-520.0f, 160.0f, 520.0f}, .target = {0.0f, 0.0f, 0.0f}, .fovYDegrees = 45.0f, .nearPlane = 1.0f, .farPlane = 3000.0f};
    return s;
}

// A container harbour, 1.2 km of quay: stacks of 12 m containers, warehouse
// sheds, and gantry cranes of thin lattice beams, on a ground plane.
Scene makeHarbourScene(float k) {
    Scene s;
    s.name = "harbour";
    const Tessellation n{k};
    const uint32_t groundMat = addMaterial(s, {0.45f, 0.44f, 0.42f});
    const uint32_t boxMat = addMaterial(s, {0.65f, 0.35f, 0.25f});
    const uint32_t shedMat = addMaterial(s, {0.70f, 0.72f, 0.70f});
    const uint32_t craneMat = addMaterial(s, {0.80f, 0.60f, 0.15f});
    addMesh(s, groundMat, [&](MeshBuilder& b) { b.grid({-700, 0, 300}, {1400, 0, 0}, {0, 0, -600}, n(70), n(30)); });
    addMesh(s, boxMat, [&](MeshBuilder& b) {
        for (int row = 0; row < 6; ++row)
            for (int i = 0; i < 30; ++i) {
                const uint32_t id = uint32_t(row * 30 + i);
                const int tiers = 1 + int(4.0f * hash01(id));
                const float x = -450.0f + 13.0f * float(i), z = -60.0f + 18.0f * float(row);
                b.box({x, 0.0f, z}, {x + 12.2f, 2.6f * float(tiers), z + 2.45f}, 0.2f);
                if (hash01(id + 99) > 0.3f) b.box({x, 0.0f, z + 2.8f}, {x + 12.2f, 2.6f * float(1 + int(3.0f * hash01(id + 7))), z + 5.25f}, 0.2f);
            }
    });
    addMesh(s, shedMat, [&](MeshBuilder& b) {
        for (int i = 0; i < 4; ++i) {
            const float x = 0.0f + 130.0f * float(i);
            b.box({x, 0.0f, -150.0f}, {x + 110.0f, 18.0f, -80.0f}, 0.1f);
        }
    });
    addMesh(s, craneMat, [&](MeshBuilder& b) {
        for (int c = 0; c < 5; ++c) {
            const float x = -420.0f + 90.0f * float(c), z = 60.0f;
            for (int leg = 0; leg < 4; ++leg) {
                const float lx = x + (leg & 1 ? 16.0f : 0.0f), lz = z + (leg & 2 ? 20.0f : 0.0f);
                b.box({lx, 0.0f, lz}, {lx + 1.2f, 40.0f, lz + 1.2f}, 0.2f);
            }
            b.box({x, 40.0f, z - 40.0f}, {x + 17.2f, 43.0f, z + 60.0f}, 0.2f);  // boom
            for (int j = 0; j < 8; ++j) {  // lattice braces between the legs
                const float y = 4.0f + 4.5f * float(j);
                b.box({x, y, z}, {x + 17.2f, y + 0.5f, z + 0.5f}, 0.5f);
                b.box({x, y, z + 20.7f}, {x + 17.2f, y + 0.5f, z + 21.2f}, 0.5f);
            }
        }
    });
    s.defaultCamera = Camera{.eye = {-520.0f, 70.0f, 180.0f}, .target = {-300.0f, 5.0f, -20.0f}, .fovYDegrees = 50.0f, .nearPlane = 0.5f, .farPlane = 3000.0f};
    return s;
}

}  // namespace obscura::scenes
