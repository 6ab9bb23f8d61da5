"""obscura.dask against the batch command: a LocalCluster of two worker processes renders a
manifest into the same files, bit for bit, and reports every view."""
import filecmp
import json
import os
import subprocess

import distributed  # python3-distributed, from tools/scripts/install-deps.sh: missing, this fails

import obscura.dask

CLI = os.environ.get("OBSCURA_CLI", "obscura")


def views():
    out = []
    for i in range(6):
        out.append({"name": "view%02d" % i, "width": 96, "height": 64, "aov": ["depth", "instance"],
                    "camera": {"eye": [4 - i, 2, 6], "target": [0, 0.5, 0], "fov": 50, "near": 0.1, "far": 60}})
    out.append({"name": "broken", "camera": {"eye": [0, 0, 0]}})  # no target: this view fails, the others do not
    return out


def test_a_two_worker_cluster_renders_what_the_batch_command_renders(tmp_path):
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        results = obscura.dask.render_manifest(client, views(), str(tmp_path / "dask"), scene="default",
                                               options=("--detail", "0.25", "--threads", "1"), cli=CLI)
    assert [r["name"] for r in results] == ["view%02d" % i for i in range(6)] + ["broken"]
    assert [r["status"] for r in results] == ["ok"] * 6 + ["error"]
    assert "target" in results[-1]["message"]
    lines = (tmp_path / "dask" / "results.jsonl").read_text().splitlines()
    assert [json.loads(l)["name"] for l in lines] == [r["name"] for r in results]
    # One process, no shards: the same files.
    manifest = tmp_path / "views.jsonl"
    manifest.write_text("".join(json.dumps(v) + "\n" for v in views()))
    done = subprocess.run([CLI, "batch", str(manifest), "default", "--detail", "0.25", "-o", str(tmp_path / "one")],
                          capture_output=True, text=True)
    assert done.returncode == 3, done.stderr  # the broken view
    for i in range(6):
        for suffix in (".png", ".depth.exr", ".instance.exr", ".ids.json", ".camera.json"):
            name = "view%02d%s" % (i, suffix)
            assert filecmp.cmp(tmp_path / "dask" / name, tmp_path / "one" / name, shallow=False), name
