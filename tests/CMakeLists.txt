find_package(GTest REQUIRED)
add_executable(obscura_tests
  raster_coverage_test.cpp
  raster_watertight_test.cpp
  raster_shading_test.cpp
  gltf_loader_test.cpp
  ao_test.cpp
  ao_constants_test.cpp
  texture_test.cpp
  determinism_test.cpp
  api_test.cpp
  reference_ao_test.cpp
  ao_reference_regression_test.cpp
  temporal_test.cpp
  composite_test.cpp
  setup_kernel_test.cpp
  cluster_test.cpp)
target_link_libraries(obscura_tests PRIVATE obscura_engine obscura_eval obscura_scenes obscura_core_internal GTest::gtest_main hwy::hwy)
# White-box tests of the post-fx passes and of triangle set-up read internal headers.
target_include_directories(obscura_tests PRIVATE ${PROJECT_SOURCE_DIR}/postfx/src ${PROJECT_SOURCE_DIR}/rasterizer/src)
obscura_warnings(obscura_tests)
include(GoogleTest)
gtest_discover_tests(obscura_tests DISCOVERY_TIMEOUT 60)

# The main job, at small size: the CLI renders the default scene to a PNG.
if(TARGET obscura)
add_test(NAME cli_render_default
  COMMAND ${CMAKE_COMMAND} -DOBSCURA=$<TARGET_FILE:obscura> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_render_test.cmake)
endif()

# Golden images: pixel hashes of every entry in tests/golden/entries.txt.
if(TARGET obscura)
  add_test(NAME golden_hashes
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/golden/check.sh $<TARGET_FILE:obscura> ${CMAKE_CURRENT_BINARY_DIR}/golden-out)
endif()

# Zero-allocation test: its own executable (it replaces malloc), not under sanitizers.
if(NOT OBSCURA_SANITIZE)
  add_executable(obscura_alloc_test alloc_test.cpp)
  target_link_libraries(obscura_alloc_test PRIVATE obscura_engine obscura_scenes GTest::gtest_main)
  obscura_warnings(obscura_alloc_test)
  gtest_discover_tests(obscura_alloc_test DISCOVERY_TIMEOUT 60)
endif()

# A consumer project against the installed package and via add_subdirectory; the core alone.
add_test(NAME consumer_project
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/consumer-work)
set_tests_properties(consumer_project PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)

# The SDL2 viewer under Xvfb: its window, read back, equals the CLI render.
# Registered whenever the viewer is built, so a machine without xvfb-run fails it.
if(TARGET obscura AND OBSCURA_BUILD_VIEWER)
  add_test(NAME view_under_xvfb
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/view_test.sh $<TARGET_FILE:obscura> ${CMAKE_CURRENT_BINARY_DIR}/view-out)
endif()
