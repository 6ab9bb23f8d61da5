#!/usr/bin/env bash
# plot-sweep.sh SWEEP.txt OUT.png: error (affine-fit RMSE) against cost (post-fx ms at 1080p)
# for each setting of the sweep (tools/scripts/ao-sweep.sh), one colour per scene, drawn
# with oiiotool (OpenImageIO) so nothing beyond the project's dependencies is needed.
set -euo pipefail
in=$1 out=$2
font=/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf
W=1100 H=700 L=90 R=40 T=50 B=80
read -r xmax ymin ymax < <(awk -F'|' '{split($3,a," "); for(i in a){split(a[i],kv,"="); if(kv[1]=="fit_rmse") f=kv[2]}
  split($4,c,"="); ms=c[2]; if(ms>xm) xm=ms; if(ymn==""||f<ymn) ymn=f; if(f>ymx) ymx=f} END {print xm*1.08, ymn*0.9, ymx*1.05}' "$in")
args=(--create ${W}x${H} 3 --fill:color=1,1,1 ${W}x${H})
args+=(--line:color=0,0,0 $L,$((H-B)),$((W-R)),$((H-B)) --line:color=0,0,0 $L,$T,$L,$((H-B)))
args+=(--text:x=$((W/2-150)):y=$((H-25)):size=18:font=$font:color=0,0,0 "post-fx ms, 1920x1080, 2 threads")
args+=(--text:x=10:y=30:size=18:font=$font:color=0,0,0 "fit RMSE vs reference (lower is better)")
for i in 0 1 2 3 4; do
  v=$(awk -v a="$ymin" -v b="$ymax" -v i=$i 'BEGIN{printf "%.3f", a+(b-a)*i/4}')
  y=$(awk -v a="$ymin" -v b="$ymax" -v v="$v" -v T=$T -v H=$H -v B=$B 'BEGIN{printf "%d", (H-B)-(v-a)/(b-a)*(H-B-T)}')
  args+=(--text:x=20:y=$((y+5)):size=14:font=$font:color=0,0,0 "$v" --line:color=0.85,0.85,0.85 $L,$y,$((W-R)),$y)
  x=$(awk -v m="$xmax" -v i=$i -v L=$L -v W=$W -v R=$R 'BEGIN{printf "%d", L+(W-L-R)*i/4}')
  ms=$(awk -v m="$xmax" -v i=$i 'BEGIN{printf "%.0f", m*i/4}')
  args+=(--text:x=$((x-8)):y=$((H-B+25)):size=14:font=$font:color=0,0,0 "$ms")
done
while IFS='|' read -r scene name metrics cost; do
  scene=$(echo "$scene" | xargs); name=$(echo "$name" | xargs)
  f=$(echo "$metrics" | tr ' ' '\n' | awk -F= '$1=="fit_rmse"{print $2}')
  ms=$(echo "$cost" | awk -F= '{print $2}')
  x=$(awk -v v="$ms" -v m="$xmax" -v L=$L -v W=$W -v R=$R 'BEGIN{printf "%d", L+v/m*(W-L-R)}')
  y=$(awk -v v="$f" -v a="$ymin" -v b="$ymax" -v T=$T -v H=$H -v B=$B 'BEGIN{printf "%d", (H-B)-(v-a)/(b-a)*(H-B-T)}')
  color=0.1,0.55,0.2  # assimp-testmodels files
  [ "$scene" = "default" ] && color=0.8,0.2,0.1
  [ "$scene" = "sphere-plane" ] && color=0.1,0.3,0.8
  args+=(--box:color=$color:fill=1 $((x-4)),$((y-4)),$((x+4)),$((y+4)))
  args+=(--text:x=$((x+7)):y=$((y+4)):size=11:font=$font:color=$color "$name")
done < "$in"
args+=(--text:x=$((W-260)):y=80:size=16:font=$font:color=0.8,0.2,0.1 "default (room)")
args+=(--text:x=$((W-260)):y=104:size=16:font=$font:color=0.1,0.3,0.8 "sphere-plane")
args+=(--text:x=$((W-260)):y=128:size=16:font=$font:color=0.1,0.55,0.2 "glTF files (assimp)")
oiiotool "${args[@]}" -o "$out"
echo "wrote $out"
