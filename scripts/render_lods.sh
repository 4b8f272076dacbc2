#!/bin/bash
# Renders a textured glTF input, the finest and the coarsest level of detail
# of its remesh from one camera (Debian's f3d under xvfb-run), side by side
# into one picture, and prints the mean pixel difference between the input's
# render and LOD0's.
#
#   scripts/render_lods.sh IN.glb OUT_STEM [scm-remesh options...]
#
# writes OUT_STEM.png (input | LOD0 | coarsest), OUT_STEM_input.png,
# OUT_STEM_lod0.png, OUT_STEM_coarsest.png; needs build/tools, f3d, xvfb-run
# and python3 with matplotlib (Debian: f3d xvfb xauth python3-matplotlib).
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: $0 IN.glb OUT_STEM [scm-remesh options...]" >&2; exit 2; }
in=$1 stem=$2
shift 2
root="$(cd "$(dirname "$0")/.." && pwd)"
tools="$root/build/tools"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$tools/scm-remesh" "$in" -o "$work/r.scm" -q "$@"
# The default chain (LODs halving the error); its report names each LOD's level.
"$tools/scm-extract-lod" "$work/r.scm" -o "$work/r.glb" --lod-files 2> "$work/chain.txt"
cat "$work/chain.txt"
last=$(ls "$work"/r_LOD*.glb | sed 's/.*_LOD\([0-9]*\)\.glb/\1/' | sort -n | tail -1)

# One camera for all three: framed on the remesh's bounding box (scm-info),
# looking down -z as f3d does by default, so no render is framed on its own.
read -r cx cy cz d < <("$tools/scm-info" "$work/r.scm" | sed -n 's/^bounding box (\(.*\), \(.*\), \(.*\)) - (\(.*\), \(.*\), \(.*\)), diagonal \(.*\)$/\1 \2 \3 \4 \5 \6 \7/p' |
  awk '{ printf "%.9g %.9g %.9g %.9g\n", ($1 + $4) / 2, ($2 + $5) / 2, ($3 + $6) / 2, $7 }')
camera=(--camera-focal-point="$cx,$cy,$cz" --camera-position="$cx,$cy,$(awk -v z="$cz" -v d="$d" 'BEGIN { print z + 1.6 * d }')"
        --camera-view-up=0,1,0 --resolution=500,500 --quiet)
render() { xvfb-run -a -s "-screen 0 1024x768x24" f3d "$1" --output="$2" "${camera[@]}"; }
render "$in" "${stem}_input.png"
render "$work/r_LOD0.glb" "${stem}_lod0.png"
render "$work/r_LOD${last}.glb" "${stem}_coarsest.png"

/usr/bin/python3 - "$stem" "$work/chain.txt" "$last" <<'PY'
import re, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.image as mpimg
import matplotlib.pyplot as plt
import numpy as np
stem, chain, last = sys.argv[1], sys.argv[2], int(sys.argv[3])
a, b, c = (mpimg.imread(f"{stem}_{k}.png")[..., :3] * 255.0 for k in ("input", "lod0", "coarsest"))
background = np.all(np.abs(a - a[0, 0]) < 1, axis=2) & np.all(np.abs(b - b[0, 0]) < 1, axis=2)
diff = np.abs(a - b).mean(axis=2)
print(f"mean pixel difference input vs LOD0: {diff.mean():.2f} (8-bit units, whole image), "
      f"{diff[~background].mean():.2f} over the {np.count_nonzero(~background)} pixels the object covers in either")
# "scm-extract-lod: LOD2 = level 6: 1234 triangles, error bound ..."
lods = {int(m[1]): (m[2], m[3]) for m in re.finditer(r"LOD(\d+) = level (\d+): (\d+) triangles", open(chain).read())}
fig, axes = plt.subplots(1, 3, figsize=(12, 4.3))
titles = ["input", "LOD0 = level %s: %s triangles" % lods[0], f"LOD{last} = level %s: %s triangles" % lods[last]]
for ax, image, title in zip(axes, (a, b, c), titles):
    ax.imshow(image.astype(np.uint8))
    ax.set_title(title, fontsize=10)
    ax.axis("off")
fig.tight_layout()
fig.savefig(f"{stem}.png", dpi=100)
PY
