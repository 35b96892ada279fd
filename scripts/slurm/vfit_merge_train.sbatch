#!/usr/bin/env bash
# After every shard of a drape dataset: assemble positions.npy & co. (vfit dataset merge) and
# train the size's rule (vfit train) when $RULE is set. Submitted by submit.sh with
# --dependency=afterok on the drape array.
#SBATCH --job-name=vfit-merge-train
#SBATCH --cpus-per-task=2
#SBATCH --mem=4G
#SBATCH --time=01:00:00
set -euo pipefail
"$VFIT" dataset merge "$OUT" -o "$OUT"
if [ -n "${RULE:-}" ]; then
  "$VFIT" train --drapes "$OUT" -o "$RULE"
fi
