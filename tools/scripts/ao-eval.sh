#!/usr/bin/env bash
# ao-eval.sh [-o DIR] [--half tune|held|all] [--size WxH] [--rays N] [--sheet] [--only VIEW] [-- RENDER OPTIONS]
# Renders SSAO and the ray-traced reference for every view of scenes/ao-corpus/views.txt
# and prints one line per view (fit RMSE, correlation, SSIM, bias, and the CLI's default
# radius against the view's), then the median and worst of each half. RENDER OPTIONS are
# added to every SSAO render (e.g. -- --ao-samples 32). References are cached in
# DIR/ref-WxH-rN. --sheet writes DIR/sheet.png: SSAO | reference | error per view.
# OBSCURA names the binary (default build/tools/obscura).
set -euo pipefail
cd "$(dirname "$0")/../.."
obscura=${OBSCURA:-build/tools/obscura}
out=/tmp/obscura-ao-eval half=all size=1280x720 rays=256 sheet=0 only=""
while [ $# -gt 0 ]; do
  case "$1" in
    -o) out=$2; shift 2 ;;
    --half) half=$2; shift 2 ;;
    --size) size=$2; shift 2 ;;
    --rays) rays=$2; shift 2 ;;
    --sheet) sheet=1; shift ;;
    --only) only=$2; shift 2 ;;
    --) shift; break ;;
    *) echo "ao-eval.sh: unknown option $1 (see the header of this script)" >&2; exit 2 ;;
  esac
done
extra=("$@")
width=${size%x*} height=${size#*x}
models=/usr/share/assimp/models/glTF2
refdir=$out/ref-${size}-r$rays run=$out/run
mkdir -p "$refdir" "$run"
rm -f "$run"/*.png "$run"/*.exr
lines=$out/lines.txt
: >"$lines"
sheetArgs=() tiles=0
declare -A ruleOf  # scene -> the radius of the CLI's default rule
# The reference's radius is the view's; the default rule's radius is read once per
# scene from a render without --ao-radius (the CLI prints the reference's radius it used).
while IFS='|' read -r h view scene radius camera reason; do
  h=$(echo $h) view=$(echo $view) scene=$(echo $scene) radius=$(echo $radius)
  [ -z "$h" ] || [[ "$h" == \#* ]] && continue
  [ "$half" = all ] || [ "$half" = "$h" ] || continue
  [ -z "$only" ] || [ "$only" = "$view" ] || continue
  scene=${scene//@MODELS@/$models}
  common=(render "$scene" $camera --width "$width" --height "$height" --ao-radius "$radius")
  if [ ! -s "$refdir/$view.ao.exr" ]; then
    "$obscura" "${common[@]}" --ao reference --ao-reference-rays "$rays" --view ao --aov ao,depth \
      -o "$refdir/$view.png" >"$refdir/$view.log" 2>&1 || { echo "ao-eval.sh: reference of $view failed:" >&2; cat "$refdir/$view.log" >&2; exit 1; }
  fi
  "$obscura" "${common[@]}" "${extra[@]}" --view ao --aov ao,depth -o "$run/$view.png" >"$run/$view.log" 2>&1 ||
    { echo "ao-eval.sh: SSAO render of $view failed:" >&2; cat "$run/$view.log" >&2; exit 1; }
  m=$("$obscura" diff --ao "$run/$view.ao.exr" "$refdir/$view.ao.exr" --mask "$refdir/$view.depth.exr" | grep '^AODIFF')
  # A cached reference must cover the pixels this build covers: one made before a change
  # to the camera or the loader (clip planes, say) would measure another image. Within 1%:
  # levels of detail (--lod, --preset low) move silhouettes by a few pixels.
  covered=$("$obscura" diff --ao "$run/$view.ao.exr" "$refdir/$view.ao.exr" --mask "$run/$view.depth.exr" | sed -n 's/^AODIFF pixels=\([0-9]*\).*/\1/p')
  refCovered=$(echo "$m" | sed -n 's/^AODIFF pixels=\([0-9]*\).*/\1/p')
  if [ $(( (covered - refCovered) * 100 )) -gt "$refCovered" ] || [ $(( (refCovered - covered) * 100 )) -gt "$refCovered" ]; then
    echo "ao-eval.sh: the cached reference of $view covers other pixels than this build's render ($covered here);" \
      "delete $refdir/$view.* to render it again" >&2
    exit 1
  fi
  if [ -z "${ruleOf[$scene]:-}" ]; then
    ruleOf[$scene]=$("$obscura" render "$scene" --width 16 --height 9 --ao reference --ao-reference-rays 1 -o "$run/rule.png" 2>/dev/null |
                     sed -n 's/.*radius \([^,]*\),.*/\1/p')
    rm -f "$run/rule.png"
  fi
  rule=${ruleOf[$scene]}
  echo "EVAL half=$h view=$view radius=$radius rule_radius=$rule ${m#AODIFF }" | tee -a "$lines"
  if [ "$sheet" = 1 ]; then
    "$obscura" diff "$run/$view.png" "$refdir/$view.png" -o "$run/$view.heat.png" >/dev/null
    # Three channels each: a tile with alpha beside one without gets alpha 0 in the mosaic.
    for img in "$run/$view.png" "$refdir/$view.png" "$run/$view.heat.png"; do sheetArgs+=("$img" --ch R,G,B --resize 320x180); tiles=$((tiles + 1)); done
  fi
done <scenes/ao-corpus/views.txt

# Median and worst per half (fit RMSE: median and max; correlation: min).
for h in tune held; do
  { grep "half=$h " "$lines" || true; } | sed 's/.*pearson=\([^ ]*\).*fit_rmse=\([^ ]*\).*/\2 \1/' | sort -n |
    awk -v h=$h 'NF==2 { f[NR]=$1; if (NR==1 || $2<minp) minp=$2; maxf=$1; n=NR }
      END { if (n) { med = n%2 ? f[(n+1)/2] : (f[n/2]+f[n/2+1])/2;
            printf "SUMMARY half=%s views=%d median_fit_rmse=%.5f worst_fit_rmse=%.5f worst_pearson=%.5f\n", h, n, med, maxf, minp } }'
done | tee -a "$lines"

if [ "$sheet" = 1 ] && [ "$tiles" -gt 0 ]; then
  # Tiles of 320x180, two views (SSAO | reference | error, twice) per row.
  while [ $(( tiles % 6 )) -ne 0 ]; do sheetArgs+=(--pattern black 320x180 3); tiles=$((tiles + 1)); done
  oiiotool "${sheetArgs[@]}" --mosaic 6x$(( tiles / 6 )) -o "$out/sheet.png"
  echo "wrote $out/sheet.png"
fi
