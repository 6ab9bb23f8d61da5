cmake_minimum_required(VERSION 3.25)
project(Obscura VERSION 0.1.0 LANGUAGES CXX)

option(OBSCURA_BUILD_TESTS "Build the GoogleTest suite" ON)
option(OBSCURA_BUILD_TOOLS "Build the obscura CLI and benchmarks" ON)
option(OBSCURA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Determinism: no FMA contraction (GCC contracts by default in GNU mode, and
# would make a scalar path differ from a SIMD one), no fast-math anywhere.
add_compile_options(-ffp-contract=off -fno-fast-math)
if(OBSCURA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(glm CONFIG REQUIRED)
find_package(hwy CONFIG REQUIRED)
find_package(TBB CONFIG REQUIRED)
find_package(TinyGLTF CONFIG REQUIRED)
find_package(OpenSSL REQUIRED)  # SHA-256 of pixel data (--hash, goldens)
find_package(PkgConfig REQUIRED)
# Debian 12's OpenImageIOConfig.cmake lists /usr/include/opencv4 as an include
# directory and fails at generate time without libopencv-dev; the .pc file is clean.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)

# Warnings for our own targets only.
function(obscura_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion)
endfunction()

add_subdirectory(rasterizer)
add_subdirectory(postfx)
add_subdirectory(scenes)
add_subdirectory(engine)
if(OBSCURA_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(OBSCURA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
