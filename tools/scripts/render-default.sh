#!/usr/bin/env bash
# Main job: install what is missing, build (Release), render the built-in
# default scene to out/default.png and print where it went and the stage timings.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash tools/scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target obscura
mkdir -p out
./build/tools/obscura render default -o out/default.png "$@"
