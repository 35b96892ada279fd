#!/usr/bin/env bash
# The simulator's validation report (issue 13 item 5), against independent numbers: the Cusick
# drape test (ISO 9073-9 geometry) for both fabrics and the jamming knit at 12 / 6 / 5 / 4 mm edges — drape
# coefficient, folds (nodes), strain —, Peirce's cantilever (BS 3356) for both fabrics at 4 / 2 mm
# edges — the bending length the standard's rule measures on the simulated strip against the one
# the fabric's parameters imply, the heavy elastica — and the cloth-on-sphere scene (1 m sheet, 64² vertices;
# 128² too with --full) — lowest point, centre of mass, strain, penetrations, wall time, and the
# same at other step sizes — each beside issue 13's target, and friction on an incline against
# Coulomb's law. The closed-form checks (free fall, a hanging chain, a pinned sheet,
# the rolled sheet's bending energy, the cantilever against the elastica) are tests:
# `ctest --test-dir build -R "ClothSim|Static|Energies|Cantilever"`.
#
#   bench/validation.sh [-o DIR] [--full]
# Writes DIR (default out/validation/): validation.md (the report) with its sidecar
# validation.md.json (revision, date, machine, options), cusick.json, cantilever.json. About 2 minutes
# (--full: about a minute more for the 128² sheet), one thread per run.
set -euo pipefail
cd "$(dirname "$0")/.."
VFIT=${VFIT:-build/apps/vfit}
CUSICK=${CUSICK:-build/bench/bench_cusick}
SPHERE=${SPHERE:-build/bench/bench_sphere}
CANTILEVER=${CANTILEVER:-build/bench/bench_cantilever}
FRICTION=${FRICTION:-build/bench/bench_friction}
OUT=out/validation
FULL=0
. scripts/options.sh
while [ $# -gt 0 ]; do
  case "$1" in
    -o) value "$@"; OUT=$2; shift ;;
    --full) FULL=1 ;;
    -h|--help) sed -n 2,15p "$0"; exit 0 ;;
    *) echo "validation.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
[ -x "$VFIT" ] && [ -x "$CUSICK" ] && [ -x "$SPHERE" ] && [ -x "$CANTILEVER" ] && [ -x "$FRICTION" ] ||
  { echo "validation.sh: build vfit, bench_cusick, bench_cantilever, bench_sphere and bench_friction first (scripts/build.sh)" >&2; exit 1; }
mkdir -p "$OUT"
start=$(date +%s)
tmp=$(mktemp -d "$OUT/.validation.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
SIZES=(64)
[ "$FULL" = 1 ] && SIZES=(64 128)
echo "== Cusick drape test (bench_cusick) =="
"$CUSICK" --json "$tmp/cusick.json" | tee "$tmp/cusick.md"
echo "== Peirce's cantilever (bench_cantilever) =="
"$CANTILEVER" --edges-mm 4 2 --json "$tmp/cantilever.json" | tee "$tmp/cantilever.md"
echo "== friction on an incline (bench_friction) =="
"$FRICTION" | tee "$tmp/friction.md"
echo "== cloth on a sphere (bench_sphere --n ${SIZES[*]}, direct and preconditioned solves) =="
"$SPHERE" --n "${SIZES[@]}" | tee "$tmp/sphere.md"
# The same exact steps solved by CG with the factor of the matrix's sparser majorant
# (SimOptions::bending_solve): the same figures to the digits shown, another wall time.
"$SPHERE" --n "${SIZES[@]}" --bending-solve preconditioned | tail -n +3 | tee -a "$tmp/sphere.md"
echo "== cloth on a sphere, step sizes (64², direct 1/240-1/30 s; the majorant at 1/20 and 1/15 s) =="
"$SPHERE" --n 64 --dt 0.00416667 0.00833333 0.0333333 | tee "$tmp/sphere_steps.md"
"$SPHERE" --n "${SIZES[@]}" --dt 0.05 0.0666667 --bending-solve majorant | tail -n +3 | tee -a "$tmp/sphere_steps.md"
echo "== cloth on a sphere, diagonal links at 300 N/m (--shear 100, the scene before stop 41; 64², 1/60 s) =="
"$SPHERE" --n 64 --shear 100 | tee "$tmp/sphere_shear100.md"
revision=$("$VFIT" --version | head -1)
machine="$(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')"
{
  echo "# Simulator validation"
  echo
  echo "$revision, $(date -u +%Y-%m-%dT%H:%MZ), $machine; one thread per run."
  echo
  echo "## Cusick drape test (ISO 9073-9: 30 cm specimen, 18 cm support and top discs)"
  echo
  echo "Target (issue 13): each fabric within its published band (no band cited yet: the tests"
  echo "ask knit below woven, knit 15–80 %, woven 35–95 %), resolution-independent within ±0.03"
  echo "from 6 to 4 mm edges. Real fabric hangs in folds (nodes) round the rim."
  echo
  grep '^|' "$tmp/cusick.md"
  echo
  grep 'spans' "$tmp/cusick.md" | sed 's/^/- /'
  echo
  echo "## Peirce's cantilever (BS 3356 / ASTM D1388: a 25 mm strip overhanging a clamp, bending under its weight)"
  echo
  echo "Reference: the heavy elastica B·θ'' = −ρg·(l − s)·cos θ (an ODE integrated independently of the"
  echo "simulator), whose chord from the clamp edge to the tip falls 41.5° at l = 2c, c = (B/ρg)^⅓ the"
  echo "bending length the fabric's parameters imply. The standard's rule (the overhang at 41.5°, halved)"
  echo "run on the simulated strip measures the bending length the simulator gives the fabric."
  echo
  grep '^|' "$tmp/cantilever.md"
  echo
  echo "## Friction on an incline (a 6 cm knit square released on a slope, μ = 0.5, 1 s, no damping)"
  echo
  echo "Reference: Coulomb's law (it stays put while tan θ ≤ μ, else slides ½·g·(sin θ − μ·cos θ)·t²)."
  echo "The default friction is a damper μ·f_n / max(|v_t|, ε_v) lagged in the velocity of the step's"
  echo "start, so a vertex at rest breaks away by only |f_t| / (μ·f_n) in speed per step: it holds cloth"
  echo "far past the friction angle at long steps. SimOptions::coulomb_friction (--coulomb-friction,"
  echo "off by default) sticks or slides each vertex by its solved velocity (README, friction on an incline)."
  echo
  grep '^|' "$tmp/friction.md"
  echo
  echo "## Cloth on a sphere (1 m sheet 0.4 m above a 0.3 m sphere, 0.2 kg/m², 1000 N/m per link (axis and diagonal), friction 0.5, 3 s)"
  echo
  echo "Target (issue 13): strain ≤ 2 %, 0 vertices inside, wall ≤ 1 s (64²) and ≤ 4 s (128²) on one core."
  echo
  grep '^|' "$tmp/sphere.md"
  echo
  echo "The same scene at other step sizes (the 1/60 s row above for comparison). Shorter steps are the"
  echo "converged dynamics; backward Euler's numerical damping grows with the step. The sheet ends in"
  echo "another set of folds at each step size (the lowest point is a fold's or a corner's), and the"
  echo "largest strains sit on the ridges that hold the folds off the sphere (bench_sphere --worst N):"
  echo "the strain target is met at 1/120 s and longer steps only; the time targets by the majorant at"
  echo "1/20 and 1/15 s (README, cloth on a sphere)."
  echo
  grep '^|' "$tmp/sphere_steps.md"
  echo
  echo "With the diagonal links at 300 N/m (--shear 100), the scene as run before stop 41:"
  echo
  grep '^|' "$tmp/sphere_shear100.md"
} > "$tmp/validation.md"
"${PY:-/usr/bin/python3}" - "$tmp/validation.md.json" "$revision" "$FULL" <<'PY'
import json, sys, datetime
out, revision, full = sys.argv[1], sys.argv[2], sys.argv[3] == "1"
json.dump({"files": ["validation.md", "cusick.json", "cantilever.json"], "vfit": revision, "created": datetime.datetime.utcnow().isoformat() + "Z",
           "cusick": {"scenes": ["sim/scenes/cusick_knit.json", "sim/scenes/cusick_knit_jamming.json", "sim/scenes/cusick_woven.json"], "edges_mm": [12, 6, 5, 4]},
           "cantilever": {"fabrics": ["cotton_jersey", "woven_cotton_poly"], "edges_mm": [4, 2], "width_mm": 25, "clamp_mm": 20},
           "sphere": {"grids": [64, 128] if full else [64], "dt_s": 1 / 60, "duration_s": 3.0, "bending_solves": ["direct", "preconditioned"],
                      "shear_N_per_m": 1500, "link_stiffness_N_per_m": 1000,
                      "step_study": {"grid": 64, "direct_dt_s": [1 / 240, 1 / 120, 1 / 30], "majorant_dt_s": [1 / 20, 1 / 15], "majorant_grids": [64, 128] if full else [64]},
                      "comparison": {"shear_N_per_m": 100, "diagonal_link_N_per_m": 300, "grid": 64, "dt_s": 1 / 60}},
           "friction": {"mu": 0.5, "slopes_deg": [20, 35, 45], "dt_s": [1 / 240, 1 / 60, 1 / 30, 0.1], "duration_s": 1.0}}, open(out, "w"), indent=1)
PY
mv "$tmp/cusick.json" "$OUT/cusick.json"
mv "$tmp/cantilever.json" "$OUT/cantilever.json"
mv "$tmp/validation.md.json" "$OUT/validation.md.json"
mv "$tmp/validation.md" "$OUT/validation.md"
echo "validation.sh: wrote $OUT/validation.md in $(( $(date +%s) - start )) s"
