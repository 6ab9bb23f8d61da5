#!/usr/bin/env bash
# Code-shape figures for review: the longest functions (ctags line spans) and
# the comment lines that carry timing figures.
#   tools/scripts/code-stats.sh [N]   # N longest functions (default 10)
set -euo pipefail
cd "$(dirname "$0")/../.."
n=${1:-10}
files=$(git ls-files '*.cpp' '*.h' '*-inl.h' | grep -v '^tests/')
echo "== $n longest functions (lines) =="
ctags --fields=+ne --c++-kinds=f --language-force=C++ -o - $files 2>/dev/null |
  awk -F'\t' '{ s=""; e=""; for (i=4;i<=NF;i++) { if ($i ~ /^line:/) s=substr($i,6); if ($i ~ /^end:/) e=substr($i,5) }
               if (s != "" && e != "") printf "%5d  %s  %s:%s\n", e-s+1, $1, $2, s }' |
  sort -rn | head -n "$n"
echo "== comment lines with timing figures =="
git ls-files '*.cpp' '*.h' '*.inc' 'CMakeLists.txt' '*/CMakeLists.txt' '*.cmake' |
  xargs grep -nE '(//|^\s*#|^\s*\*).*([0-9.]+ ?(ms|us|µs|ns)\b|[0-9.]+ ?%|[0-9.]+x (faster|slower)|measured|alternat)' |
  grep -vE '^[^:]+:[0-9]+:\s*#\s*(include|if|define|pragma|endif|else)' | tee /tmp/timing-comments.txt | wc -l
