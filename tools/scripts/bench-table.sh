#!/usr/bin/env bash
# Prints the bench tables the rasterizer and post-fx notes quote (markdown),
# from `obscura bench`'s BENCH lines: median (min..max) ms per stage.
#   bash tools/scripts/bench-table.sh [OBSCURA] [FRAMES]
# OBSCURA defaults to build/tools/obscura (a Release build); FRAMES to 15.
# Each configuration runs once; this VM's speed drifts by +-15% over minutes,
# so compare builds by alternating runs, not by two tables taken apart.
set -euo pipefail
cd "$(dirname "$0")/../.."
bin="${1:-build/tools/obscura}"
frames="${2:-15}"
[ -x "$bin" ] || { echo "bench-table: $bin is not an executable (build Release first)" >&2; exit 2; }

# run LABEL STAGES ARGS...: one table row, a "median (min..max)" cell per stage.
run() {
    local label="$1" stages="$2"
    shift 2
    local out
    out="$("$bin" bench "$@" --frames "$frames" --warmup 2 | grep '^BENCH ')"
    local row="| $label |"
    for s in $stages; do
        row+=" $(awk -v s="stage=$s" '$3 == s {
            for (i = 4; i <= NF; ++i) { split($i, kv, "="); v[kv[1]] = kv[2] }
            printf "%.2f (%.2f..%.2f)", v["median_ms"], v["min_ms"], v["max_ms"] }' <<<"$out") |"
    done
    echo "$row"
}

header() {
    local row="| configuration |" sep="|---|"
    for s in $1; do row+=" $s |"; sep+="---|"; done
    echo "$row"
    echo "$sep"
}

raster="vertex setup raster gbuffer"
echo "### G-buffer (rasterizer), ms: median (min..max) over $frames frames"
header "$raster"
for scene in default tiny-triangles; do
    for size in "1280 720" "1920 1080"; do
        set -- $size
        for t in 1 2; do run "$scene ${1}x$2 ${t}T" "$raster" "$scene" --width "$1" --height "$2" --threads "$t" --no-ao; done
    done
done
for t in 1 2; do run "fill 1920x1080 ${t}T" "$raster" fill --width 1920 --height 1080 --threads "$t" --no-ao; done

post="downsample ao blur upsample postfx composite frame"
echo
echo "### Post-fx, default scene, ms: median (min..max); half-res AO 16 samples, 9-tap stride-2 bilateral unless noted"
header "$post"
for size in "1280 720" "1920 1080"; do
    set -- $size
    for t in 1 2; do run "${1}x$2 ${t}T" "$post" default --width "$1" --height "$2" --threads "$t"; done
done
for n in 8 32; do run "1920x1080 2T, $n samples" "$post" default --width 1920 --height 1080 --threads 2 --ao-samples "$n"; done
for s in 1 3; do run "1920x1080 2T, stride $s" "$post" default --width 1920 --height 1080 --threads 2 --blur-stride "$s"; done
for t in 1 2; do run "1920x1080 ${t}T, --simd scalar" "$post" default --width 1920 --height 1080 --threads "$t" --simd scalar; done
