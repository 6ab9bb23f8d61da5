# What a game links: scene, glTF loading, the frame renderer, the oneTBB scheduler.
add_library(obscura_engine STATIC
  src/frame_renderer.cpp
  src/gltf_accessor.cpp
  src/gltf_loader.cpp
  src/gltf_schema.cpp
  src/mesh_levels.cpp
  src/scene.cpp
  src/tbb_scheduler.cpp)
target_include_directories(obscura_engine PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include> PRIVATE src)
target_link_libraries(obscura_engine
  PUBLIC obscura_core obscura_rasterizer obscura_postfx glm::glm
  PRIVATE TBB::tbb TinyGLTF::TinyGLTF meshoptimizer::meshoptimizer $<BUILD_INTERFACE:obscura_core_internal>)
obscura_warnings(obscura_engine)

# Image files (PNG, EXR, ...) through OpenImageIO: a separate library, so that a
# game that hands the renderer its own buffers needs no image library at all.
add_library(obscura_image STATIC src/image_io.cpp)
target_include_directories(obscura_image PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(obscura_image PUBLIC obscura_core PRIVATE PkgConfig::OIIO)
obscura_warnings(obscura_image)
