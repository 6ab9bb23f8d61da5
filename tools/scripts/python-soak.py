"""Resident memory of one Python process over many renders (the package on the path):
    PYTHONPATH=build/tools/python/package /usr/bin/python3 tools/scripts/python-soak.py [RENDERS]
Renders the default scene (detail 0.25) at 160x96, reads colour and depth every frame and the
arrays computed on first use every seventh, and prints the resident size at 100, 1,000, 10,000,
50,000 and the last render."""
import sys
import time

import obscura


def resident_mb():
    for line in open("/proc/self/status"):
        if line.startswith("VmRSS"):
            return int(line.split()[1]) / 1024.0
    return float("nan")


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 100000
    scene = obscura.load("default", detail=0.25)
    renderer = obscura.Renderer(width=160, height=96, threads=2)
    cam = scene.default_camera
    start = time.time()
    marks = {100, 1000, 10000, 50000, n}
    for i in range(1, n + 1):
        frame = renderer.render(scene, cam)
        _ = frame.color, frame.depth
        if i % 7 == 0:
            _ = frame.instance_id, frame.distance, frame.normal
        if i in marks:
            print("after %6d renders: resident %.1f MB (%.0f s)" % (i, resident_mb(), time.time() - start), flush=True)


if __name__ == "__main__":
    main()
