# A tiny game-like consumer of an installed Obscura (find_package) or of the
# source tree (add_subdirectory, with -DOBSCURA_SOURCE_DIR=...).
cmake_minimum_required(VERSION 3.25)
project(ObscuraConsumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
if(OBSCURA_SOURCE_DIR)
  set(OBSCURA_BUILD_TESTS OFF CACHE BOOL "" FORCE)
  set(OBSCURA_BUILD_TOOLS OFF CACHE BOOL "" FORCE)
  add_subdirectory(${OBSCURA_SOURCE_DIR} obscura)
else()
  find_package(Obscura REQUIRED)
endif()
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE Obscura::engine)
