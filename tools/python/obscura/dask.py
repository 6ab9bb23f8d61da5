"""Batch rendering over a Dask cluster.

    from dask.distributed import Client
    import obscura.dask
    results = obscura.dask.render_manifest(Client("scheduler:8786"), "views.jsonl", "/shared/out")

The manifest is split into one shard per worker; each worker runs that shard
with `obscura batch --shard I/N`, so it loads each scene once and keeps one
renderer, and writes the same files as the batch command would. The workers
need the `obscura` command (on PATH, or `cli=`) and `out_dir` on a filesystem
they share with the caller.
"""
import json
import os
import shutil
import subprocess

__all__ = ["render_manifest"]


def _run_shard(cli, manifest, scene, out_dir, index, count, options):
    """One worker's part: `obscura batch` on shard index/count; its results' path and the exit status."""
    results = os.path.join(out_dir, "results-%d-of-%d.jsonl" % (index, count))
    cmd = [cli, "batch", manifest] + ([scene] if scene else []) + [
        "-o", out_dir, "--shard", "%d/%d" % (index, count), "--results", results] + list(options)
    done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    return {"index": index, "results": results, "returncode": done.returncode, "stderr": done.stderr[-2000:]}


def render_manifest(client, manifest, out_dir, scene=None, options=(), cli=None, shards=None):
    """Renders every view of `manifest` (a JSON-lines file, or a list of view dicts, which is
    written to out_dir/manifest.jsonl) into `out_dir` over the cluster behind `client`.

    scene: the default scene of views that name none (as `obscura batch MANIFEST SCENE`);
    options: further `obscura batch` flags, e.g. ("--threads", "2", "--skip-existing");
    cli: the `obscura` command on the workers (default: $OBSCURA_CLI, else "obscura");
    shards: how many parts (default: one per worker).

    Returns the views' results as `obscura batch` reports them (one dict per view, in manifest
    order, "status" "ok", "skipped" or "error"), also written to out_dir/results.jsonl.
    Raises RuntimeError when a shard could not run at all (not for views that failed)."""
    os.makedirs(out_dir, exist_ok=True)
    if not isinstance(manifest, (str, os.PathLike)):
        path = os.path.join(out_dir, "manifest.jsonl")
        with open(path, "w") as f:
            for view in manifest:
                f.write(json.dumps(view) + "\n")
        manifest = path
    manifest = os.path.abspath(manifest)
    out_dir = os.path.abspath(out_dir)
    cli = cli or os.environ.get("OBSCURA_CLI") or shutil.which("obscura") or "obscura"
    client.wait_for_workers(1)
    workers = sorted(client.scheduler_info()["workers"])
    count = shards or len(workers)
    # Shard i on worker i (round robin), so that each worker gets its share; another may take it over.
    futures = [client.submit(_run_shard, cli, manifest, scene, out_dir, i, count, tuple(options),
                             workers=[workers[i % len(workers)]], allow_other_workers=True, pure=False)
               for i in range(count)]
    results = []
    for shard in client.gather(futures):
        # Exit status 3: some views failed; they are in the results with their message.
        if shard["returncode"] not in (0, 3) or not os.path.exists(shard["results"]):
            raise RuntimeError("obscura batch shard %d/%d failed (exit status %d): %s"
                               % (shard["index"], count, shard["returncode"], shard["stderr"].strip()))
        with open(shard["results"]) as f:
            results.extend(json.loads(line) for line in f if line.strip())
        os.remove(shard["results"])
    results.sort(key=lambda r: r.get("line", 0))
    tmp = os.path.join(out_dir, "results.jsonl.tmp")
    with open(tmp, "w") as f:
        for r in results:
            f.write(json.dumps(r) + "\n")
    os.replace(tmp, os.path.join(out_dir, "results.jsonl"))
    return results
