#!/usr/bin/env python3
"""Seeds of pipeline_fuzz (layout: tests/fuzz/pipeline_fuzz.cpp): a few small
surfaces the remesher takes, written into the folder given as argument."""
import math
import os
import sys


def seed(mode, scale_byte, points, faces):
    assert 3 <= len(points) <= 32
    out = bytes([mode, len(points) - 3, scale_byte])
    for p in points:
        out += bytes(c & 0xFF for c in p)
    for f in faces:
        out += bytes(f)
    return out


def grid(n, step):
    pts = [(i * step, j * step, (i * j) % 3) for j in range(n) for i in range(n)]
    faces = []
    for j in range(n - 1):
        for i in range(n - 1):
            a, b, c, d = j * n + i, j * n + i + 1, (j + 1) * n + i + 1, (j + 1) * n + i
            faces += [(a, b, c), (a, c, d)]
    return pts, faces


def main():
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    square = [(0, 0, 0), (100, 0, 0), (100, 100, 0), (0, 100, 0)]
    octahedron = [(100, 0, 0), (-100, 0, 0), (0, 100, 0), (0, -100, 0), (0, 0, 100), (0, 0, -100)]
    octa_faces = [(0, 2, 4), (2, 1, 4), (1, 3, 4), (3, 0, 4), (2, 0, 5), (1, 2, 5), (3, 1, 5), (0, 3, 5)]
    g_pts, g_faces = grid(5, 25)
    ring = [(round(100 * math.cos(2 * math.pi * k / 8)), round(100 * math.sin(2 * math.pi * k / 8)), z)
            for z in (0, 60) for k in range(8)]
    ring_faces = []
    for k in range(8):
        a, b, c, d = k, (k + 1) % 8, 8 + (k + 1) % 8, 8 + k
        ring_faces += [(a, b, c), (a, c, d)]
    seeds = {
        "square_levels2": seed(2, 32, square, [(0, 1, 2), (0, 2, 3)]),
        "square_adaptive_tiny": seed(3, 0, square, [(0, 1, 2), (0, 2, 3)]),
        "octahedron_levels1": seed(1, 32, octahedron, octa_faces),
        "grid_adaptive": seed(3, 40, g_pts, g_faces),
        "cylinder_levels2_huge": seed(2, 62, ring, ring_faces),
    }
    for name, data in seeds.items():
        with open(os.path.join(out, name), "wb") as f:
            f.write(data)


if __name__ == "__main__":
    main()
