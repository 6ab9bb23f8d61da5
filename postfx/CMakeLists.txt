add_library(obscura_postfx STATIC
  src/ao_constants.cpp
  src/ao_kernel.cpp
  src/downsample_pass.cpp
  src/ao_pass.cpp
  src/horizon_pass.cpp
  src/blur_passes.cpp
  src/upsample_pass.cpp
  src/ao_pipeline.cpp
  src/composite.cpp
  src/edge_resolve.cpp
  src/surface_shading.cpp)
target_include_directories(obscura_postfx PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include> PRIVATE src)
# Post-fx reads G-buffer planes only: it needs the core, not the rasterizer.
target_link_libraries(obscura_postfx PUBLIC obscura_core glm::glm PRIVATE hwy::hwy $<BUILD_INTERFACE:obscura_core_internal>)
target_compile_definitions(obscura_postfx PRIVATE HWY_COMPILE_ALL_ATTAINABLE)
obscura_warnings(obscura_postfx)
