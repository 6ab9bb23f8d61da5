#!/bin/bash
# ao-sweep.sh [OUTDIR]: SSAO settings x scenes against the ray-traced reference; prints
# "scene | setting | AODIFF metrics | post-fx ms at 1080p" lines (docs/ao-sweep.md).
cd "$(dirname "$0")/../.."
O=${1:-/tmp/obscura-ao-sweep}; mkdir -p "$O"
W=1280; H=720  # the CLI default size: the resolution the goal is judged at
SCENES=(default sphere-plane /usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb)
label() { basename "$1" .glb; }
for scene in "${SCENES[@]}"; do
  [ -e "$scene" ] || [[ "$scene" != /* ]] || continue
  ./build/tools/obscura render $scene --width $W --height $H --ao reference --ao-reference-rays 256 -o $O/$(label $scene).ref.png --aov ao,depth >/dev/null 2>&1
done
run() { # name args...
  local name=$1; shift
  for scene in "${SCENES[@]}"; do
    [ -e "$scene" ] || [[ "$scene" != /* ]] || continue
    local l; l=$(label $scene)
    ./build/tools/obscura render $scene --width $W --height $H -o $O/$l.$name.png --aov ao "$@" >/dev/null 2>&1
    ms=$(./build/tools/obscura bench $scene --width 1920 --height 1080 --frames 5 --warmup 1 "$@" 2>/dev/null | awk '$1=="postfx" {print $3}')
    m=$(./build/tools/obscura diff --ao $O/$l.$name.ao.exr $O/$l.ref.ao.exr --mask $O/$l.ref.depth.exr | tail -1)
    echo "$l | $name | $m | postfx1080_ms=$ms"
  done
}
run default
run samples8 --ao-samples 8
run samples32 --ao-samples 32
run stride1 --blur-stride 1
run stride3 --blur-stride 3
run jitter --blur-jitter
run importance --blur-importance
run full --ao-res full
run quarter --ao-res quarter
run discard --blur-mode discard
run intensity1.5 --ao-intensity 1.5
run intensity2 --ao-intensity 2
run bias0 --ao-bias 0
run bias0.1 --ao-bias 0.1
run power1.5 --ao-power 1.5
run noflip --no-ao-flip
run ign --ao-noise ign
run i2-s32-full --ao-intensity 2 --ao-samples 32 --ao-res full
run i2-s16 --ao-intensity 2 --ao-samples 16
