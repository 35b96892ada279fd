#!/usr/bin/env bash
# One shard of a drape dataset: Slurm array task K of N drapes bodies K, K+N, K+2N, … into $OUT
# (vfit dataset --shard K/N; a killed task resubmitted resumes: finished drapes are kept).
# Submitted by submit.sh, which exports VFIT, PATTERN, SIZE, BODIES, OUT, SHARDS and EDGE_CM.
#SBATCH --job-name=vfit-drape
#SBATCH --cpus-per-task=2
#SBATCH --mem-per-cpu=1G
#SBATCH --time=04:00:00
set -euo pipefail
edge=()
[ -n "${EDGE_CM:-}" ] && edge=(--edge-cm "$EDGE_CM")
exec "$VFIT" dataset --pattern "$PATTERN" --size "$SIZE" --bodies "$BODIES" "${edge[@]}" \
  --shard "$SLURM_ARRAY_TASK_ID/$SHARDS" -j "${SLURM_CPUS_PER_TASK:-1}" -o "$OUT" -q
