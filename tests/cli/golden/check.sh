#!/usr/bin/env bash
# check.sh OBSCURA OUTDIR [EXTRA RENDER ARGS...]: renders every golden entry and compares
# its pixel hashes with tests/cli/golden/manifest.txt. On a mismatch it keeps the new image,
# writes a heat map against the reference PNG when there is one, and says where they are.
# With --hash-only among the extra arguments nothing is written: only the hashes are compared
# (a build without image files, the aarch64 cross-build under qemu).
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
obscura=$1 out=$2
shift 2
extra=("$@")
mkdir -p "$out"
failed=0 checked=0
while IFS='|' read -r name args; do
  name=$(echo "$name" | sed 's/^ *//;s/ *$//')
  [ -z "$name" ] || [ "${name:0:1}" = "#" ] && continue
  # shellcheck disable=SC2086
  got=$(bash "$here/render-entry.sh" "$obscura" "$out" "$name" $args "${extra[@]}")
  want=$(awk -v n="$name" -F'|' '$1 ~ "^"n" *$" {print $2}' "$here/manifest.txt" | tr ';' '\n' | sed 's/^ *//;s/ *$//' | sed '/^$/d' | sort)
  checked=$((checked + 1))
  if [ "$got" != "$want" ]; then
    failed=$((failed + 1))
    if [ -f "$out/$name.png" ]; then echo "golden MISMATCH: $name (new image: $out/$name.png)"; else echo "golden MISMATCH: $name"; fi
    diff <(echo "$want") <(echo "$got") | sed 's/^/    /'
    if [ -f "$here/ref/$name.png" ] && [ -f "$out/$name.png" ]; then
      # shellcheck disable=SC2086
      ${OBSCURA_EMULATOR:-} "$obscura" diff "$here/ref/$name.png" "$out/$name.png" -o "$out/$name.heatmap.png" | tail -1
      echo "    heat map: $out/$name.heatmap.png"
    fi
  fi
done < "$here/entries.txt"
echo "golden: $checked checked, $failed mismatched"
[ "$checked" -gt 0 ] && [ "$failed" -eq 0 ]
