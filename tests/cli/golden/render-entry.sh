#!/usr/bin/env bash
# render-entry.sh OBSCURA OUTDIR NAME ARGS... : renders one golden entry and prints
# its hash lines (image and every AOV), sorted, one per line. OBSCURA_EMULATOR, when set,
# is the command that runs OBSCURA (qemu-aarch64-static -L ... for a cross-built CLI).
set -euo pipefail
obscura=$1 out=$2 name=$3
shift 3
args=()
for a in "$@"; do args+=("${a//@MODELS@//usr/share/assimp/models/glTF2}"); done
# shellcheck disable=SC2086
${OBSCURA_EMULATOR:-} "$obscura" render "${args[@]}" -o "$out/$name.png" --aov depth,normal,albedo,ao,ao-raw,ao-half --hash 2>/dev/null |
  grep '^hash ' | sort
