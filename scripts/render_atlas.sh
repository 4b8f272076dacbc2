#!/bin/bash
# Pictures of surfaces remeshed through charts: the charts on the input and
# levels 0, 2 and 4 of the uniform remesh, side by side, one picture per mesh
# (Debian's f3d under xvfb-run, python3-matplotlib).
#
#   scripts/render_atlas.sh OUT_DIR [MESH ...]
#
# Without meshes: spot, 3holes and bun_zipper of the shared corpus. Writes
# OUT_DIR/atlas_<name>.png; needs build/bench/atlas_bench and chart_bench.
set -euo pipefail
[ $# -ge 1 ] || { echo "usage: $0 OUT_DIR [MESH ...]" >&2; exit 2; }
out=$(realpath "$1")
shift
root="$(cd "$(dirname "$0")/.." && pwd)"
corpus="$root/../shared/corpus"
meshes=("$@")
[ ${#meshes[@]} -gt 0 ] || meshes=("$corpus/other/spot.obj" "$corpus/other/3holes.off" "$corpus/other/bun_zipper.ply")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"

"$root/build/bench/atlas_bench" --obj "$work" "${meshes[@]}" > "$work/table.txt"
"$root/build/bench/chart_bench" --atlas --ply "$work" "${meshes[@]}" > /dev/null
for m in "${meshes[@]}"; do
  name=$(basename "${m%.*}")
  # f3d frames each file on its own bounds; all four share the surface's.
  for f in "${name}_charts.ply" "${name}_l0.obj" "${name}_l2.obj" "${name}_l4.obj"; do
    # Level 4's edges would hide its surface: it is drawn shaded only.
    case $f in
      *_charts.ply) extra=(--scalars=RGB --comp=-2) ;;
      *_l4.obj) extra=() ;;
      *) extra=(--edges) ;;
    esac
    xvfb-run -a -s "-screen 0 1024x768x24" f3d "$work/$f" --output="$work/${f%.*}.png" --resolution=500,500 \
      --camera-azimuth-angle=35 --camera-elevation-angle=20 --quiet "${extra[@]}"
  done
  /usr/bin/python3 - "$work" "$name" "$out/atlas_${name}.png" "$work/table.txt" <<'PY'
import re, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.image as mpimg
import matplotlib.pyplot as plt
work, name, target, table = sys.argv[1:5]
rows = {}
for line in open(table):
    cells = [c.strip() for c in line.strip().strip("|").split("|")]
    if len(cells) > 10 and cells[0] == name and cells[8].isdigit():
        rows[int(cells[8])] = cells
charts = rows[0][3] if rows else "?"
panels = [("charts", f"{charts} charts on the input")] + [
    (f"l{l}", f"level {l}: {rows[l][9]} triangles, min angle p05 {rows[l][13]} deg" if l in rows else f"level {l}")
    for l in (0, 2, 4)]
fig, axes = plt.subplots(1, 4, figsize=(16, 4.4))
for ax, (stem, title) in zip(axes, panels):
    ax.imshow(mpimg.imread(f"{work}/{name}_{stem}.png"))
    ax.set_title(title, fontsize=9)
    ax.axis("off")
fig.suptitle(name, fontsize=11)
fig.tight_layout()
fig.savefig(target, dpi=90)
PY
  echo "render_atlas: $out/atlas_${name}.png"
done
