#!/usr/bin/env python3
"""The independent decoder written from format-spec/README.md alone
(scripts/decode_scm.py) against every reference file of tests/data/scm/ and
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


def check(decoder, data, scratch, name):
    out = os.path.join(scratch, name + ".obj")
    subprocess.run([sys.executable, decoder, os.path.join(data, name + ".scm"), "-o", out, "--all"],
                   check=True, stdout=subprocess.DEVNULL)
    levels = 0
    while os.path.exists(os.path.join(data, f"{name}_level{levels}.obj")):
        expected = read_obj(os.path.join(data, f"{name}_level{levels}.obj"))
        got = read_obj(os.path.join(scratch, f"{name}_level{levels}.obj"))
        if got != expected:
            print(f"{name} level {levels}: the independent decoder differs from the expected mesh "
                  f"({len(got[0])} vs {len(expected[0])} vertices, {len(got[1])} vs {len(expected[1])} faces)")
            return False
        levels += 1
    if levels == 0:
        print(f"no expected levels of {name} found in {data}")
        return False
    print(f"{name}: {levels} levels decoded by {os.path.basename(decoder)} equal the expected meshes")
    return True


def main(decoder, data, scratch):
    os.makedirs(scratch, exist_ok=True)
    names = sorted(f[:-4] for f in os.listdir(data) if f.endswith(".scm"))
    if not names:
        print("no reference .scm files in " + data)
        return 1
    results = [check(decoder, data, scratch, name) for name in names]
    return 0 if all(results) else 1


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:4]))
