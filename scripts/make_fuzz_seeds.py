#!/usr/bin/env python3
"""Regenerates the seed corpus of the .scm decoder fuzzer (tests/fuzz/seeds/,
listed in its README) with build/tools/scm-remesh, and derives the stored,
cut and ancillary variants by rewriting chunks (CRC-32 recomputed). Run it
when the format changes: python3 scripts/make_fuzz_seeds.py"""
import math
import os
import struct
import subprocess
import tempfile
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SEEDS = os.path.join(ROOT, "tests", "fuzz", "seeds")
REMESH = os.path.join(ROOT, "build", "tools", "scm-remesh")


def remesh(mesh, out, *flags):
    path = mesh if os.path.isabs(mesh) else os.path.join(ROOT, "corpus", mesh)
    subprocess.run([REMESH, path, "-o", os.path.join(SEEDS, out), "-q", *flags], check=True)


def uv_grid(path, n=6):
    """A bumpy n x n grid with per-vertex texture coordinates and normals."""
    with open(path, "w") as f:
        for j in range(n + 1):
            for i in range(n + 1):
                x, y = i / n, j / n
                f.write(f"v {x} {y} {0.1 * math.sin(3 * x) * math.cos(2 * y)}\nvt {x} {y}\nvn 0 0 1\n")
        for j in range(n):
            for i in range(n):
                a = j * (n + 1) + i + 1
                for t in ((a, a + 1, a + n + 2), (a, a + n + 2, a + n + 1)):
                    f.write("f " + " ".join(f"{v}/{v}/{v}" for v in t) + "\n")


def chunks(data):
    """(tag, codec, payload, start, end) of every chunk after the magic."""
    at, out = 8, []
    while at < len(data):
        tag, codec, stored = data[at:at + 4], data[at + 4], struct.unpack_from("<I", data, at + 8)[0]
        out.append((tag, codec, data[at + 16:at + 16 + stored], at, at + 16 + stored + 4))
        at += 16 + stored + 4
    return out


def chunk(tag, codec, stored, raw_size):
    head = tag + bytes([codec, 0, 0, 0]) + struct.pack("<II", len(stored), raw_size) + stored
    return head + struct.pack("<I", zlib.crc32(head))


def write(name, data):
    with open(os.path.join(SEEDS, name), "wb") as f:
        f.write(data)


def main():
    reference = os.path.join(ROOT, "tests", "data", "scm", "heightfield_corners_2pct.scm")
    data = open(reference, "rb").read()
    write("heightfield_corners_2pct.scm", data)
    cs = chunks(data)
    stored = data[:8]
    for tag, codec, payload, _, _ in cs:
        raw = zlib.decompress(payload) if codec == 1 else payload
        stored += chunk(tag, 0, raw, len(raw))
    write("heightfield_corners_2pct_stored.scm", stored)
    levels = [c for c in cs if c[0] in (b"BASE", b"LEVL")]
    write("heightfield_corners_2pct_to_level1.scm", data[:levels[1][4]])
    write("heightfield_corners_2pct_cut_in_level2.scm", data[:levels[2][3] + 700])
    remesh("cylinder_patch.obj", "cylinder_patch_5pct.scm", "--max-error", "0.05")
    remesh("cone_patch.obj", "cone_patch_5pct_ancillary.scm", "--max-error", "0.05")
    cone = open(os.path.join(SEEDS, "cone_patch_5pct_ancillary.scm"), "rb").read()
    first_level = [c for c in chunks(cone) if c[0] == b"LEVL"][0][3]
    text = b"comment\0seed with an ancillary chunk"
    write("cone_patch_5pct_ancillary.scm", cone[:first_level] + chunk(b"tEXt", 0, text, len(text)) + cone[first_level:])
    remesh("hemisphere_cap.obj", "hemisphere_cap_base_only.scm", "--max-error", "0.1")
    remesh("tiny_square.obj", "tiny_square_uniform2.scm", "--levels", "2")
    remesh("cylinder_patch.obj", "cylinder_patch_5pct_q12_local.scm", "--max-error", "0.05",
           "--quantization-bits", "12")
    remesh("heightfield_corners.obj", "heightfield_corners_5pct_q10_xyz.scm", "--max-error", "0.05",
           "--quantization-bits", "10", "--coefficient-frame", "xyz")
    remesh("heightfield_corners.obj", "heightfield_corners_5pct_q10_midpoint.scm", "--max-error", "0.05",
           "--quantization-bits", "10", "--predictor", "midpoint")
    remesh("cylinder_patch.obj", "cylinder_patch_5pct_q12_tangent2.scm", "--max-error", "0.05",
           "--quantization-bits", "12", "--tangent-shift", "2")
    remesh("cylinder_patch.obj", "cylinder_patch_5pct_q12_draco_base.scm", "--max-error", "0.05",
           "--quantization-bits", "12", "--base-coding", "draco")
    # Version 3.1: colours and the material chunk (a 32 x 32 baked texture).
    remesh("textured_cap.glb", "textured_cap_3_1_levels2.scm", "--levels", "2", "--texture-size", "32",
           "--texture-gutter", "2")
    remesh("textured_cap.glb", "textured_cap_3_1_q10_levels2.scm", "--levels", "2", "--texture-size", "32", "--texture-gutter", "2",
           "--quantization-bits", "10")
    with tempfile.TemporaryDirectory() as tmp:
        grid = os.path.join(tmp, "uv_grid.obj")
        uv_grid(grid)
        remesh(grid, "uv_grid_attributes_levels2.scm", "--levels", "2")
        remesh(grid, "uv_grid_attributes_q10_levels2.scm", "--levels", "2", "--quantization-bits", "10")


if __name__ == "__main__":
    main()
