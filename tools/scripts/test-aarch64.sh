#!/usr/bin/env bash
# test-aarch64.sh: cross-builds the libraries, their core tests and the CLI (without image
# files: no OpenImageIO) for aarch64 with Debian's cross toolchain and runs them under
# qemu-aarch64-static: the core tests (NEON and scalar, each NEON kernel checked bit for bit
# against the scalar one) and the golden manifest's hashes, NEON and scalar, which must equal
# x86-64's. Installs what it needs (the arm64 architecture, crossbuild-essential-arm64,
# qemu-user-static and the arm64 -dev packages). Exit status non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/../.."
start=$(date +%s)
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
packages=(crossbuild-essential-arm64 qemu-user-static libhwy-dev:arm64 libgtest-dev:arm64 libgmock-dev:arm64 libglm-dev libmeshoptimizer-dev:arm64
          libtbb-dev:arm64 libtinygltf-dev:arm64 libssl-dev:arm64 assimp-testmodels)
missing=()
for p in "${packages[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  dpkg --print-foreign-architectures | grep -qx arm64 || "${sudo_cmd[@]}" dpkg --add-architecture arm64
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
build=build-aarch64
cmake -S . -B "$build" -DCMAKE_TOOLCHAIN_FILE=cmake/aarch64-linux-gnu.cmake -DCMAKE_BUILD_TYPE=Release \
  -DOBSCURA_CORE_ONLY=OFF -DOBSCURA_IMAGE_FILES=OFF -DOBSCURA_BUILD_VIEWER=OFF -DOBSCURA_BUILD_TESTS=ON >/dev/null
cmake --build "$build" -j"$(nproc)" >/dev/null
# The emulator runs every test executable and the CLI (CMAKE_CROSSCOMPILING_EMULATOR).
qemu-aarch64-static -L / "$build/tests/obscura_postfx_tests" --gtest_filter="*SimdEveryTarget*" --gtest_brief=1 |
  tail -1
if ! ctest --test-dir "$build" -j"$(nproc)" --no-tests=error --output-on-failure > "$build/ctest.log" 2>&1; then
  tail -60 "$build/ctest.log"
  echo "test-aarch64: failed (the whole log: $build/ctest.log)"
  exit 1
fi
grep -E "tests passed" "$build/ctest.log"
echo "test-aarch64: passed in $(( $(date +%s) - start )) s"
