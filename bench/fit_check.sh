#!/usr/bin/env bash
# The fit report checked on bodies the rules have never seen, drawn with another seed (issue 14,
# item 3): 9 new bodies (3 per class S/M/L), PBS drapes of every size of both garments on them at
# the rules' resolution, then bench_fit: the learned fit (rule → prediction → refinement →
# measures) against the same measures on the PBS drapes, and the recommended sizes.
#
#   bench/fit_check.sh [--rules out/table1/rules] [--seed 7] [--edge-cm 5] [-j 2] [-o out/fit-check]
# --edge-cm 0: the patterns' own resolution (for the rules of bench/table1.sh --full).
# The rules come from the main job (bench/table1.sh) or, trained on 72 bodies, from bench/fit_rules.sh
# (--rules out/fit72/rules); about 2 minutes on 2 cores. bench/fit_repeatability.sh then checks that
# the PBS-based sizes of its bodies hold under a 0.005 weight-slider nudge.
set -euo pipefail
cd "$(dirname "$0")/.."
VFIT=${VFIT:-build/apps/vfit}
FITB=${FITB:-build/bench/bench_fit}
RULES=out/table1/rules
SEED=7
EDGE=5
JOBS=2
OUT=out/fit-check
. scripts/options.sh
while [ $# -gt 0 ]; do
  case "$1" in
    --rules) value "$@"; RULES=$2; shift ;;
    --seed) value "$@"; SEED=$2; shift ;;
    --edge-cm) value "$@"; EDGE=$2; shift ;;
    -j) value "$@"; JOBS=$2; shift ;;
    -o) value "$@"; OUT=$2; shift ;;
    -h|--help) sed -n 2,11p "$0"; exit 0 ;;
    *) echo "fit_check.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
[ -x "$VFIT" ] && [ -x "$FITB" ] || { echo "fit_check.sh: build vfit and bench_fit first (scripts/build.sh)" >&2; exit 1; }
[ -d "$RULES" ] || { echo "fit_check.sh: no rules folder $RULES (run the main job first)" >&2; exit 1; }
start=$(date +%s)
EDGE_OPT=(--edge-cm "$EDGE")
[ "$EDGE" = 0 ] && EDGE_OPT=()
if [ ! -f "$OUT/bodies/manifest.json" ]; then
  "$VFIT" bodies --per-class 3 --test-per-class 3 --seed "$SEED" -o "$OUT/bodies" --no-sheet -q
fi
for g in tshirt dress; do
  for s in S M L XL; do
    echo "== drapes: $g $s (seed $SEED bodies) =="
    "$VFIT" dataset --pattern "patterns/$g.json" --size "$s" --bodies "$OUT/bodies" "${EDGE_OPT[@]}" -j "$JOBS" \
      -o "$OUT/drapes/$g-$s" -q
  done
done
for g in tshirt dress; do
  echo "== fit check: $g =="
  "$FITB" --rules "$RULES" --drapes "$OUT/drapes" --garment "$g" --split test --json "$OUT/fit_check_$g.json"
done
echo "fit_check.sh: finished in $(( $(date +%s) - start )) s; figures in $OUT/fit_check_*.json"
