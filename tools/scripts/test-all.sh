#!/usr/bin/env bash
# Every test: install what is missing; the glTF loader tests under AddressSanitizer
# + UBSan (Debug); the golden pixel hashes from a clang++ Release and a g++ Debug
# build (the manifest comes from g++ Release, so this checks compilers and build
# types agree bit for bit); the threaded tests under ThreadSanitizer; each
# libFuzzer target for 15 s; then everything (g++ Release) under CTest.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash tools/scripts/install-deps.sh
jobs="$(nproc)"

cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=Debug -DOBSCURA_SANITIZE=ON -DOBSCURA_BUILD_TOOLS=OFF >/dev/null
cmake --build build-sanitize -j"$jobs" --target obscura_engine_tests
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ./build-sanitize/tests/obscura_engine_tests --gtest_filter='GltfLoader.*' --gtest_brief=1

CXX=clang++ cmake -S . -B build-clang -DCMAKE_BUILD_TYPE=Release -DOBSCURA_BUILD_TESTS=OFF >/dev/null
cmake --build build-clang -j"$jobs" --target obscura
bash tests/cli/golden/check.sh ./build-clang/tools/obscura build-clang/golden-out

cmake -S . -B build-debug -DCMAKE_BUILD_TYPE=Debug -DOBSCURA_BUILD_TESTS=OFF >/dev/null
cmake --build build-debug -j"$jobs" --target obscura
bash tests/cli/golden/check.sh ./build-debug/tools/obscura build-debug/golden-out

bash tools/scripts/tsan.sh build-tsan
bash tools/scripts/fuzz.sh all 15
bash tools/scripts/test-aarch64.sh

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DOBSCURA_BUILD_TESTS=ON >/dev/null
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs"
