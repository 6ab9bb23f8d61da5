# One test executable per library, its files in tests/LIBRARY/, each file's
# suite named after it (raster_coverage_test.cpp: RasterCoverage.*). The
# rasterizer and post-fx tests need only the core, so the core-only build
# (OBSCURA_CORE_ONLY) builds and runs them too.
find_package(GTest REQUIRED)
include(GoogleTest)

function(obscura_test_executable name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  # White-box tests read the internal headers of the library they test.
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/postfx/src
                             ${PROJECT_SOURCE_DIR}/rasterizer/src)
  target_link_libraries(${name} PRIVATE ${T_LIBS} obscura_core_internal GTest::gtest_main hwy::hwy)
  obscura_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

obscura_test_executable(obscura_rasterizer_tests
  SOURCES rasterizer/raster_coverage_test.cpp rasterizer/raster_watertight_test.cpp rasterizer/setup_kernel_test.cpp
          rasterizer/texture_test.cpp rasterizer/edge_coverage_test.cpp
  LIBS obscura_rasterizer obscura_postfx)
obscura_test_executable(obscura_postfx_tests
  SOURCES postfx/ao_test.cpp postfx/ao_constants_test.cpp postfx/composite_test.cpp
  LIBS obscura_postfx)
obscura_test_executable(obscura_frame_tests
  SOURCES frame/architecture_test.cpp frame/portable_math_test.cpp
  LIBS obscura_frame obscura_scenes)
if(OBSCURA_CORE_ONLY)
  return()
endif()
# Without image files (the aarch64 cross-build): the golden manifest's hashes from the CLI,
# for the best SIMD target and for scalar, through the emulator when cross-compiling.
if(NOT OBSCURA_IMAGE_FILES)
  if(TARGET obscura)
    string(REPLACE ";" " " emulator "${CMAKE_CROSSCOMPILING_EMULATOR}")
    foreach(simd best scalar)
      add_test(NAME golden_hashes_${simd}
        COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/golden/check.sh $<TARGET_FILE:obscura> ${CMAKE_CURRENT_BINARY_DIR}/golden-${simd}
                --hash-only --simd ${simd})
      set_tests_properties(golden_hashes_${simd} PROPERTIES ENVIRONMENT "OBSCURA_EMULATOR=${emulator}")
    endforeach()
  endif()
  return()
endif()

obscura_test_executable(obscura_engine_tests
  SOURCES engine/gltf_loader_test.cpp engine/api_test.cpp engine/determinism_test.cpp engine/temporal_test.cpp
          engine/reference_ao_test.cpp engine/ao_reference_regression_test.cpp engine/ao_kernel_generator_test.cpp
          engine/raster_shading_test.cpp engine/cluster_test.cpp engine/scene_watertight_test.cpp
          engine/threading_test.cpp engine/soak_test.cpp engine/antialias_test.cpp engine/lod_test.cpp
  LIBS obscura_engine obscura_eval obscura_scenes)
target_compile_definitions(obscura_engine_tests PRIVATE OBSCURA_FUZZ_REGRESSIONS="${CMAKE_CURRENT_SOURCE_DIR}/engine/fuzz-regressions")

# Zero-allocation and allocation-failure tests: their own executable (it
# replaces malloc), not under sanitizers.
if(NOT OBSCURA_SANITIZE)
  add_executable(obscura_alloc_test engine/alloc_test.cpp)
  target_include_directories(obscura_alloc_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(obscura_alloc_test PRIVATE obscura_engine obscura_scenes GTest::gtest_main)
  obscura_warnings(obscura_alloc_test)
  gtest_discover_tests(obscura_alloc_test DISCOVERY_TIMEOUT 60)
endif()

# The CLI: the main job at small size, the golden images, the viewer.
if(TARGET obscura)
  add_test(NAME cli_render_default
    COMMAND ${CMAKE_COMMAND} -DOBSCURA=$<TARGET_FILE:obscura> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_render_test.cmake)
  add_test(NAME cli_batch
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/batch_test.sh $<TARGET_FILE:obscura> ${CMAKE_CURRENT_BINARY_DIR}/batch-work)
  # Pixel hashes of every entry in tests/cli/golden/entries.txt.
  add_test(NAME golden_hashes
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/golden/check.sh $<TARGET_FILE:obscura> ${CMAKE_CURRENT_BINARY_DIR}/golden-out)
  # A frame too large for the memory allowed: exit status 3 and a message, no crash.
  if(NOT OBSCURA_SANITIZE)
    add_test(NAME cli_out_of_memory
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/out_of_memory_test.sh $<TARGET_FILE:obscura> ${CMAKE_CURRENT_BINARY_DIR}/oom-out)
  endif()
  # The SDL2 viewer under Xvfb: its window, read back, equals the CLI render.
  # Registered whenever the viewer is built, so a machine without xvfb-run fails it.
  if(OBSCURA_BUILD_VIEWER)
    add_test(NAME view_under_xvfb
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/view_test.sh $<TARGET_FILE:obscura> ${CMAKE_CURRENT_BINARY_DIR}/view-out)
  endif()
endif()

# A consumer project against the installed package and via add_subdirectory; the core alone.
add_test(NAME consumer_project
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/consumer-work)
set_tests_properties(consumer_project PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)

# The Python package with pytest, against the CLI built here.
if(OBSCURA_BUILD_PYTHON AND TARGET obscura)
  add_test(NAME python_package
    COMMAND ${OBSCURA_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_package PROPERTIES
    ENVIRONMENT "PYTHONPATH=${OBSCURA_PYTHON_PACKAGE_DIR};OBSCURA_CLI=$<TARGET_FILE:obscura>")
endif()
