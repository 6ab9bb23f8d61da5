add_library(obscura_rasterizer STATIC
  src/cluster_kernel.cpp
  src/clusters.cpp
  src/edge_coverage.cpp
  src/edge_kernel.cpp
  src/rasterizer.cpp
  src/setup.cpp
  src/setup_kernel.cpp
  src/texture_sample.cpp
  src/tile_kernel.cpp
  src/vertex_kernel.cpp)
target_include_directories(obscura_rasterizer PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include> PRIVATE src)
target_link_libraries(obscura_rasterizer PUBLIC obscura_core glm::glm PRIVATE hwy::hwy $<BUILD_INTERFACE:obscura_core_internal>)
# Compile the portable EMU128 target too: it is the scalar reference path.
target_compile_definitions(obscura_rasterizer PRIVATE HWY_COMPILE_ALL_ATTAINABLE)
obscura_warnings(obscura_rasterizer)
