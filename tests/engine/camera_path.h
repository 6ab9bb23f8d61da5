#pragma once
// A moving camera for multi-frame tests: the eye turns about the target.
#include <cmath>

#include <glm/vec3.hpp>

#include "obscura/scene.h"

namespace obscura::test {

//! `base` with its eye turned by `radiansPerFrame * frame` about the target's vertical axis.
inline Camera orbit(const Camera& base, int frame, float radiansPerFrame) {
    Camera c = base;
    const float a = radiansPerFrame * float(frame);
    const glm::vec3 d = base.eye - base.target;
    c.eye = base.target + glm::vec3(d.x * std::cos(a) - d.z * std::sin(a), d.y, d.x * std::sin(a) + d.z * std::cos(a));
    return c;
}

}  // namespace obscura::test
