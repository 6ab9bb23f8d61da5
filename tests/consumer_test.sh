#!/usr/bin/env bash
# consumer_test.sh SOURCE_DIR BUILD_DIR WORK_DIR: installs the build, then builds and runs
# tests/consumer against it with find_package(Obscura), and again with add_subdirectory;
# finally configures and builds the core alone (OBSCURA_CORE_ONLY: GLM, Highway, meshoptimizer; its
# tests are the main build's and the aarch64 build's, so they are not built a third time here).
# The installed consumer is configured as if OpenSSL and Embree were absent, and
# must link neither them nor OpenImageIO; installed headers name nothing private.
set -euo pipefail
src=$1 build=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
if grep -rlE '#include [<"](hwy/|core/|tiny_gltf|OpenImageIO|openssl|embree|tbb/)' "$work/prefix/include/obscura"; then
  echo "consumer: installed headers above include private or optional dependencies" >&2; exit 1
fi
cmake -S "$src/tests/consumer" -B "$work/installed" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_DISABLE_FIND_PACKAGE_OpenSSL=ON -DCMAKE_DISABLE_FIND_PACKAGE_embree=ON >/dev/null
cmake --build "$work/installed" -j2 >/dev/null
if ldd "$work/installed/consumer" | grep -E 'libcrypto|libssl|embree|OpenImageIO'; then
  echo "consumer: Obscura::engine pulled in the libraries above" >&2; exit 1
fi
"$work/installed/consumer"
# The README's embedding example, as written there, against the installed package.
mkdir -p "$work/readme"
awk '/^```cpp$/ {f = 1; next} /^```$/ {f = 0} f' "$src/README.md" > "$work/readme/main.cpp"
printf '%s\n' 'cmake_minimum_required(VERSION 3.25)' 'project(ReadmeExample LANGUAGES CXX)' \
  'set(CMAKE_CXX_STANDARD 20)' 'find_package(Obscura REQUIRED)' 'add_executable(example main.cpp)' \
  'target_link_libraries(example PRIVATE Obscura::engine)' > "$work/readme/CMakeLists.txt"
cmake -S "$work/readme" -B "$work/readme/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/readme/build" -j2 >/dev/null
cp /usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb "$work/readme/model.glb"
(cd "$work/readme" && ./build/example)
cmake -S "$src/tests/consumer" -B "$work/subdir" -DOBSCURA_SOURCE_DIR="$src" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/subdir" -j2 --target consumer >/dev/null
"$work/subdir/consumer"
cmake -S "$src" -B "$work/core" -DOBSCURA_CORE_ONLY=ON -DOBSCURA_BUILD_TESTS=OFF -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/core" -j2 >/dev/null
echo "consumer: installed package, the README example, add_subdirectory and core-only build all work"
