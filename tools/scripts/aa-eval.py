#!/usr/bin/env python3
"""Anti-aliasing error against a 16-samples-per-pixel reference.

For each scene (a built-in name or a glTF file, its default camera), renders with AO off:
point-sampled (aa off) and anti-aliased (aa on) at W x H, and the reference: the same
renderer at 4W x 4H with aa off, box-filtered 4 x 4 in linear light. Prints the RMSE of
the sRGB values (0..1) over the pixels within 2 px of a silhouette (a change of instance,
background included, or a depth jump of more than 5%), and the ratio aa / point.

    PYTHONPATH=build/python python3 tools/scripts/aa-eval.py [--width W] [--height H] [SCENE ...]
"""
import argparse
import sys

import numpy as np

import obscura


def srgb_to_linear(c):
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def linear_to_srgb(c):
    c = np.clip(c, 0.0, 1.0)
    return np.where(c <= 0.0031308, c * 12.92, 1.055 * c ** (1.0 / 2.4) - 0.055)


def render(scene, camera, width, height, antialias, threads):
    settings = obscura.FrameSettings()
    settings.antialias = antialias
    settings.ao.enabled = False
    return obscura.Renderer(width=width, height=height, threads=threads, settings=settings).render(scene, camera)


def silhouette_mask(frame, reach=2):
    ids = frame.instance_id.astype(np.int64)
    depth = frame.depth.astype(np.float64)
    edge = np.zeros(ids.shape, bool)
    for axis in (0, 1):
        a = [slice(None)] * 2
        b = [slice(None)] * 2
        a[axis], b[axis] = slice(1, None), slice(None, -1)
        da, db = depth[tuple(a)], depth[tuple(b)]
        jump = (ids[tuple(a)] != ids[tuple(b)]) | (np.abs(da - db) > 0.05 * np.minimum(da, db))
        edge[tuple(a)] |= jump
        edge[tuple(b)] |= jump
    grown = edge.copy()
    for dy in range(-reach, reach + 1):
        for dx in range(-reach, reach + 1):
            grown |= np.roll(np.roll(edge, dy, 0), dx, 1)
    return grown


def evaluate(name, width, height, threads):
    scene = obscura.load(name)
    camera = scene.default_camera
    point = render(scene, camera, width, height, False, threads)
    aa = render(scene, camera, width, height, True, threads)
    big = render(scene, camera, 4 * width, 4 * height, False, threads)
    lin = srgb_to_linear(big.color[..., :3].astype(np.float64) / 255.0)
    ref = linear_to_srgb(lin.reshape(height, 4, width, 4, 3).mean(axis=(1, 3)))
    mask = silhouette_mask(point)

    def rmse(frame):
        diff = frame.color[..., :3].astype(np.float64) / 255.0 - ref
        return float(np.sqrt(np.mean(diff[mask] ** 2)))

    e_point, e_aa = rmse(point), rmse(aa)
    print("%-40s %dx%d  edge pixels %6d  point %.4f  aa %.4f  ratio %.3f" %
          (name, width, height, int(mask.sum()), e_point, e_aa, e_aa / e_point))
    return e_aa / e_point


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--width", type=int, default=640)
    p.add_argument("--height", type=int, default=360)
    p.add_argument("--threads", type=int, default=0)
    p.add_argument("scenes", nargs="*", default=["default"])
    args = p.parse_args()
    ratios = [evaluate(s, args.width, args.height, args.threads) for s in args.scenes]
    print("worst ratio %.3f" % max(ratios))
    return 0


if __name__ == "__main__":
    sys.exit(main())
