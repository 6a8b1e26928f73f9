"""The deep opacity map against traced shadow rays, on one case's exported strands.

  python shadow_reference.py WORK [--radius CM] [--points N] [--visible]
      [--layers 0.25,0.6,1.2,2.2,4,7,12,24 ...]

WORK is a directory `cycles_reference.py` filled (its `hair.usda` and `scene.json`). For N
strand points (all of them, or with --visible the nearest strand point in each pixel of the
scene's camera) it prints the sun's visibility three ways, by depth past the first hair the
sun meets there:

  traced    the fraction of 32 shadow rays, started uniformly in a disc of --radius cm about
            the point (a shadow texel's size), that pass every strand in front of it: each
            strand segment a flat ribbon of its width seen from the sun (what Cycles' shadow
            rays see, but the point's own segment and its neighbours)
  poisson   exp(-expected hits of those rays): what an ideal opacity map gives
  layers    a deep opacity map's estimate (Yuksel and Keyser 2008) with the given layer ends
            (cm past the first hair in the disc; several --layers compare several maps): the
            cover summed in front of each end, interpolated linearly, every point past the last
            end given its sum, as shaders/shared/camera.wgsl's `opacity_at` does

Needs numpy and scipy (the venv of cycles_reference.py has both). Measured on the backlit curly
bob (curly, --camera front --light 180,10, 20 000 strands): four layers ending at 7 cm let 3.3x
the traced light through to hair 10-20 cm deep (3.4x on the --visible points); eight ending at
24 cm give 0.9x there (1.5x visible) and stay within 20% elsewhere past the first 2 cm.
"""
import argparse
import json
import re

import numpy as np
from scipy.spatial import cKDTree

RAYS = 32
DEPTH_BINS = [0, 0.5, 2, 5, 10, 20, 100]


def read_strands(path):
    """Points (cm), widths (cm) and the vertex count of every strand of a BasisCurves .usda."""
    text = open(path).read()

    def array(name):
        match = re.search(name + r" = \[(.*?)\]", text, re.S)
        if not match:
            raise SystemExit(f"{path} has no {name}")
        return np.array(re.sub(r"[()\s]", "", match.group(1)).split(","), dtype=np.float64)

    counts = array(r"int\[\] curveVertexCounts").astype(int)
    if len(set(counts)) != 1:
        raise SystemExit(f"{path}: strands of different lengths are not supported")
    return array(r"point3f\[\] points").reshape(-1, 3), array(r"float\[\] widths"), counts


def visible_points(points, camera):
    """Index of the strand point nearest the camera in each of its pixels."""
    eye, target = np.array(camera["eye"]), np.array(camera["target"])
    forward = (target - eye) / np.linalg.norm(target - eye)
    right = np.cross(forward, camera.get("up", [0, 1, 0]))
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    relative = points - eye
    z = relative @ forward
    focal = 1.0 / np.tan(np.radians(camera["fov_y_degrees"]) / 2)
    size = camera["height"]
    column = (((relative @ right) / z * focal * 0.5 + 0.5) * size).astype(int)
    row = (((relative @ up) / z * focal * 0.5 + 0.5) * size).astype(int)
    inside = (column >= 0) & (column < size) & (row >= 0) & (row < size) & (z > 0)
    pixel = row * size + column
    order = np.lexsort((z, pixel))
    order = order[inside[order]]
    return order[np.unique(pixel[order], return_index=True)[1]]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("work")
    parser.add_argument("--radius", type=float, default=0.06, help="cm: a shadow texel")
    parser.add_argument("--points", type=int, default=3000)
    parser.add_argument("--visible", action="store_true")
    parser.add_argument("--layers", action="append",
                        help="comma-separated layer ends, cm (repeatable)")
    args = parser.parse_args()
    layerings = [np.array([float(x) for x in l.split(",")]) for l in
                 (args.layers or ["0.3,1.0,2.5,7.0", "0.25,0.6,1.2,2.2,4,7,12,24"])]

    points, widths, counts = read_strands(f"{args.work}/hair.usda")
    scene = json.load(open(f"{args.work}/scene.json"))
    toward_sun = np.array(scene["sun"]["toward_light"], dtype=np.float64)
    toward_sun /= np.linalg.norm(toward_sun)
    u = np.cross(toward_sun, [0, 1, 0])
    u /= np.linalg.norm(u)
    v = np.cross(toward_sun, u)
    # The sun's view: 2D positions in its image plane, and depth toward it.
    plane = np.stack([points @ u, points @ v], 1)
    height = points @ toward_sun
    per = counts[0]
    first = np.arange(len(points)).reshape(len(counts), per)[:, :-1].ravel()
    a, b = plane[first], plane[first + 1]
    segment_height = 0.5 * (height[first] + height[first + 1])
    segment_width = 0.5 * (widths[first] + widths[first + 1])
    segment_strand, segment_k = first // per, first % per
    tree = cKDTree(0.5 * (a + b))
    reach = 0.5 * np.linalg.norm(b - a, axis=1).max() + segment_width.max()

    rng = np.random.default_rng(1)
    candidates = visible_points(points, scene["camera"]) if args.visible else np.arange(len(points))
    samples = rng.choice(candidates, min(args.points, len(candidates)), replace=False)
    r = args.radius
    disc = np.pi * r * r
    along = np.linspace(0, 1, 9)
    traced, poisson, depths = [], [], []
    layered = [[] for _ in layerings]
    for s in samples:
        p, h, strand, k = plane[s], height[s], s // per, s % per
        near = np.array(tree.query_ball_point(p, r + reach), dtype=int)
        # The cover of each segment inside the disc (its width times the
        # length of it in the disc, over the disc's area).
        cover = np.zeros(0)
        if len(near):
            ab = b[near] - a[near]
            samples_on = a[near][:, None, :] + along[None, :, None] * ab[:, None, :]
            share_inside = (np.linalg.norm(samples_on - p, axis=2) < r).mean(1)
            cover = segment_width[near] * np.linalg.norm(ab, axis=1) * share_inside / disc
        own = (segment_strand[near] == strand) & (np.abs(segment_k[near] - k) <= 1)
        front = (segment_height[near] > h + 0.01) & ~own
        blockers = near[front]
        if len(blockers):
            origins = p + np.sqrt(rng.random(RAYS))[:, None] * r * np.stack(
                [np.cos(t := 2 * np.pi * rng.random(RAYS)), np.sin(t)], 1)
            sa, sb = a[blockers], b[blockers]
            sab = sb - sa
            length2 = np.maximum((sab * sab).sum(1), 1e-12)
            t = np.clip(((origins[:, None, :] - sa[None]) * sab[None]).sum(2) / length2[None], 0, 1)
            closest = sa[None] + t[..., None] * sab[None]
            hit = np.linalg.norm(origins[:, None, :] - closest, axis=2) < 0.5 * segment_width[blockers][None]
            traced.append(1.0 - hit.any(1).mean())
        else:
            traced.append(1.0)
        poisson.append(np.exp(-cover[front].sum()))
        # The map: the first hair in the disc, and the cover summed in front of
        # each layer end past it (the point's own strand included, as in the map).
        top = max(segment_height[near].max(), h) if len(near) else h
        behind = top - segment_height[near] if len(near) else np.zeros(0)
        x = top - h
        depths.append(x)
        for ends, out in zip(layerings, layered):
            sums = np.array([cover[behind < e].sum() for e in ends])
            tau = sums[-1] if x >= ends[-1] else np.interp(
                x, np.concatenate([[0.0], ends]), np.concatenate([[0.0], sums]))
            out.append(np.exp(-tau))
    traced, poisson, depths = map(np.array, (traced, poisson, depths))
    names = ["layers to " + f"{ends[-1]:g} cm ({len(ends)})" for ends in layerings]
    print(f"{args.work}: {len(samples)} {'visible ' if args.visible else ''}strand points, "
          f"rays in a disc of {r} cm")
    for lo, hi in zip(DEPTH_BINS[:-1], DEPTH_BINS[1:]):
        m = (depths >= lo) & (depths < hi)
        if m.any():
            line = f"  {lo:g}-{hi:g} cm past the first hair ({m.sum()}): traced {traced[m].mean():.3f}, poisson {poisson[m].mean():.3f}"
            for name, values in zip(names, layered):
                line += f", {name} {np.array(values)[m].mean():.3f}"
            print(line)
    line = f"  all: traced {traced.mean():.3f}, poisson {poisson.mean():.3f}"
    for name, values in zip(names, layered):
        line += f", {name} {np.mean(values):.3f}"
    print(line)


if __name__ == "__main__":
    main()
