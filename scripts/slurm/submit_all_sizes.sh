#!/usr/bin/env bash
# Every size of a garment (its pattern's sizes) on a body dataset: one drape array and one
# merge-and-train job per size (submit.sh), rules into RULES/<garment>-<size>.rule.
#
#   scripts/slurm/submit_all_sizes.sh GARMENT BODIES DRAPES_DIR RULES_DIR SHARDS [--edge-cm E] [-- SBATCH OPTIONS]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
[ $# -ge 5 ] || { sed -n 2,6p "$0"; exit 2; }
G=$1 BODIES=$2 DRAPES=$3 RULES=$4 SHARDS=$5
shift 5
pattern="$here/../../patterns/$G.json"
[ -f "$pattern" ] || { echo "submit_all_sizes.sh: no pattern $pattern" >&2; exit 1; }
sizes=$(/usr/bin/python3 -c 'import json, sys; print(" ".join(json.load(open(sys.argv[1]))["sizes"]))' "$pattern")
for s in $sizes; do
  echo "== $G $s"
  bash "$here/submit.sh" --pattern "$pattern" --size "$s" --bodies "$BODIES" -o "$DRAPES/$G-$s" --shards "$SHARDS" \
    --rule "$RULES/$G-$s.rule" "$@"
done
