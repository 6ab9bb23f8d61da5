# Evaluation code for the tools and tests, never linked into the engine: AO
# error metrics, the ray-traced reference AO, pixel hashes, image diffs and
# contact sheets, the SSAO kernel generator.
add_library(obscura_eval STATIC
  src/ao_kernel_generator.cpp
  src/ao_metrics.cpp
  src/pixel_hash.cpp
  src/reference_ao.cpp)
target_include_directories(obscura_eval PUBLIC include PRIVATE src)
target_link_libraries(obscura_eval PUBLIC obscura_engine obscura_image glm::glm
  PRIVATE OpenSSL::Crypto $<BUILD_INTERFACE:obscura_core_internal>)
if(OBSCURA_IMAGE_FILES)
  target_sources(obscura_eval PRIVATE src/image_compare.cpp)
  target_link_libraries(obscura_eval PRIVATE PkgConfig::OIIO)
else()
  target_sources(obscura_eval PRIVATE src/image_compare_unavailable.cpp)
endif()
obscura_warnings(obscura_eval)

# Ground-truth AO is optional: without Embree the tools build and say so at run time.
if(embree_FOUND)
  target_link_libraries(obscura_eval PRIVATE embree)
  target_compile_definitions(obscura_eval PRIVATE OBSCURA_HAVE_EMBREE)
endif()
