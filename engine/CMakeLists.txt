add_library(obscura_engine STATIC
  src/ao_metrics.cpp
  src/frame_renderer.cpp
  src/gltf_accessor.cpp
  src/gltf_loader.cpp
  src/image_io.cpp
  src/reference_ao.cpp
  src/scene.cpp
  src/tbb_scheduler.cpp)
target_include_directories(obscura_engine PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include> PRIVATE src)
target_link_libraries(obscura_engine
  PUBLIC obscura_rasterizer obscura_postfx glm::glm
  PRIVATE TBB::tbb PkgConfig::OIIO TinyGLTF::TinyGLTF OpenSSL::Crypto)
obscura_warnings(obscura_engine)

# Ground-truth AO is optional: without Embree the engine builds and says so at run time.
if(embree_FOUND)
  target_link_libraries(obscura_engine PRIVATE embree)
  target_compile_definitions(obscura_engine PRIVATE OBSCURA_HAVE_EMBREE)
endif()
