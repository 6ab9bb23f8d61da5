add_library(obscura_scenes STATIC
  src/builtin_scenes.cpp
  src/corpus_scenes.cpp
  src/mesh_builder.cpp)
target_include_directories(obscura_scenes PUBLIC include PRIVATE src)
target_link_libraries(obscura_scenes PUBLIC obscura_engine glm::glm PRIVATE obscura_core_internal)
obscura_warnings(obscura_scenes)
