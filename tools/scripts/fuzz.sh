#!/usr/bin/env bash
# Coverage-guided fuzzing with libFuzzer (clang, AddressSanitizer + UBSan).
#   tools/scripts/fuzz.sh list            the targets
#   tools/scripts/fuzz.sh TARGET SECONDS  one target
#   tools/scripts/fuzz.sh all SECONDS     each target for SECONDS
# Exits non-zero on any finding: a crash, a sanitizer report, or an input that
# takes over a second (-timeout=1); the input is left in build-fuzz/findings/.
# Seeds: the glTF files of assimp-testmodels and the tests' hostile files;
# tools/fuzz/gltf.dict holds glTF's keys.
set -euo pipefail
cd "$(dirname "$0")/../.."
targets=(gltf_loader texture_decode load_and_render cli_options)
if [ "${1:-}" = list ]; then printf '%s\n' "${targets[@]}"; exit 0; fi
target=${1:?usage: fuzz.sh list | TARGET SECONDS | all SECONDS}
seconds=${2:?usage: fuzz.sh TARGET SECONDS}
bash tools/scripts/install-deps.sh
build=build-fuzz
CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DOBSCURA_FUZZ=ON -DOBSCURA_BUILD_TOOLS=OFF \
  -DOBSCURA_BUILD_TESTS=OFF -DOBSCURA_BUILD_VIEWER=OFF >/dev/null
run=("${targets[@]}")
[ "$target" = all ] || run=("$target")
for t in "${run[@]}"; do
  cmake --build "$build" -j"$(nproc)" --target "fuzz_$t" >/dev/null
done
seeds=$build/seeds
if [ ! -d "$seeds/gltf" ]; then
  mkdir -p "$seeds/gltf" "$seeds/image" "$seeds/cli"
  find /usr/share/assimp/models/glTF2 \( -name '*.gltf' -o -name '*.glb' \) -size -256k -exec cp --backup=numbered -t "$seeds/gltf" {} +
  cp --backup=numbered -t "$seeds/gltf" tests/engine/fuzz-regressions/*
  find /usr/share/assimp/models/glTF2 \( -name '*.png' -o -name '*.jpg' \) -size -64k -exec cp --backup=numbered -t "$seeds/image" {} +
  printf 'default\n--width\n64\n--ao-radius\n0\n' > "$seeds/cli/a"
  printf 'model.glb\n--eye\n1,2,3\n--aov\ndepth,normal\n--preset\nlow\n' > "$seeds/cli/b"
fi
status=0
for t in "${run[@]}"; do
  case "$t" in texture_decode) seed=$seeds/image ;; cli_options) seed=$seeds/cli ;; *) seed=$seeds/gltf ;; esac
  corpus=$build/corpus/$t findings=$build/findings/$t
  mkdir -p "$corpus" "$findings"
  echo "fuzz: $t for ${seconds}s"
  if ! "$build/tools/fuzz/fuzz_$t" "$corpus" "$seed" -dict=tools/fuzz/gltf.dict -max_total_time="$seconds" -timeout=1 \
       -rss_limit_mb=2048 -artifact_prefix="$findings/" -print_final_stats=1 2>"$build/fuzz-$t.log"; then
    echo "fuzz: $t found something; see $build/fuzz-$t.log and $findings/" >&2
    tail -40 "$build/fuzz-$t.log" >&2
    status=1
  fi
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$build/fuzz-$t.log" | sed "s/^/fuzz: $t /" || true
done
exit $status
