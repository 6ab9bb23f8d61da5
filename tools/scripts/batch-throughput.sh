#!/usr/bin/env bash
# Views per second for many small renders, three ways: `obscura batch` in one
# process, one `obscura render` process per view, and obscura.dask over a
# LocalCluster of two worker processes. Each view: colour PNG + depth EXR +
# instance ids (EXR) + camera JSON, an orbit around the scene.
#   bash tools/scripts/batch-throughput.sh [OBSCURA] [SCENE] [VIEWS] [PER_PROCESS_VIEWS]
# (defaults: build/tools/obscura, assimp's 2CylinderEngine.glb, 1000 views, 50 of them one
# process each). Needs the Python package built (build/tools/python/package).
set -euo pipefail
obscura="$(realpath "${1:-build/tools/obscura}")"
scene="${2:-/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb}"
views="${3:-1000}"
perProcess="${4:-50}"
package="$(dirname "$obscura")/python/package"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# An orbit at the framing distance of the scene's bounds.
read -r cx cy cz radius < <("$obscura" info "$scene" | awk '/^bounds:/ { split($3, c, ","); print c[1], c[2], c[3], $5 }')
/usr/bin/python3 - "$work/views.jsonl" "$views" "$cx" "$cy" "$cz" "$radius" <<'PY'
import json, math, sys
path, n, cx, cy, cz, r = sys.argv[1], int(sys.argv[2]), *map(float, sys.argv[3:])
d = r / math.sin(math.radians(25))
with open(path, "w") as f:
    for i in range(n):
        a = 2 * math.pi * i / n
        eye = [cx + d * math.cos(a), cy + 0.4 * d, cz + d * math.sin(a)]
        f.write(json.dumps({"name": "v%05d" % i, "width": 640, "height": 480, "aov": ["depth", "instance"],
                            "camera": {"eye": eye, "target": [cx, cy, cz], "fov": 50, "near": 0.02 * d, "far": 2.2 * d}}) + "\n")
PY

seconds() { /usr/bin/python3 -c 'import time; print(time.time())'; }
rate() { /usr/bin/python3 -c "print('%.1f' % ($1 / ($3 - $2)))"; }

t0=$(seconds)
"$obscura" batch "$work/views.jsonl" "$scene" -o "$work/batch" --threads 2 > /dev/null 2>&1
t1=$(seconds)
batchRate=$(rate "$views" "$t0" "$t1")
split=$(/usr/bin/python3 - "$work/batch/results.jsonl" <<'PY'
import json, sys
r = [json.loads(l) for l in open(sys.argv[1])]
ok = [x for x in r if x["status"] == "ok"]
m = lambda k: sorted(x[k] for x in ok)[len(ok) // 2]
print("median per view: frame %.2f ms, render + encode copies %.2f ms, write %.2f ms (%d ok of %d)"
      % (m("frame_ms"), m("render_ms"), m("write_ms"), len(ok), len(r)))
PY
)

head -n "$perProcess" "$work/views.jsonl" > "$work/few.jsonl"
mkdir -p "$work/single"
t0=$(seconds)
/usr/bin/python3 - "$obscura" "$scene" "$work/few.jsonl" "$work/single" <<'PY'
import json, subprocess, sys
cli, scene, path, out = sys.argv[1:]
for line in open(path):
    v = json.loads(line)
    c = v["camera"]
    subprocess.run([cli, "render", scene, "-o", "%s/%s.png" % (out, v["name"]), "--width", "640", "--height", "480",
                    "--eye", ",".join(map(str, c["eye"])), "--target", ",".join(map(str, c["target"])), "--fov", "50",
                    "--near", str(c["near"]), "--far", str(c["far"]), "--threads", "2", "--aov", "depth,instance",
                    "--camera-json", "%s/%s.camera.json" % (out, v["name"])], check=True, stdout=subprocess.DEVNULL)
PY
t1=$(seconds)
singleRate=$(rate "$perProcess" "$t0" "$t1")

t0=$(seconds)
# A file, not stdin: the cluster's worker processes start by importing the main module.
cat > "$work/dask_run.py" <<'PY'
import sys
import distributed
import obscura.dask

if __name__ == "__main__":
    cli, scene, manifest, out = sys.argv[1:]
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        client.wait_for_workers(2)
        results = obscura.dask.render_manifest(client, manifest, out, scene=scene, options=("--threads", "1"), cli=cli)
    assert all(r["status"] == "ok" for r in results), [r for r in results if r["status"] != "ok"][:3]
PY
PYTHONPATH="$package" /usr/bin/python3 "$work/dask_run.py" "$obscura" "$scene" "$work/views.jsonl" "$work/dask"
t1=$(seconds)
daskRate=$(rate "$views" "$t0" "$t1")

echo "| $views views of $(basename "$scene") at 640x480 (PNG + depth EXR + instance EXR + camera JSON) | views/s |"
echo "|---|---|"
echo "| obscura batch, one process, 2 threads | $batchRate |"
echo "| obscura render, one process per view ($perProcess views), 2 threads | $singleRate |"
echo "| obscura.dask, LocalCluster of 2 worker processes x 1 thread (cluster start included) | $daskRate |"
echo "batch $split"
du -sh "$work/batch" | awk '{ print "batch output: " $1 }'
