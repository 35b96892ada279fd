#!/usr/bin/env bash
# README command 1: install what is missing, build in Release, run the main job on the shipped
# default. For now the main job builds the 81-body dataset into out/bodies and prints its
# summary (later stages extend it to the whole pipeline).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
bash scripts/build.sh
./build/apps/vfit bodies -o out/bodies "$@"
