#!/usr/bin/env bash
# Configures and builds vfit in Release into build/ (2 parallel jobs by default).
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${VFIT_JOBS:-2}
GEN=()
command -v ninja >/dev/null && GEN=(-G Ninja)
# Configure when there is no build system yet (also after a configure that failed, e.g. run
# before scripts/deps.sh installed the packages: it leaves a CMakeCache.txt but no build files).
if [ ! -f build/build.ninja ] && [ ! -f build/Makefile ]; then
  cmake -S . -B build "${GEN[@]}" -DCMAKE_BUILD_TYPE=Release
fi
cmake --build build -j "$JOBS"
