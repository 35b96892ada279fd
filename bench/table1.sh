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
# The reduced run drapes and trains its sizes two at a time (STREAMS=N to change; one drape each,
# the longest first, a line per finished size, the vfit logs in OUT/logs/); the full run one size
# at a time, -j N drapes at a time (default: one per core).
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
    -h|--help) sed -n 2,27p "$0"; exit 0 ;;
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
# Each stage's wall time, printed at the end.
STAGES=()
stage_from=$start
stage_done() {  # $1: the stage that just ended
  local now
  now=$(date +%s)
  STAGES+=("$1 $((now - stage_from)) s")
  stage_from=$now
}
EDGE_OPT=()
[ -n "$EDGE" ] && EDGE_OPT=(--edge-cm "$EDGE")

echo "== bodies ($PER_CLASS per class, $TEST_PER_CLASS of them test) =="
if [ ! -f "$OUT/bodies/manifest.json" ]; then
  "$VFIT" bodies --per-class "$PER_CLASS" --test-per-class "$TEST_PER_CLASS" -o "$OUT/bodies" --no-sheet -q
fi
stage_done bodies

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
  if [ "$SIZES" = all ] || [ "$gs" = "tshirt XL" ] || [ "$gs" = "dress M" ]; then
    RULE_ARGS+=(--rule "$OUT/rules/$1-$2.rule" --drapes "$OUT/drapes/$1-$2")
  fi
done
# One garment size: its drapes (vfit dataset with the options after the first two), then its rule.
drape_and_train() {
  local g=$1 s=$2
  shift 2
  start_of "$g"
  "$VFIT" dataset --pattern "patterns/$g.json" --size "$s" --bodies "$OUT/bodies" "${EDGE_OPT[@]}" \
    "$@" ${TRANSFER[@]+"${TRANSFER[@]}"} -o "$OUT/drapes/$g-$s"
  # Trained again when the drapes or the vfit binary are newer than the rule.
  if [ ! -f "$OUT/rules/$g-$s.rule" ] || [ "$OUT/drapes/$g-$s/positions.npy" -nt "$OUT/rules/$g-$s.rule" ] ||
     [ "$(command -v "$VFIT" || echo "$VFIT")" -nt "$OUT/rules/$g-$s.rule" ]; then
    echo "== rule: $g $s =="
    "$VFIT" train --drapes "$OUT/drapes/$g-$s" -o "$OUT/rules/$g-$s.rule"
  fi
}
# Sizes in streams: the reduced run's sizes are short (20-40 s of drapes each), so a size's
# reference drape, its last drape and its training would leave a core idle; it runs STREAMS sizes
# at a time instead, one drape each (logs in $OUT/logs/), the longest first. The full run's sizes
# take minutes each and run one after the other, their drapes -j N at a time.
SLOTS=${JOBS[1]:-$(nproc)}
STREAMS=${STREAMS:-$([ -z "$FULL" ] && echo "$SLOTS" || echo 1)}
if [ "$STREAMS" -gt 1 ]; then
  mkdir -p "$OUT/logs"
  ORDER=()
  for gs in "dress XL" "tshirt XL" "dress L" "tshirt L" "dress M" "dress S" "tshirt M" "tshirt S"; do
    for h in "${GARMENTS[@]}"; do [ "$h" = "$gs" ] && ORDER+=("$gs"); done
  done
  echo "== drapes and rules: ${#ORDER[@]} sizes, $STREAMS at a time (logs in $OUT/logs/) =="
  declare -A PID_OF=()
  finish_one() {  # waits for any stream, reports it, and stops everything if it failed
    local pid rc=0
    wait -n -p pid || rc=$?
    local gs=${PID_OF[$pid]}
    unset "PID_OF[$pid]"
    set -- $gs
    if [ "$rc" -ne 0 ]; then
      echo "table1.sh: $gs failed (exit $rc); its log: $OUT/logs/$1-$2.log" >&2
      tail -5 "$OUT/logs/$1-$2.log" >&2
      for p in "${!PID_OF[@]}"; do pkill -P "$p" 2>/dev/null || true; kill "$p" 2>/dev/null || true; done
      exit "$rc"
    fi
    echo "   $gs: $(grep -E 'drapes usable' "$OUT/logs/$1-$2.log" | tail -1), in $(($(date +%s) - ${START_OF[$gs]})) s"
  }
  declare -A START_OF=()
  for gs in "${ORDER[@]}"; do
    [ "${#PID_OF[@]}" -ge "$STREAMS" ] && finish_one
    set -- $gs
    START_OF[$gs]=$(date +%s)
    drape_and_train "$1" "$2" -j 1 -q > "$OUT/logs/$1-$2.log" 2>&1 &
    PID_OF[$!]=$gs
  done
  while [ "${#PID_OF[@]}" -gt 0 ]; do finish_one; done
else
  for gs in "${GARMENTS[@]}"; do
    set -- $gs
    start_of "$1"
    echo "== drapes: $1 $2${TRANSFER[0]:+ (start: the reference carried with the body)} =="
    drape_and_train "$1" "$2" "${JOBS[@]}"
  done
fi
stage_done "drapes and rules"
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
  stage_done "noise floors"
fi
echo "== Table 1 =="
"$VFIT" table1 "${RULE_ARGS[@]}" "${NOISE_ARGS[@]}" -o "$OUT"
stage_done "Table 1"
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
  stage_done "fit reports and check"
fi
end=$(date +%s)
summary=$(IFS=,; echo "${STAGES[*]}")
echo "table1.sh: finished in $((end - start)) s (${summary//,/; }); table in $OUT/table1.md, pictures $OUT/figure3.png and $OUT/error_map_*.png"
