#!/usr/bin/env python3
"""Mutation fuzzer for `obscura render FILE`: the glTF loader, the renderer behind it and the
PNG writer. Not a test (it runs for as long as you give it); build the CLI with sanitizers first:

    cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DOBSCURA_SANITIZE=ON -DOBSCURA_BUILD_TESTS=OFF
    cmake --build build-asan -j2 --target obscura
    python3 tools/scripts/fuzz-gltf.py build-asan/tools/obscura --seconds 600 --seed 1

Each case takes a seed file (.gltf from SEEDS, with the folder's .bin and images beside it, or a
.glb), mutates it (JSON: fields deleted, numbers pushed to extremes or off by one, types swapped,
arrays cut or repeated, embedded base64 payloads corrupted; binary: header and chunk lengths
rewritten, bytes flipped, the file cut) and renders it at 64x48 on 2 threads. A case fails when
the process dies by a signal, exits with anything but 0 (rendered) or 3 (bad input: the command
line is valid, so 1, 2 and 4 blame something else), prints a sanitizer report, runs past the
timeout, or leaves an output that is not a whole PNG (outputs are written to a temporary file and
renamed). Failing cases are copied to OUT with stderr.
"""
import argparse
import base64
import glob
import json
import os
import random
import shutil
import struct
import subprocess
import sys
import time

EXTREMES = [0, -1, 1, 2, 3, 4, 255, 256, 65535, 65536, 2**31 - 1, 2**31, 2**32 - 1, 2**32, 2**53, -2**31,
            1e308, -1e308, 0.5, 1e-45, "x", None, [], {}, True]


def mutate_json(obj, edits, rng):
    paths = []

    def walk(node, path):
        paths.append(path)
        if isinstance(node, dict):
            for k, v in node.items():
                walk(v, path + [k])
        elif isinstance(node, list):
            for i, v in enumerate(node):
                walk(v, path + [i])

    walk(obj, [])
    for _ in range(edits):
        if len(paths) < 2:
            break
        path = rng.choice(paths[1:])
        parent = obj
        try:
            for key in path[:-1]:
                parent = parent[key]
            key = path[-1]
            current = parent[key]
        except (KeyError, IndexError, TypeError):
            continue  # an earlier edit removed it
        r = rng.random()
        if isinstance(current, str) and current.startswith("data:") and "," in current and r < 0.5:
            head, _, data = current.partition(",")
            try:
                raw = bytearray(base64.b64decode(data + "=" * (-len(data) % 4)))
            except ValueError:
                raw = bytearray()
            for _ in range(rng.randint(1, 8)):
                if raw:
                    raw[rng.randrange(len(raw))] = rng.randrange(256)
            if raw and rng.random() < 0.3:
                raw = raw[: rng.randrange(len(raw) + 1)]
            parent[key] = head + "," + base64.b64encode(bytes(raw)).decode()
        elif r < 0.25 and isinstance(parent, (dict, list)):
            del parent[key]
        elif r < 0.55 and isinstance(current, (int, float)) and not isinstance(current, bool):
            parent[key] = rng.choice([current + rng.choice([-1, 1]), current * 2, -current, rng.choice(EXTREMES)])
        elif r < 0.65 and isinstance(current, list) and current:
            parent[key] = current * rng.randint(2, 3) if rng.random() < 0.5 else current[: rng.randrange(len(current))]
        else:
            parent[key] = rng.choice(EXTREMES)
    return obj


def mutate_binary(raw, rng):
    raw = bytearray(raw)
    r = rng.random()
    if r < 0.3:  # the GLB header's total length and the chunk lengths
        for offset in rng.sample([8, 12, 16, 20], k=rng.randint(1, 2)):
            if offset + 4 <= len(raw):
                old = struct.unpack_from("<I", raw, offset)[0]
                new = rng.choice([0, 1, 7, 8, 12, 0xFFFFFFFF, 0x7FFFFFFF, len(raw), len(raw) + 4, old + rng.choice([-4, -1, 1, 4])])
                struct.pack_into("<I", raw, offset, new & 0xFFFFFFFF)
    elif r < 0.7:
        for _ in range(rng.randint(1, 30)):
            if raw:
                raw[rng.randrange(len(raw))] = rng.randrange(256)
    elif raw:
        raw = raw[: rng.randrange(len(raw))]
    return bytes(raw)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("obscura", help="the CLI to run (a sanitizer build finds more)")
    ap.add_argument("--seeds", default="/usr/share/assimp/models/glTF2", help="folder searched for .gltf/.glb seeds")
    ap.add_argument("--seconds", type=float, default=300)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default="fuzz-failures", help="where failing cases are copied")
    ap.add_argument("--timeout", type=float, default=30, help="seconds per case")
    args = ap.parse_args()
    rng = random.Random(args.seed)
    seeds = sorted(p for p in glob.glob(os.path.join(args.seeds, "**", "*.gl*"), recursive=True)
                   if p.endswith((".gltf", ".glb")))
    if not seeds:
        sys.exit(f"fuzz-gltf: no .gltf or .glb files under {args.seeds}")
    work = os.path.abspath(os.path.join(args.out, "work"))
    env = dict(os.environ, ASAN_OPTIONS="detect_leaks=0", UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1")
    counts, failures, cases = {}, 0, 0
    end = time.time() + args.seconds
    while time.time() < end:
        cases += 1
        seed = rng.choice(seeds)
        shutil.rmtree(work, ignore_errors=True)
        if seed.endswith(".gltf"):
            shutil.copytree(os.path.dirname(seed), work)
            target = os.path.join(work, os.path.basename(seed))
            try:
                with open(seed, encoding="utf-8") as f:
                    doc = json.load(f)
            except (ValueError, UnicodeDecodeError):
                continue  # seeds that are not JSON to start with
            text = json.dumps(mutate_json(doc, rng.randint(1, 6), rng))
            with open(target, "w", encoding="utf-8") as f:
                f.write(text)
            for side in glob.glob(os.path.join(work, "*.bin")):
                if rng.random() < 0.3:
                    with open(side, "rb") as f:
                        data = f.read()
                    with open(side, "wb") as f:
                        f.write(mutate_binary(data, rng))
        else:
            os.makedirs(work)
            target = os.path.join(work, "case.glb")
            with open(seed, "rb") as f:
                data = f.read()
            with open(target, "wb") as f:
                f.write(mutate_binary(data, rng))
        output = os.path.join(work, "out.png")
        command = [args.obscura, "render", target, "-o", output, "--width", "64", "--height", "48", "--threads", "2"]
        try:
            p = subprocess.run(command, capture_output=True, timeout=args.timeout, env=env)
            code, err = p.returncode, p.stderr.decode(errors="replace")
        except subprocess.TimeoutExpired:
            code, err = "timeout", ""
        counts[str(code)] = counts.get(str(code), 0) + 1
        problem = None
        if code == "timeout":
            problem = "timed out"
        elif code not in (0, 3):
            problem = f"exit status {code}"
        elif "Sanitizer" in err or "runtime error" in err:
            problem = "sanitizer report"
        elif os.path.exists(output):
            with open(output, "rb") as f:
                png = f.read()
            if code != 0 or not png.startswith(b"\x89PNG") or not png.endswith(b"IEND\xaeB`\x82"):
                problem = "an output that is not a whole PNG"
        if problem:
            failures += 1
            keep = os.path.join(args.out, f"case{failures}")
            shutil.copytree(work, keep)
            with open(os.path.join(keep, "stderr.txt"), "w", encoding="utf-8") as f:
                f.write(f"{problem}\n{' '.join(command)}\n{err}")
            print(f"FAIL {keep}: {problem}: {err[:200]!r}", flush=True)
    shutil.rmtree(work, ignore_errors=True)
    print(f"fuzz-gltf: {cases} cases, {failures} failures; exit statuses {dict(sorted(counts.items()))}")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
