#!/usr/bin/env bash
# The longer fuzz run of issue 17: SECONDS per reader (default 600) of in-process mutation
# fuzzing of the pattern, scene, mesh, rule, .npy, body-manifest and fabric readers (tests/fuzz/fuzz_readers.cpp), after
# the regression inputs. Findings are kept as /tmp/vfit-fuzz-finding-* and make it exit 1.
#   bench/fuzz.sh [SECONDS] [SEED]
set -euo pipefail
cd "$(dirname "$0")/.."
exec build/tests/fuzz_readers --seconds "${1:-600}" --seed "${2:-$(date +%s)}" --regressions tests/fuzz/regressions
