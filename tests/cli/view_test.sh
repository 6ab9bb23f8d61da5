#!/usr/bin/env bash
# view_test.sh OBSCURA OUTDIR: `obscura view` under Xvfb renders 3 frames, reads
# its window back and must match `obscura render` of the same view exactly.
set -euo pipefail
obscura=$1 out=$2
command -v xvfb-run >/dev/null || { echo "view_test: xvfb-run is missing (tools/scripts/install-deps.sh installs it)" >&2; exit 1; }
mkdir -p "$out"
args=(default --detail 0.25 --width 320 --height 180)
xvfb-run -a "$obscura" view "${args[@]}" --frames 3 --screenshot "$out/view.png"
"$obscura" render "${args[@]}" -o "$out/cli.png" >/dev/null
"$obscura" diff "$out/view.png" "$out/cli.png" --fail-above 0 -o "$out/view-vs-cli.png" | tail -1
