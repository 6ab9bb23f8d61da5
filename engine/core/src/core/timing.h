#pragma once
// Stage timings: wall time on the monotonic clock.
#include <chrono>

namespace obscura::detail {

inline double msSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace obscura::detail
