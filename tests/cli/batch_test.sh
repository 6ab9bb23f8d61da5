#!/usr/bin/env bash
# obscura batch: a manifest's views rendered in one process match `obscura render` of the
# same view pixel for pixel; a bad line fails alone (exit status 3, the others written);
# --shard and --skip-existing pick the views.
set -euo pipefail
obscura=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
cd "$work"
cat > views.jsonl <<'JSON'
{"width": 160, "height": 90, "name": "room", "camera": {"eye": [4, 2, 6], "target": [0, 0.5, 0], "fov": 45}, "aov": ["depth"]}
{"scene": "sphere-plane", "width": 120, "height": 80, "name": "pose", "camera": {"pose": [1,0,0,0, 0,1,0,1, 0,0,1,5, 0,0,0,1], "fov": 40}}
{"scene": "no-such-scene", "name": "bad"}
{"width": 160, "height": 90, "name": "room-default"}
JSON
status=0
"$obscura" batch views.jsonl default --detail 0.25 -o out --threads 2 > progress.txt || status=$?
[ "$status" -eq 3 ] || { echo "batch: expected exit status 3 (one bad view), got $status"; exit 1; }
[ "$(grep -c '"progress"' progress.txt)" -eq 4 ] || { echo "batch: expected 4 JSON progress lines"; cat progress.txt; exit 1; }
for f in room.png room.depth.exr room.camera.json pose.png room-default.png results.jsonl; do [ -s "out/$f" ] || { echo "batch: out/$f missing"; exit 1; }; done
[ ! -e out/bad.png ] || { echo "batch: the failed view left an image"; exit 1; }
grep -q '"name":"bad".*"status":"error"\|"status":"error".*"name":"bad"' out/results.jsonl || { echo "batch: bad view not reported"; cat out/results.jsonl; exit 1; }
[ "$(grep -c '"status":"ok"' out/results.jsonl)" -eq 3 ] || { echo "batch: expected 3 ok views"; cat out/results.jsonl; exit 1; }
# The camera file: K from the 45 degree field of view of a 90-pixel-high image.
python3 - out/room.camera.json <<'PY'
import json, math, sys
c = json.load(open(sys.argv[1]))
fy = 45 / math.tan(math.radians(45) / 2)
assert abs(c["K"][1][1] - fy) < 1e-3 * fy and c["K"][0][2] == 80 and c["width"] == 160, c
assert c["world_to_camera_opengl"][3] == [0, 0, 0, 1]
PY
# The same views through `render`: identical pixels.
"$obscura" render default --detail 0.25 --width 160 --height 90 --eye 4,2,6 --target 0,0.5,0 --fov 45 --near 0.1 --far 100 -o room.png \
  --camera-json room.camera.json > /dev/null
cmp room.camera.json out/room.camera.json || { echo "batch: camera.json differs from render --camera-json"; exit 1; }
"$obscura" render sphere-plane --detail 0.25 --width 120 --height 80 --eye 0,1,5 --target 0,1,4 --up 0,1,0 --fov 40 --near 0.1 --far 100 -o pose.png > /dev/null
"$obscura" diff out/room.png room.png --fail-above 0 > /dev/null || { echo "batch: room differs from render"; exit 1; }
"$obscura" diff out/pose.png pose.png --fail-above 0 > /dev/null || { echo "batch: pose differs from render"; exit 1; }
# Shards: 1/2 takes the second and fourth views; --skip-existing then renders nothing new.
"$obscura" batch views.jsonl default --detail 0.25 -o shard --shard 1/2 > /dev/null
[ -s shard/pose.png ] && [ -s shard/room-default.png ] && [ ! -e shard/room.png ] || { echo "batch: --shard 1/2 picked the wrong views"; ls shard; exit 1; }
"$obscura" batch views.jsonl default --detail 0.25 -o shard --shard 1/2 --skip-existing > /dev/null
[ "$(grep -c '"status":"skipped"' shard/results.jsonl)" -eq 2 ] || { echo "batch: --skip-existing did not skip"; cat shard/results.jsonl; exit 1; }
# --shard auto: a Slurm array task, then a Kubernetes Indexed Job (which needs --shard-count).
SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=2 "$obscura" batch views.jsonl default --detail 0.25 -o slurm --shard auto > /dev/null
JOB_COMPLETION_INDEX=1 "$obscura" batch views.jsonl default --detail 0.25 -o k8s --shard auto --shard-count 2 --results k8s/r.jsonl > /dev/null
for d in slurm k8s; do
  [ -s $d/pose.png ] && [ -s $d/room-default.png ] && [ ! -e $d/room.png ] || { echo "batch: --shard auto ($d) picked the wrong views"; ls $d; exit 1; }
done
[ -s k8s/r.jsonl ] && [ ! -e k8s/results.jsonl ] || { echo "batch: --results was not where the results went"; ls k8s; exit 1; }
if JOB_COMPLETION_INDEX=1 "$obscura" batch views.jsonl default -o k8s --shard auto > /dev/null 2> err.txt; then
  echo "batch: --shard auto with JOB_COMPLETION_INDEX but no --shard-count succeeded"; exit 1
fi
grep -q "shard-count" err.txt || { echo "batch: the error does not name --shard-count"; cat err.txt; exit 1; }
echo "batch: ok"
