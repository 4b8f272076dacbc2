#!/usr/bin/env bash
# Installs the Debian packages libscm needs (only those missing), then
# configures and builds into build/ with CMake + Ninja.
# Usage: scripts/setup.sh            (idempotent; re-running only rebuilds)
set -euo pipefail
cd "$(dirname "$0")/.."

# clang + libclang-rt-dev: libFuzzer and the sanitizer runtimes, for the fuzz
# step (scripts/fuzz.sh); the runtimes are only a Recommends of clang, which
# --no-install-recommends below would skip.
# python3: the test suite runs scripts/decode_scm.py, the decoder written
# from format-spec/ alone, against the reference files.
# libdeflate-dev (found through pkgconf): the decoder's inflate, two to three
# times as fast as zlib's.
# libcli11-dev: the tools' command lines (options, range checks, --help).
# libstb-dev: PNG and JPEG coding of textures (the library tinygltf uses).
# draco: draco_decoder, which the tests decode the .drc files written with.
# libmeshoptimizer-dev: meshoptimizer's simplifier, the LOD peer the
# evaluation (scripts/evaluate.sh) runs in-process; python3-matplotlib: its
# plots. libcgal-dev: the tests' independent, certified check of the error
# bound (CGAL's AABB tree, header-only).
# nodejs + npm: the Khronos glTF Validator (npm gltf-validator) the tests run
# on every glTF variant written; npm only when no npm is there (a Node.js
# from elsewhere brings its own, which Debian's npm would conflict with).
packages=(g++ cmake ninja-build pkgconf libopenmesh-dev libeigen3-dev libdraco-dev draco
          libtinygltf-dev nlohmann-json3-dev libstb-dev libcli11-dev zlib1g-dev libdeflate-dev catch2 clang libclang-rt-dev python3
          python3-matplotlib libmeshoptimizer-dev libcgal-dev nodejs)
command -v npm >/dev/null 2>&1 || packages+=(npm)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing missing Debian packages: ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The glTF Validator of the tests, at the version package-lock.json pins
# (tests/gltf_validator/node_modules, not committed). Again only when the
# lock file changed; without npm the validator test reports itself skipped.
validator=tests/gltf_validator
if command -v npm >/dev/null 2>&1; then
  if [ ! -f "$validator/node_modules/gltf-validator/package.json" ] ||
     [ "$validator/package-lock.json" -nt "$validator/node_modules/.package-lock.json" ]; then
    echo "setup: installing the glTF Validator (npm ci in $validator)"
    (cd "$validator" && npm ci --no-audit --no-fund --prefer-offline) ||
      echo "setup: npm ci failed: the glTF validator test will be reported as skipped"
  fi
  # gltfpack (npm), the evaluation's second meshoptimizer peer; without it
  # bench/evaluate leaves its rows out and says so.
  gltfpack=bench/gltfpack
  if [ ! -f "$gltfpack/node_modules/gltfpack/package.json" ] ||
     [ "$gltfpack/package-lock.json" -nt "$gltfpack/node_modules/.package-lock.json" ]; then
    echo "setup: installing gltfpack (npm ci in $gltfpack)"
    (cd "$gltfpack" && npm ci --no-audit --no-fund --prefer-offline) ||
      echo "setup: npm ci failed: the evaluation will run without gltfpack"
  fi
else
  echo "setup: npm not found: the glTF validator test will be reported as skipped"
fi

jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$jobs"
