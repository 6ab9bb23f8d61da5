#!/usr/bin/env bash
# Compares two builds in one sitting: runs `obscura bench` for each configuration
# with binaries A and B alternating, ROUNDS times, and prints per stage the lower
# of the medians each binary got (a markdown table per configuration).
#   bash tools/scripts/ab-bench.sh OBSCURA_A OBSCURA_B [ROUNDS] [FRAMES]
# This VM's speed drifts by 15-40% within minutes: two tables taken apart compare
# the minutes, not the builds. Alternating and keeping the lower median cancels
# most of it; still read differences under ~5% as noise.
set -euo pipefail
a="${1:?usage: ab-bench.sh OBSCURA_A OBSCURA_B [ROUNDS] [FRAMES]}"
b="${2:?usage: ab-bench.sh OBSCURA_A OBSCURA_B [ROUNDS] [FRAMES]}"
rounds="${3:-3}"
frames="${4:-15}"
for bin in "$a" "$b"; do [ -x "$bin" ] || { echo "ab-bench: $bin is not an executable" >&2; exit 2; }; done

configs=(
    "default --width 1920 --height 1080 --threads 2"
    "default --width 1280 --height 720 --threads 2"
    "default --width 1920 --height 1080 --threads 1"
    "tiny-triangles --width 1280 --height 720 --threads 2 --no-ao"
    "fill --width 1920 --height 1080 --threads 2 --no-ao"
)
declare -A best
stages=()
for ((round = 0; round < rounds; ++round)); do
    for ci in "${!configs[@]}"; do
        for which in a b; do
            bin="$a"
            [ "$which" = b ] && bin="$b"
            # shellcheck disable=SC2086
            while read -r stage median; do
                key="$ci|$which|$stage"
                if [ -z "${best[$key]:-}" ] || awk -v x="$median" -v y="${best[$key]}" 'BEGIN { exit !(x < y) }'; then
                    best[$key]=$median
                fi
                [[ " ${stages[*]} " == *" $stage "* ]] || stages+=("$stage")
            done < <("$bin" bench ${configs[$ci]} --frames "$frames" --warmup 2 |
                awk '/^BENCH / { for (i = 2; i <= NF; ++i) { split($i, kv, "="); v[kv[1]] = kv[2] } print v["stage"], v["median_ms"] }')
        done
    done
done
for ci in "${!configs[@]}"; do
    echo
    echo "### ${configs[$ci]} (ms, lower of $rounds medians: A -> B)"
    echo "| stage | A | B | B/A |"
    echo "|---|---|---|---|"
    for stage in "${stages[@]}"; do
        x="${best["$ci|a|$stage"]:-}" y="${best["$ci|b|$stage"]:-}"
        if [ -z "$x" ] || [ -z "$y" ]; then continue; fi
        awk -v s="$stage" -v x="$x" -v y="$y" 'BEGIN { if (x + 0 < 0.01) exit; printf "| %s | %.3f | %.3f | %.3f |\n", s, x, y, y / x }'
    done
done
