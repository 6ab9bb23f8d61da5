add_library(obscura_scenes STATIC
  src/builtin_scenes.cpp
  src/corpus_scenes.cpp
  src/mesh_builder.cpp)
target_include_directories(obscura_scenes PUBLIC include PRIVATE src)
# The scenes need only the scene types (obscura_frame); tools that take them also load glTF files.
if(OBSCURA_CORE_ONLY)
  target_link_libraries(obscura_scenes PUBLIC obscura_frame glm::glm PRIVATE obscura_core_internal)
else()
  target_link_libraries(obscura_scenes PUBLIC obscura_engine glm::glm PRIVATE obscura_core_internal)
endif()
obscura_warnings(obscura_scenes)
