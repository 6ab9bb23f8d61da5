#!/usr/bin/env bash
# consumer_test.sh SOURCE_DIR BUILD_DIR WORK_DIR: installs the build, then builds and runs
# tests/consumer against it with find_package(Obscura), and again with add_subdirectory;
# finally configures and builds the core alone (OBSCURA_CORE_ONLY: GLM + Highway only).
set -euo pipefail
src=$1 build=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$src/tests/consumer" -B "$work/installed" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/installed" -j2 >/dev/null
"$work/installed/consumer"
cmake -S "$src/tests/consumer" -B "$work/subdir" -DOBSCURA_SOURCE_DIR="$src" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/subdir" -j2 --target consumer >/dev/null
"$work/subdir/consumer"
cmake -S "$src" -B "$work/core" -DOBSCURA_CORE_ONLY=ON -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/core" -j2 >/dev/null
echo "consumer: installed package, add_subdirectory and core-only build all work"
