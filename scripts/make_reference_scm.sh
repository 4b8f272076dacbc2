#!/bin/bash
# Regenerates the reference .scm files of tests/data/scm/ and their expected
# decoded levels (OBJ, coordinates printed to round-trip exactly): one
# lossless and adaptive, one quantized in local frames with a tangent shift,
# uniform. The test "The reference files in tests/data decode to their
# expected meshes" decodes the committed files and compares: a decoder
# written from format-spec/ can be checked against the same pairs, and
# "remesh_to_scm reproduces a reference file ... byte for byte" remeshes
# again and compares. Rerun this when the format or the remesher's output
# changes (a new default, say), never to make a decoder pass.
set -euo pipefail
cd "$(dirname "$0")/.."
out=tests/data/scm
mkdir -p "$out"
# 8 base triangles (not the default 32): small enough for format-spec's
# worked example to list the base mesh and every mask.
build/tools/scm-remesh corpus/heightfield_corners.obj -o "$out/heightfield_corners_2pct.scm" --max-error 0.02 --base-triangles 8 -q
rm -f "$out"/heightfield_corners_2pct_level*.obj
build/tools/scm-extract-lod "$out/heightfield_corners_2pct.scm" -o "$out/heightfield_corners_2pct.obj" --all -q
build/tools/scm-info "$out/heightfield_corners_2pct.scm"
build/tools/scm-remesh corpus/heightfield_corners.obj -o "$out/heightfield_corners_q11_t1.scm" --levels 3 \
  --base-triangles 8 --quantization-bits 11 --tangent-shift 1 -q
rm -f "$out"/heightfield_corners_q11_t1_level*.obj
build/tools/scm-extract-lod "$out/heightfield_corners_q11_t1.scm" -o "$out/heightfield_corners_q11_t1.obj" --all -q
build/tools/scm-info "$out/heightfield_corners_q11_t1.scm"
# Version 3.1: texture coordinates (baked), normals and colours, quantized,
# and the material chunk with a small baked texture.
build/tools/scm-remesh corpus/textured_cap.glb -o "$out/textured_cap_q12.scm" --levels 2 --quantization-bits 12 \
  --base-triangles 8 --texture-size 64 -q
rm -f "$out"/textured_cap_q12_level*.obj "$out"/textured_cap_q12_level*.mtl "$out"/textured_cap_q12_level*.png
build/tools/scm-extract-lod "$out/textured_cap_q12.scm" -o "$out/textured_cap_q12.obj" --all -q
build/tools/scm-info "$out/textured_cap_q12.scm"
