#!/usr/bin/env bash
# Every test: install what is missing; a g++ Debug build under AddressSanitizer + UBSan:
# the glTF loader tests and the golden pixel hashes from its CLI; the golden hashes from a
# clang++ Release build (the manifest comes from g++ Release, so this checks compilers and
# build types agree bit for bit); the threaded tests under ThreadSanitizer; each libFuzzer
# target for 15 s; the aarch64 cross-build under qemu; then everything (g++ Release) under
# CTest. Each step prints its time.
set -euo pipefail
cd "$(dirname "$0")/../.."
start=$(date +%s) step_start=$(date +%s)
step_done() {
  local now
  now=$(date +%s)
  echo "test-all: $1 in $((now - step_start)) s (total $((now - start)) s)"
  step_start=$now
}
bash tools/scripts/install-deps.sh
jobs="$(nproc)"
step_done "set-up"

cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=Debug -DOBSCURA_SANITIZE=ON -DOBSCURA_BUILD_VIEWER=OFF >/dev/null
cmake --build build-sanitize -j"$jobs" --target obscura_engine_tests obscura
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
./build-sanitize/tests/obscura_engine_tests --gtest_filter='GltfLoader.*' --gtest_brief=1
bash tests/cli/golden/check.sh ./build-sanitize/tools/obscura build-sanitize/golden-out
unset ASAN_OPTIONS UBSAN_OPTIONS
step_done "g++ Debug + sanitizers: glTF loader tests, goldens"

CXX=clang++ cmake -S . -B build-clang -DCMAKE_BUILD_TYPE=Release -DOBSCURA_BUILD_TESTS=OFF >/dev/null
cmake --build build-clang -j"$jobs" --target obscura
bash tests/cli/golden/check.sh ./build-clang/tools/obscura build-clang/golden-out
step_done "clang++ Release: goldens"

bash tools/scripts/tsan.sh build-tsan
step_done "ThreadSanitizer"
bash tools/scripts/fuzz.sh all 15
step_done "fuzzers"
bash tools/scripts/test-aarch64.sh
step_done "aarch64"

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DOBSCURA_BUILD_TESTS=ON >/dev/null
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs"
step_done "g++ Release: every test"
