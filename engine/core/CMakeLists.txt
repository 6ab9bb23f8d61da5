# The foundation the stages share: status, scheduler, SIMD target selection,
# the G-buffer and its allocator, the sRGB transfer functions, libm-free transcendentals.
add_library(obscura_core STATIC
  src/color.cpp
  src/portable_math.cpp
  src/simd.cpp)
target_include_directories(obscura_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(obscura_core PUBLIC glm::glm PRIVATE hwy::hwy)
obscura_warnings(obscura_core)

# Headers the stages share but a user never sees (per-object SIMD dispatch over
# Highway, SIMD normal decoding, timers, matrix checks): linked only inside the
# build, never installed.
add_library(obscura_core_internal INTERFACE)
target_include_directories(obscura_core_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(obscura_core_internal INTERFACE obscura_core hwy::hwy)
