#pragma once
// Small procedural mesh helpers for the built-in scenes. Every shape is emitted
// with outward normals and counter-clockwise front faces.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "obscura/scene.h"

namespace obscura::scenes {

class MeshBuilder {
public:
    explicit MeshBuilder(Mesh& mesh) : mMesh(mesh) {}

    uint32_t vertex(glm::vec3 p, glm::vec3 n);
    void triangle(uint32_t a, uint32_t b, uint32_t c);

    //! A grid over the parallelogram origin + s*u + t*v, s, t in [0, 1],
    //! subdivided nu x nv times; front face along cross(u, v).
    void grid(glm::vec3 origin, glm::vec3 u, glm::vec3 v, int nu, int nv);
    //! grid() reaching `overlap` past each of its four edges: where two
    //! surfaces tessellated apart meet, each hides the seam behind the other.
    void overlappingGrid(glm::vec3 origin, glm::vec3 u, glm::vec3 v, int nu, int nv, float overlap);
    //! Axis-aligned box [lo, hi], each face a grid with about `cellsPerUnit` cells per unit length.
    void box(glm::vec3 lo, glm::vec3 hi, float cellsPerUnit);
    //! Box with its +Y face missing, visible from both sides when drawn double-sided.
    void openBox(glm::vec3 lo, glm::vec3 hi, float cellsPerUnit);
    //! Sphere of `rings` latitude bands x `segments` longitude segments.
    void sphere(glm::vec3 center, float radius, int segments, int rings);
    //! Capped cylinder along +Y from `base` with varying radius (r0 at the bottom, r1 at the top).
    void cylinder(glm::vec3 base, float height, float r0, float r1, int segments, int stacks);
    //! Hollow cylinder along +Y from `base`: outer and inner walls and the two rings between them.
    void tube(glm::vec3 base, float height, float rOuter, float rInner, int segments);

private:
    Mesh& mMesh;
};

//! Cell and segment counts scaled by k = sqrt(detail) along each axis, at least 3.
struct Tessellation {
    float k;
    int operator()(float base) const { return std::max(3, int(std::lround(base * k))); }
};

//! Appends an opaque material of linear colour `color`; returns its index.
uint32_t addMaterial(Scene& s, glm::vec3 color, bool doubleSided = false);

//! Appends a mesh built by `build(MeshBuilder&)` with one instance of `material`.
template <class Fn>
void addMesh(Scene& s, uint32_t material, Fn&& build, glm::mat4 world = glm::mat4(1.0f)) {
    s.meshes.emplace_back();
    MeshBuilder b(s.meshes.back());
    build(b);
    s.instances.push_back({uint32_t(s.meshes.size() - 1), material, world});
}

}  // namespace obscura::scenes
