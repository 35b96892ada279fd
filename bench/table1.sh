#!/usr/bin/env bash
# Table 1 and Figure 3 of the original study, end to end over the vfit CLI:
#   bodies → PBS drapes of each garment size on every body → one rule per size (PCA + MLP)
#   → prediction and refinement on the test bodies → table1.md / table1.json / figure3.png.
# With build/bench/bench_sensitivity built, the two main sizes' PBS noise floor (their drapes
# again on the test bodies shifted by 0.5 mm and with the weight slider +0.005) is measured too
# and becomes Table 1's "PBS repeatability" rows (noise_floor_*.json).
# Every stage is resumable: rerun the same command after an interruption and finished drapes
# and rules are kept.
#
#   bench/table1.sh            reduced default (the README's main job): 33 bodies (8 training +
#                              3 test per class) on 5 cm meshes; Table 1 for the XL T-shirt and
#                              the M dress, and the rules of all 8 sizes for `vfit fit` (with an
#                              example report in fit-example/ and, with build/bench/bench_fit
#                              built, the learned fit checked against the PBS fit: fit_check_*.json).
#   bench/table1.sh --full     81 bodies (72 + 9), all 8 garment sizes at the patterns' own
#                              resolution (~35k-vertex XL T-shirt, ~19k-vertex M dress; drapes
#                              coarse to fine), into out/table1-full.
#   bench/table1.sh --full --main-sizes   the same for the XL T-shirt and the M dress only.
# Options: --edge-cm E  --per-class N  --all-sizes  --main-sizes  -j N (parallel drapes)  -o DIR
#          --transfer / --morph: every garment's drapes (and noise floor) start from the reference
#          drape carried with the body (vfit dataset --transfer) / by the morph. Default: the morph,
#          but with --full the T-shirts start carried (at the patterns' own resolution their drapes
#          are then more repeatable and learned better on every size, the dress's are not: README).
set -euo pipefail
cd "$(dirname "$0")/.."
VFIT=${VFIT:-build/apps/vfit}
OUT=out/table1
EDGE=5
PER_CLASS=11
TEST_PER_CLASS=3
SIZES=main
FIT_SIZES=
JOBS=()
MAIN_ONLY=
FULL=
START=
EDGE_GIVEN=
OUT_GIVEN=
PER_CLASS_GIVEN=
. scripts/options.sh
while [ $# -gt 0 ]; do
  case "$1" in
    --full) FULL=1 ;;
    --edge-cm) value "$@"; EDGE_GIVEN=$2; shift ;;
    --per-class) value "$@"; PER_CLASS_GIVEN=$2; shift ;;
    --all-sizes) SIZES=all ;;
    --main-sizes) MAIN_ONLY=1 ;;
    --transfer) START=transfer ;;
    --morph) START=morph ;;
    -j) value "$@"; JOBS=(-j "$2"); shift ;;
    -o) value "$@"; OUT_GIVEN=$2; shift ;;
    -h|--help) sed -n 2,24p "$0"; exit 0 ;;
    *) echo "table1.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
# --full sets the defaults of the full reproduction; explicit options win whatever their order.
if [ -n "$FULL" ]; then PER_CLASS=27; EDGE=; SIZES=all; OUT=out/table1-full; fi
# The reduced run also trains the six other sizes (for vfit fit), without Table 1 rows for them.
[ -z "$FULL" ] && [ -z "$MAIN_ONLY" ] && [ "$SIZES" = main ] && FIT_SIZES=1
[ -n "$EDGE_GIVEN" ] && EDGE=$EDGE_GIVEN
[ -n "$PER_CLASS_GIVEN" ] && PER_CLASS=$PER_CLASS_GIVEN
[ -n "$OUT_GIVEN" ] && OUT=$OUT_GIVEN
[ -n "$MAIN_ONLY" ] && SIZES=main
[ -x "$VFIT" ] || { echo "table1.sh: $VFIT not built; run scripts/build.sh" >&2; exit 1; }
start=$(date +%s)
EDGE_OPT=()
[ -n "$EDGE" ] && EDGE_OPT=(--edge-cm "$EDGE")

echo "== bodies ($PER_CLASS per class, $TEST_PER_CLASS of them test) =="
if [ ! -f "$OUT/bodies/manifest.json" ]; then
  "$VFIT" bodies --per-class "$PER_CLASS" --test-per-class "$TEST_PER_CLASS" -o "$OUT/bodies" --no-sheet -q
fi

if [ "$SIZES" = main ] && [ -z "$FIT_SIZES" ]; then
  GARMENTS=("tshirt XL" "dress M")
else
  GARMENTS=("tshirt XL" "dress M" "tshirt S" "tshirt M" "tshirt L" "dress S" "dress L" "dress XL")
fi
# Where garment $1's drapes start: TRANSFER=(--transfer) for vfit dataset --transfer, empty for the
# morph; the noise floor drapes its variants the same way.
start_of() {
  TRANSFER=()
  if [ "$START" = transfer ] || { [ -z "$START" ] && [ -n "$FULL" ] && [ "$1" = tshirt ]; }; then TRANSFER=(--transfer); fi
}
RULE_ARGS=()
for gs in "${GARMENTS[@]}"; do
  set -- $gs
  g=$1; s=$2
  start_of "$g"
  echo "== drapes: $g $s${TRANSFER[0]:+ (start: the reference carried with the body)} =="
  "$VFIT" dataset --pattern "patterns/$g.json" --size "$s" --bodies "$OUT/bodies" "${EDGE_OPT[@]}" \
    "${JOBS[@]}" ${TRANSFER[@]+"${TRANSFER[@]}"} -o "$OUT/drapes/$g-$s"
  echo "== rule: $g $s =="
  # Trained again when the drapes or the vfit binary are newer than the rule.
  if [ ! -f "$OUT/rules/$g-$s.rule" ] || [ "$OUT/drapes/$g-$s/positions.npy" -nt "$OUT/rules/$g-$s.rule" ] ||
     [ "$(command -v "$VFIT" || echo "$VFIT")" -nt "$OUT/rules/$g-$s.rule" ]; then
    "$VFIT" train --drapes "$OUT/drapes/$g-$s" -o "$OUT/rules/$g-$s.rule"
  fi
  if [ "$SIZES" = all ] || [ "$gs" = "tshirt XL" ] || [ "$gs" = "dress M" ]; then
    RULE_ARGS+=(--rule "$OUT/rules/$g-$s.rule" --drapes "$OUT/drapes/$g-$s")
  fi
done
# The PBS noise floor of the two main rules (their drapes again on the test bodies nudged).
NOISE_ARGS=()
SENS=${SENS:-build/bench/bench_sensitivity}
if [ -x "$SENS" ]; then
  for gs in "tshirt XL" "dress M"; do
    set -- $gs
    start_of "$1"
    f="$OUT/noise_floor_$1-$2.json"
    if [ ! -f "$f" ] || [ "$OUT/drapes/$1-$2/positions.npy" -nt "$f" ] || [ "$SENS" -nt "$f" ]; then
      echo "== noise floor: $1 $2 =="
      # The dataset's reference and drapes are the unperturbed drapes: only the variants are draped
      # (the two rows of Table 1: x + 0.5 mm and weight + 0.005; bench_sensitivity alone adds x + 0.01 mm).
      "$SENS" --bodies "$OUT/bodies" --pattern "patterns/$1.json" --size "$2" --edge-cm "${EDGE:-0}" \
        --drapes "$OUT/drapes/$1-$2" --no-tiny-shift ${JOBS[1]:+-j "${JOBS[1]}"} ${TRANSFER[@]+"${TRANSFER[@]}"} --json "$f" | tail -1
    fi
    NOISE_ARGS+=(--noise-floor "$f")
  done
fi
echo "== Table 1 =="
"$VFIT" table1 "${RULE_ARGS[@]}" "${NOISE_ARGS[@]}" -o "$OUT"
if [ -n "$FIT_SIZES" ] || [ "$SIZES" = all ]; then
  echo "== fit report: an example shopper (160 cm, bust 84, waist 66, hips 92) =="
  for g in tshirt dress; do
    "$VFIT" fit --rules "$OUT/rules" --garment "$g" --height 1.60 --bust 84 --waist 66 --hips 92 -o "$OUT/fit-example/$g" -q
  done
  FITB=${FITB:-build/bench/bench_fit}
  if [ -x "$FITB" ]; then
    echo "== fit check: learned fit vs the PBS drapes' fit on the test bodies =="
    for g in tshirt dress; do
      "$FITB" --rules "$OUT/rules" --drapes "$OUT/drapes" --garment "$g" --json "$OUT/fit_check_$g.json" | tail -4
    done
  fi
fi
end=$(date +%s)
echo "table1.sh: finished in $((end - start)) s; table in $OUT/table1.md, pictures $OUT/figure3.png and $OUT/error_map_*.png"
