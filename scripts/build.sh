#!/usr/bin/env bash
# Configures and builds vfit in Release into build/ (2 parallel jobs by default).
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${VFIT_JOBS:-2}
GEN=()
command -v ninja >/dev/null && GEN=(-G Ninja)
if [ ! -f build/CMakeCache.txt ]; then
  cmake -S . -B build "${GEN[@]}" -DCMAKE_BUILD_TYPE=Release
fi
cmake --build build -j "$JOBS"
