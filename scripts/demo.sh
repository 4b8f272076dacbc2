#!/usr/bin/env bash
# Set-up plus the main job: remesh the default input of corpus/ to a level-4
# subdivision-connectivity mesh with MIPS, and write the parameter domain
# picture and statistics next to it in out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
mkdir -p out
input=${1:-corpus/heightfield_corners.obj}
build/tools/scm-remesh "$input" -o out/remesh.obj --levels 4 \
  --param-svg out/param.svg --param-obj out/param.obj --stats out/stats.json
echo "demo: wrote out/remesh.obj, out/param.svg, out/param.obj, out/stats.json"
