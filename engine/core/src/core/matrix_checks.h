#pragma once
#include <cmath>

#include <glm/mat4x4.hpp>

namespace obscura::detail {

inline bool isFinite(const glm::mat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r])) return false;
    return true;
}

}  // namespace obscura::detail
