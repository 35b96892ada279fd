#!/usr/bin/env bash
# How well defined is the PBS ground truth? (issues 12 and 14.) Every drape of a dataset is
# continued from one reference drape, made on the model's default body; a reference made on
# another body is an equally valid choice. This drapes the test bodies of a main-job folder again
# in every size of both garments, continued from a reference on --reference-body (vfit dataset
# --reference-body), and compares: per garment, the recommended sizes from those second PBS drapes
# against the first ones' and against the learned ones (bench_fit --second-drapes); for the two
# main sizes, the garment change between the two drapes of each body, split into the part shared
# by every body (learnable) and each body's own (bench_sensitivity --second-reference).
#
#   bench/reference_check.sh [--from out/table1] [--reference-body body_013] [-j 2] [-o DIR]
# --from is a bench/table1.sh output folder (its bodies/, drapes/ and rules/, 5 cm meshes);
# writes DIR (default <from>-ref-<body>/): bodies/ (the test bodies and the reference body),
# drapes/<garment>-<size>/, fit_<garment>.json, reference_<garment>-<size>.json and
# two_drapes_<garment>-<size>.png (the body whose two drapes differ most). About 3 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
VFIT=${VFIT:-build/apps/vfit}
FITB=${FITB:-build/bench/bench_fit}
SENS=${SENS:-build/bench/bench_sensitivity}
FROM=out/table1
REF=body_013
JOBS=2
OUT=
. scripts/options.sh
while [ $# -gt 0 ]; do
  case "$1" in
    --from) value "$@"; FROM=$2; shift ;;
    --reference-body) value "$@"; REF=$2; shift ;;
    -j) value "$@"; JOBS=$2; shift ;;
    -o) value "$@"; OUT=$2; shift ;;
    -h|--help) sed -n 2,15p "$0"; exit 0 ;;
    *) echo "reference_check.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
[ -n "$OUT" ] || OUT=$FROM-ref-$REF
[ -x "$VFIT" ] && [ -x "$FITB" ] && [ -x "$SENS" ] ||
  { echo "reference_check.sh: build vfit, bench_fit and bench_sensitivity first (scripts/build.sh)" >&2; exit 1; }
[ -f "$FROM/bodies/manifest.json" ] && [ -d "$FROM/drapes" ] && [ -d "$FROM/rules" ] ||
  { echo "reference_check.sh: $FROM has no bodies/, drapes/ and rules/ (run bench/table1.sh first)" >&2; exit 1; }
start=$(date +%s)
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
# The test bodies and the reference body alone, as a body dataset of their own (the same meshes
# and records), so that each second dataset is whole and assembles as usual.
if [ ! -f "$OUT/bodies/manifest.json" ]; then
  mkdir -p "$OUT/bodies"
  "$PY" - "$FROM/bodies" "$OUT/bodies" "$REF" <<'PY'
import json, os, shutil, sys
src, dst, ref = sys.argv[1], sys.argv[2], sys.argv[3]
m = json.load(open(os.path.join(src, "manifest.json")))
if not any(b["id"] == ref for b in m["bodies"]):
    sys.exit(f"reference_check.sh: no body {ref} in {src}/manifest.json")
m["bodies"] = [b for b in m["bodies"] if b["split"] == "test" or b["id"] == ref]
for b in m["bodies"]:
    for f in (b["mesh"], b["mesh"] + ".json"):
        shutil.copyfile(os.path.join(src, f), os.path.join(dst, f))
tmp = os.path.join(dst, "manifest.json.tmp")
with open(tmp, "w") as f:
    json.dump(m, f, indent=1)
os.replace(tmp, os.path.join(dst, "manifest.json"))
PY
fi
for g in tshirt dress; do
  for s in S M L XL; do
    edge=$("$PY" -c 'import json, sys; print(100 * json.load(open(sys.argv[1]))["edge_length_m"])' "$FROM/drapes/$g-$s/garment.json")
    echo "== $g $s: the test bodies continued from a reference on $REF =="
    "$VFIT" dataset --pattern "patterns/$g.json" --size "$s" --bodies "$OUT/bodies" --edge-cm "$edge" -j "$JOBS" \
      --reference-body "$REF" -o "$OUT/drapes/$g-$s" -q | grep -E "usable"
  done
done
for g in tshirt dress; do
  echo "== recommended sizes, $g =="
  "$FITB" --rules "$FROM/rules" --drapes "$FROM/drapes" --second-drapes "$OUT/drapes" --garment "$g" --split test --passes 1 \
    --json "$OUT/fit_$g.json" | grep -E "^recommended size|^second drapes"
done
for gs in "tshirt XL" "dress M"; do
  set -- $gs
  echo "== garment change between the two references' drapes, $1 $2 =="
  "$SENS" --bodies "$FROM/bodies" --pattern "patterns/$1.json" --size "$2" --edge-cm 5 --drapes "$FROM/drapes/$1-$2" \
    --second-reference "$REF" -j "$JOBS" --json "$OUT/reference_$1-$2.json" --png "$OUT/two_drapes_$1-$2.png" | tail -2
done
echo "reference_check.sh: finished in $(( $(date +%s) - start )) s; figures in $OUT/"
