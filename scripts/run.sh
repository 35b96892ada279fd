#!/usr/bin/env bash
# README command 1: install what is missing, build in Release, run the main job on the shipped
# default: the 81-body dataset (out/bodies), then the reduced Table 1 pipeline (bench/table1.sh:
# 33 bodies, XL T-shirt and M dress on 5 cm meshes → drapes → rules → prediction, refinement,
# table1.md and Figure 3 in out/table1/). Extra arguments go to bench/table1.sh (e.g. --full).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
bash scripts/build.sh
./build/apps/vfit bodies -o out/bodies -q
bash bench/table1.sh "$@"
