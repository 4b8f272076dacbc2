#!/usr/bin/env python3
"""The independent decoder written from format-spec/README.md alone
(scripts/decode_scm.py) against the reference file of tests/data/scm/ and
its expected decoded levels: every vertex coordinate equal as a double, every
face the same and in the same order. A failure means the specification and
the reference implementation have drifted apart.
Usage: check_independent_decoder.py DECODER DATA_DIR SCRATCH_DIR"""
import os
import subprocess
import sys


def read_obj(path):
    vertices, faces = [], []
    with open(path) as f:
        for line in f:
            parts = line.split()
            if not parts:
                continue
            if parts[0] == "v":
                vertices.append(tuple(float(x) for x in parts[1:4]))
            elif parts[0] == "f":
                faces.append(tuple(int(c.split("/")[0]) for c in parts[1:]))
    return vertices, faces


def main(decoder, data, scratch):
    os.makedirs(scratch, exist_ok=True)
    out = os.path.join(scratch, "independent.obj")
    subprocess.run([sys.executable, decoder, os.path.join(data, "heightfield_corners_2pct.scm"), "-o", out, "--all"],
                   check=True, stdout=subprocess.DEVNULL)
    levels = 0
    while os.path.exists(os.path.join(data, f"heightfield_corners_2pct_level{levels}.obj")):
        expected = read_obj(os.path.join(data, f"heightfield_corners_2pct_level{levels}.obj"))
        got = read_obj(os.path.join(scratch, f"independent_level{levels}.obj"))
        if got != expected:
            print(f"level {levels}: the independent decoder differs from the expected mesh "
                  f"({len(got[0])} vs {len(expected[0])} vertices, {len(got[1])} vs {len(expected[1])} faces)")
            return 1
        levels += 1
    if levels == 0:
        print("no expected levels found in " + data)
        return 1
    print(f"{levels} levels decoded by {os.path.basename(decoder)} equal the expected meshes")
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:4]))
