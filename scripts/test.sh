#!/usr/bin/env bash
# README command 2: install what is missing, build in Release, run the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
bash scripts/build.sh
cd build
ctest --output-on-failure -j "${VFIT_JOBS:-2}" "$@"
