#!/bin/bash
# Regenerates the reference .scm file of tests/data/scm/ and its expected
# decoded levels (OBJ, coordinates printed to round-trip exactly). The test
# "The reference file in tests/data decodes to its expected meshes" decodes
# the committed file and compares: a decoder written from format-spec/ can
# be checked against the same pair. Only rerun this when the format changes.
set -euo pipefail
cd "$(dirname "$0")/.."
out=tests/data/scm
mkdir -p "$out"
build/tools/scm-remesh corpus/heightfield_corners.obj -o "$out/heightfield_corners_2pct.scm" --max-error 0.02 -q
rm -f "$out"/heightfield_corners_2pct_level*.obj
build/tools/scm-extract-lod "$out/heightfield_corners_2pct.scm" -o "$out/heightfield_corners_2pct.obj" --all -q
build/tools/scm-info "$out/heightfield_corners_2pct.scm"
