#!/usr/bin/env python3
"""Draws a baked texture with a level's triangles over it, in atlas space.

    python3 scripts/draw_baked_atlas.py TEXTURE.png TRIANGLES.txt OUT.png [--title T]

TRIANGLES.txt holds one triangle per line, "u0 v0 u1 v1 u2 v2" in texture
coordinates (glTF: (0, 0) is the image's top-left corner), as
bench/texture_bake_bench --save writes them. Needs python3-matplotlib.
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402


def main():
    args = sys.argv[1:]
    title = None
    if "--title" in args:
        i = args.index("--title")
        title = args[i + 1]
        del args[i : i + 2]
    if len(args) != 3:
        sys.exit(__doc__)
    texture, triangles, out = args
    image = mpimg.imread(texture)
    h, w = image.shape[:2]
    polys = []
    with open(triangles) as f:
        for line in f:
            c = [float(x) for x in line.split()]
            if len(c) == 6:
                polys.append([(c[0] * w, c[1] * h), (c[2] * w, c[3] * h), (c[4] * w, c[5] * h)])
    fig, ax = plt.subplots(figsize=(8, 8), dpi=100)
    ax.imshow(image, extent=(0, w, h, 0), interpolation="nearest")
    ax.add_collection(PolyCollection(polys, facecolors="none", edgecolors=(0.1, 0.1, 0.9, 0.8), linewidths=0.5))
    ax.set_xlim(0, w)
    ax.set_ylim(h, 0)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    if title:
        ax.set_title(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(out)
    print(f"{out}: {len(polys)} triangles over a {w} x {h} texture")


if __name__ == "__main__":
    main()
