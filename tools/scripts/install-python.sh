#!/usr/bin/env bash
# Builds the Python package `obscura` for Debian's python3 and installs it into its
# site-packages (/usr/local/lib/python3*/dist-packages), with the packages it needs.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash tools/scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DOBSCURA_BUILD_PYTHON=ON >/dev/null
cmake --build build -j"$(nproc)" --target _obscura _obscura_io
cmake --install build --component python
/usr/bin/python3 -c "import obscura; print('installed obscura for', __import__('sys').executable)"
