cmake_minimum_required(VERSION 3.25)
project(Obscura VERSION 0.1.0 LANGUAGES CXX)

option(OBSCURA_BUILD_TESTS "Build the GoogleTest suite" ON)
option(OBSCURA_BUILD_TOOLS "Build the obscura CLI and benchmarks" ON)
option(OBSCURA_BUILD_VIEWER "Build `obscura view` (needs SDL2; its test needs xvfb-run)" ON)
option(OBSCURA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(OBSCURA_TSAN "Build with ThreadSanitizer (tools/scripts/tsan.sh)" OFF)
option(OBSCURA_FUZZ "Build the libFuzzer targets (clang; tools/scripts/fuzz.sh)" OFF)
option(OBSCURA_BUILD_PYTHON "Build the Python package (pybind11, numpy; tools/python)" ${PROJECT_IS_TOP_LEVEL})
option(OBSCURA_IMAGE_FILES "Write (and, in the tools, read) image files through OpenImageIO; off: the writers fail with kUnsupported and the CLI can still hash (render --hash-only)" ON)
option(OBSCURA_CORE_ONLY "Build only the core, rasterizer, post-fx and frame-renderer libraries (GLM, Highway, meshoptimizer; their tests need GoogleTest)" OFF)
if(OBSCURA_CORE_ONLY)
  set(OBSCURA_BUILD_TOOLS OFF)
endif()
# The extension module loads into a python3 built without sanitizers: not with them.
if(OBSCURA_CORE_ONLY OR OBSCURA_SANITIZE OR OBSCURA_TSAN OR OBSCURA_FUZZ OR NOT OBSCURA_IMAGE_FILES)
  set(OBSCURA_BUILD_PYTHON OFF)
endif()
if(OBSCURA_BUILD_PYTHON)
  # The static libraries link into the shared extension module.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Determinism: no FMA contraction (GCC contracts by default in GNU mode, and
# would make a scalar path differ from a SIMD one), no fast-math anywhere.
# Compiler and flag choices are in docs/performance.md.
add_compile_options(-ffp-contract=off -fno-fast-math)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "aarch64|arm64")
  # NEON only: the kernels keep vectors in arrays and structs, which SVE's sizeless types forbid.
  add_compile_definitions("HWY_DISABLED_TARGETS=(HWY_SVE|HWY_SVE2|HWY_SVE_256|HWY_SVE2_128)")
else()
  # SSSE3: attainable, but no SimdTarget selects it, so its copy of every kernel was dead code.
  add_compile_definitions("HWY_DISABLED_TARGETS=HWY_SSSE3")
endif()
if(OBSCURA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(OBSCURA_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(OBSCURA_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(glm CONFIG REQUIRED)
find_package(hwy CONFIG REQUIRED)
find_package(meshoptimizer CONFIG REQUIRED)
if(NOT OBSCURA_CORE_ONLY)
  find_package(TBB CONFIG REQUIRED)
  find_package(TinyGLTF CONFIG REQUIRED)
endif()
if(NOT OBSCURA_CORE_ONLY AND OBSCURA_IMAGE_FILES)
  find_package(PkgConfig REQUIRED)
  # Debian 12's OpenImageIOConfig.cmake lists /usr/include/opencv4 as an include
  # directory and fails at generate time without libopencv-dev; the .pc file is clean.
  pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET GLOBAL OpenImageIO)
endif()
# The evaluation library (tools and tests only) hashes pixels with OpenSSL and
# traces reference AO with Embree (optional).
set(OBSCURA_BUILD_EVAL OFF)
if(NOT OBSCURA_CORE_ONLY AND (OBSCURA_BUILD_TOOLS OR OBSCURA_BUILD_TESTS OR OBSCURA_FUZZ))
  set(OBSCURA_BUILD_EVAL ON)
  find_package(OpenSSL REQUIRED)
  find_package(embree 3 CONFIG QUIET)
endif()

# Warnings for our own targets only.
function(obscura_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion)
endfunction()

# Where the core lives: engine/ is the library a game links, from its core up;
# rasterizer/ and post-fx/ are the stages built on that core.
add_subdirectory(engine/core)
add_subdirectory(rasterizer)
add_subdirectory(postfx)
add_subdirectory(engine)
if(OBSCURA_BUILD_EVAL OR (OBSCURA_CORE_ONLY AND OBSCURA_BUILD_TESTS))
  add_subdirectory(scenes)
endif()
if(OBSCURA_BUILD_EVAL)
  add_subdirectory(tools/eval)
endif()

# Consumers: add_subdirectory(obscura) gives Obscura::*; `cmake --install` plus
# find_package(Obscura) gives the same targets.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(OBSCURA_EXPORTED obscura_core obscura_rasterizer obscura_postfx)
if(NOT OBSCURA_CORE_ONLY)
  list(APPEND OBSCURA_EXPORTED obscura_frame obscura_engine obscura_image)
endif()
foreach(lib IN LISTS OBSCURA_EXPORTED)
  string(REPLACE "obscura_" "" short ${lib})
  add_library(Obscura::${short} ALIAS ${lib})
  set_target_properties(${lib} PROPERTIES EXPORT_NAME ${short})
  if(OBSCURA_SANITIZE)
    # Instrumented static libraries: whatever links them needs the sanitizer
    # runtimes too (the installed package's consumers included).
    target_link_options(${lib} INTERFACE -fsanitize=address,undefined)
  endif()
endforeach()
# Two export sets: image files (OpenImageIO) are the optional component "image".
list(REMOVE_ITEM OBSCURA_EXPORTED obscura_image)
install(TARGETS ${OBSCURA_EXPORTED} EXPORT ObscuraTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY engine/core/include/ rasterizer/include/ postfx/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT ObscuraTargets NAMESPACE Obscura:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Obscura)
if(NOT OBSCURA_CORE_ONLY)
  install(DIRECTORY engine/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
# Without image files the package has no "image" component (its writers would only fail).
if(NOT OBSCURA_CORE_ONLY AND OBSCURA_IMAGE_FILES)
  install(TARGETS obscura_image EXPORT ObscuraImageTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT ObscuraImageTargets NAMESPACE Obscura:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Obscura)
endif()
set(OBSCURA_CONFIG_CORE_ONLY ${OBSCURA_CORE_ONLY})
configure_package_config_file(cmake/ObscuraConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/ObscuraConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Obscura)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ObscuraConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ObscuraConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/ObscuraConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Obscura)

if(OBSCURA_BUILD_TOOLS)
  if(OBSCURA_BUILD_VIEWER)
    find_package(SDL2 CONFIG REQUIRED)
  endif()
  add_subdirectory(tools)
endif()
if(OBSCURA_FUZZ)
  add_subdirectory(tools/fuzz)
endif()
if(OBSCURA_BUILD_PYTHON)
  add_subdirectory(tools/python)
endif()
if(OBSCURA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
