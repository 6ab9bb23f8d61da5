# The frame renderer and the scene it draws: no threads library, glTF or image
# files, so the core-only build (the aarch64 checks) builds it too.
add_library(obscura_frame STATIC
  src/frame_renderer.cpp
  src/mesh_levels.cpp
  src/scene.cpp)
target_include_directories(obscura_frame PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include> PRIVATE src)
target_link_libraries(obscura_frame
  PUBLIC obscura_core obscura_rasterizer obscura_postfx glm::glm
  PRIVATE meshoptimizer::meshoptimizer $<BUILD_INTERFACE:obscura_core_internal>)
obscura_warnings(obscura_frame)
if(OBSCURA_CORE_ONLY)
  return()
endif()

# What a game links: the frame renderer, glTF loading, the oneTBB scheduler.
add_library(obscura_engine STATIC
  src/gltf_accessor.cpp
  src/gltf_loader.cpp
  src/gltf_schema.cpp
  src/tbb_scheduler.cpp)
target_include_directories(obscura_engine PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include> PRIVATE src)
target_link_libraries(obscura_engine
  PUBLIC obscura_frame
  PRIVATE TBB::tbb TinyGLTF::TinyGLTF $<BUILD_INTERFACE:obscura_core_internal>)
obscura_warnings(obscura_engine)

# Image files (PNG, EXR, ...) through OpenImageIO: a separate library, so that a
# game that hands the renderer its own buffers needs no image library at all.
if(OBSCURA_IMAGE_FILES)
  add_library(obscura_image STATIC src/image_io.cpp)
  target_link_libraries(obscura_image PUBLIC obscura_core PRIVATE PkgConfig::OIIO)
else()
  add_library(obscura_image STATIC src/image_io_unavailable.cpp)
  target_link_libraries(obscura_image PUBLIC obscura_core)
endif()
target_include_directories(obscura_image PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
obscura_warnings(obscura_image)
