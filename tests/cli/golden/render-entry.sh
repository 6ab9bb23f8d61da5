#!/usr/bin/env bash
# render-entry.sh OBSCURA OUTDIR NAME ARGS... : renders one golden entry and prints
# its hash lines (image and every AOV), sorted, one per line.
set -euo pipefail
obscura=$1 out=$2 name=$3
shift 3
args=()
for a in "$@"; do args+=("${a//@MODELS@//usr/share/assimp/models/glTF2}"); done
"$obscura" render "${args[@]}" -o "$out/$name.png" --aov depth,normal,albedo,ao,ao-raw,ao-half --hash 2>/dev/null |
  grep '^hash ' | sort
