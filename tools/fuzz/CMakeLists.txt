# libFuzzer targets (clang, -DOBSCURA_FUZZ=ON; tools/scripts/fuzz.sh builds and runs them).
foreach(target gltf_loader texture_decode load_and_render cli_options)
  add_executable(fuzz_${target} ${target}_fuzz.cpp)
  target_link_libraries(fuzz_${target} PRIVATE obscura_engine)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_sources(fuzz_cli_options PRIVATE ${PROJECT_SOURCE_DIR}/tools/obscura/options.cpp)
target_include_directories(fuzz_cli_options PRIVATE ${PROJECT_SOURCE_DIR}/tools/obscura)
target_link_libraries(fuzz_cli_options PRIVATE obscura_scenes)
