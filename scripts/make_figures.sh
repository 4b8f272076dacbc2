#!/usr/bin/env bash
# Regenerates the pictures in docs/img/ from the built tools: remeshes of a
# real scan level by level, parameter domains, and the Fig. 10 comparison of
# the three parametrizations. Renders offscreen with f3d under xvfb-run and
# converts the SVG domains with rsvg-convert (installed when missing).
# Usage: scripts/make_figures.sh   (after scripts/setup.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
need=()
command -v f3d >/dev/null || need+=(f3d)
command -v xvfb-run >/dev/null || need+=(xvfb xauth)
command -v rsvg-convert >/dev/null || need+=(librsvg2-bin)
if [ ${#need[@]} -gt 0 ]; then
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need[@]}"
fi
out=docs/img
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$out"
remesh=build/tools/scm-remesh
render() {  # render MESH PNG [extra f3d options]
  local mesh=$1 png=$2
  shift 2
  xvfb-run -a f3d "$mesh" --output="$png" -e --bg-color=1,1,1 --color=0.85,0.85,0.8 "$@" >/dev/null 2>&1
}

# Fig. 10 on the project's own height field: uniform, harmonic, MIPS.
for p in uniform harmonic mips; do
  "$remesh" corpus/heightfield_corners.obj -o "$tmp/hf_$p.obj" --levels 4 --param "$p" -q \
    --param-svg "$tmp/hf_$p.svg"
  render "$tmp/hf_$p.obj" "$out/fig10_${p}.png" --resolution=420,340 --up=+Z --camera-position=50,-150,230 --camera-focal-point=50,45,0
  rsvg-convert -w 360 "$tmp/hf_$p.svg" -o "$out/fig10_${p}_domain.png"
done

shared=../shared/corpus/disk
if [ -d "$shared" ]; then
  # A real scan, level by level, and its parameter domain.
  "$remesh" "$shared/igea_front.ply" -o "$tmp/igea.obj" --levels 4 --all-levels -q --param-svg "$tmp/igea.svg"
  view=(--resolution=360,420 --camera-view-angle=17)
  render "$shared/igea_front.ply" "$out/igea_input.png" "${view[@]}"
  for l in 0 2 4; do render "$tmp/igea_level$l.obj" "$out/igea_level$l.png" "${view[@]}"; done
  rsvg-convert -w 420 "$tmp/igea.svg" -o "$out/igea_domain.png"
  # The free MIPS boundary unfolding a planar outline with claws.
  "$remesh" "$shared/alligator.obj" -o "$tmp/alligator.obj" --levels 4 -q --param-svg "$tmp/alligator.svg"
  rsvg-convert -w 640 "$tmp/alligator.svg" -o "$out/alligator_domain.png"
  # Adaptive refinement (Sec. 5.4) of a head scan at three bounds, and where
  # it refined in the parameter domain.
  view=(--resolution=360,420 --camera-view-angle=17)
  render "$shared/demosthenes-low-res.obj" "$out/demosthenes_input.png" "${view[@]}"
  for e in 0.01 0.005 0.001; do
    "$remesh" "$shared/demosthenes-low-res.obj" -o "$tmp/demosthenes_$e.obj" --max-error "$e" -q \
      --param-svg "$tmp/demosthenes_$e.svg"
    render "$tmp/demosthenes_$e.obj" "$out/demosthenes_adaptive_$e.png" "${view[@]}"
  done
  rsvg-convert -w 420 "$tmp/demosthenes_0.005.svg" -o "$out/demosthenes_adaptive_domain.png"
  # Progressive transmission: one quantized .scm, cut after each level's
  # chunk (the offsets scm-info prints), every prefix decoded on its own.
  "$remesh" "$shared/face.obj" -o "$tmp/face.scm" --levels 5 --quantization-bits 11 -q
  view=(--resolution=300,360 --camera-view-angle=17)
  build/tools/scm-info "$tmp/face.scm" | awk '$1 ~ /^[0-9]+$/ && NF >= 6 {print $1, $6}' |
    while read -r level end; do
      [ "$level" -ge 1 ] || continue
      head -c "$end" "$tmp/face.scm" > "$tmp/face_prefix.scm"
      build/tools/scm-extract-lod "$tmp/face_prefix.scm" -o "$tmp/face_prefix$level.obj" -q 2>/dev/null
      render "$tmp/face_prefix$level.obj" "$out/face_prefix_level$level.png" "${view[@]}"
    done
  # The default placement against --normal-lift, level 5 at 11 bits: the
  # best case (face) and the worst (camelhead) of format-spec's table.
  for m in face.obj camelhead.off; do
    name=${m%.*}
    view=(--resolution=360,420 --camera-view-angle=17)
    [ "$name" = camelhead ] && view=(--resolution=480,320 --camera-azimuth-angle=90 --camera-view-angle=19)
    "$remesh" "$shared/$m" -o "$tmp/$name.default.scm" --levels 5 --quantization-bits 11 -q --no-attributes
    "$remesh" "$shared/$m" -o "$tmp/$name.lifted.scm" --levels 5 --quantization-bits 11 -q --no-attributes --normal-lift
    for v in default lifted; do
      build/tools/scm-extract-lod "$tmp/$name.$v.scm" -o "$tmp/$name.$v.obj" -q 2>/dev/null
      render "$tmp/$name.$v.obj" "$out/${name}_level5_$v.png" "${view[@]}"
    done
  done
else
  echo "make_figures: $shared not found: the shared-corpus figures are skipped"
fi
echo "make_figures: wrote $out/"
