#!/usr/bin/env bash
# out_of_memory_test.sh OBSCURA OUTDIR: a frame larger than the address space
# allowed (ulimit -v) ends with exit status 3 and a message, not an abort, and
# leaves no image behind.
set -uo pipefail
obscura=$1 out=$2
mkdir -p "$out" && rm -f "$out/big.png"
msg=$( (ulimit -v 1200000; "$obscura" render default --detail 0.25 --width 8192 --height 8192 -o "$out/big.png") 2>&1 >/dev/null)
rc=$?
echo "$msg"
[ "$rc" -eq 3 ] || { echo "out_of_memory_test: exit status $rc, expected 3" >&2; exit 1; }
grep -q "out of memory" <<<"$msg" || { echo "out_of_memory_test: no out-of-memory message" >&2; exit 1; }
[ ! -e "$out/big.png" ] || { echo "out_of_memory_test: an image was written" >&2; exit 1; }
