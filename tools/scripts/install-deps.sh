#!/usr/bin/env bash
# Installs the Debian 12 packages Obscura needs, only those that are missing.
# Safe to run twice; needs root (or sudo) only when something is missing.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libglm-dev libtinygltf-dev nlohmann-json3-dev libopenimageio-dev openimageio-tools libtbb-dev libhwy-dev libmeshoptimizer-dev
  libgtest-dev libgmock-dev libbenchmark-dev libssl-dev clang libclang-rt-14-dev
  assimp-testmodels fonts-dejavu-core
  libsdl2-dev xvfb xauth
  pybind11-dev python3-dev python3-numpy python3-pytest python3-dask python3-distributed
)
# Embree is optional at build time (the ray-traced reference AO); installed where Debian
# ships it, so the reference and AO-quality tests run in CI instead of being skipped.
case "$(dpkg --print-architecture 2>/dev/null || echo unknown)" in
  amd64|arm64) packages+=(libembree-dev) ;;
esac

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
