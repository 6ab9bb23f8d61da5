add_executable(obscura
  obscura/main.cpp
  obscura/options.cpp
  obscura/cmd_render.cpp
  obscura/cmd_batch.cpp
  obscura/outputs.cpp
  obscura/cmd_bench.cpp
  obscura/cmd_info.cpp
  obscura/cmd_kernel.cpp
  obscura/cmd_gallery.cpp
  obscura/cmd_diff.cpp)
target_link_libraries(obscura PRIVATE obscura_engine obscura_image obscura_eval obscura_scenes obscura_core_internal)
obscura_warnings(obscura)

# The live viewer needs SDL2 (built without it, `obscura view` says so).
if(OBSCURA_BUILD_VIEWER)
  target_sources(obscura PRIVATE obscura/cmd_view.cpp)
  target_link_libraries(obscura PRIVATE SDL2::SDL2)
  target_compile_definitions(obscura PRIVATE OBSCURA_HAVE_VIEWER)
endif()
