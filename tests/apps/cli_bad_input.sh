#!/usr/bin/env bash
# CLI bad-input suite (issue 17): runs the vfit binary on bad inputs, one case or more per kind of
# failure found by the malformed-input review (crash, hang, silently accepted, clobbered input,
# partial output, unclear message), and checks for each the exit code 1, a message naming the
# file or option and the problem, and that no output was written.
# Usage: cli_bad_input.sh VFIT SOURCE_DIR
set -u
VFIT=$1
SRC=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0 n=0

# expect NAME MESSAGE_FRAGMENT OUTPUT -- COMMAND...: exit code 1, the fragment in stderr, OUTPUT absent.
expect() {
  local name=$1 msg=$2 out=$3
  shift 4
  n=$((n + 1))
  local err rc
  err=$(timeout 60 "$@" 2>&1 >/dev/null)
  rc=$?
  if [ "$rc" -ne 1 ]; then
    echo "FAIL $name: exit $rc (expected 1): $err"; fails=$((fails + 1)); return
  fi
  if ! grep -qF -- "$msg" <<<"$err"; then
    echo "FAIL $name: message lacks \"$msg\": $err"; fails=$((fails + 1)); return
  fi
  if [ -n "$out" ] && compgen -G "$out*" >/dev/null; then
    echo "FAIL $name: left $(compgen -G "$out*" | tr '\n' ' ')"; fails=$((fails + 1)); return
  fi
  echo "ok   $name: $err" | head -c 300; echo
}

# A small body, shared by several cases.
"$VFIT" body --height 1.65 --bust 88 --waist 70 --hips 96 -o "$T/body.obj" >/dev/null || { echo "cannot make a body"; exit 1; }
cp "$SRC/patterns/dress.json" "$T/dress.json"

scene() {  # scene FILE JSON-fragment-for-cloth EXTRA
  cat >"$1" <<JSON
{"cloth": $2 $3}
JSON
}

# --- crashes (were SIGSEGV) ---
scene "$T/disc0.json" '{"type": "disc", "radius": 0}' ''
expect crash-disc-radius-0 "cloth.radius = 0: allowed" "$T/o1.ply" -- "$VFIT" sim "$T/disc0.json" -o "$T/o1.ply"
python3 - "$T/dress.json" "$T/huge_point.json" <<'PY'
import json, sys
p = json.load(open(sys.argv[1]))
panel = p["panels"][0]
name = next(iter(panel["points"]))
for size in panel["points"][name]:
    panel["points"][name][size] = [1e308, 0]
json.dump(p, open(sys.argv[2], "w"))
PY
expect crash-pattern-point-1e308 "allowed -500 to 500 cm" "$T/o2.ply" -- "$VFIT" pattern mesh "$T/huge_point.json" -o "$T/o2.ply"

# --- hangs (were unbounded) ---
scene "$T/tiny_edge.json" '{"type": "rectangle", "size": [1, 1], "edge_length": 1e-5}' ''
expect hang-tiny-edge "cloth.edge_length = 1e-05: allowed 0.001 to 1" "$T/o3.ply" -- "$VFIT" sim "$T/tiny_edge.json" -o "$T/o3.ply"
scene "$T/huge.json" '{"type": "rectangle", "size": [20, 20], "edge_length": 0.002}' ''
expect hang-huge-cloth "vertices at edge_length" "$T/o4.ply" -- "$VFIT" sim "$T/huge.json" -o "$T/o4.ply"
scene "$T/dt0.json" '{"type": "rectangle", "size": [0.3, 0.3]}' ', "dt": 0'
expect hang-dt-0 "dt = 0: allowed" "$T/o5.ply" -- "$VFIT" sim "$T/dt0.json" -o "$T/o5.ply"
python3 - "$T/dress.json" "$T/tiny_mesh.json" <<'PY'
import json, sys
p = json.load(open(sys.argv[1]))
p.setdefault("mesh", {})["edge_length_cm"] = 1e-3
json.dump(p, open(sys.argv[2], "w"))
PY
expect hang-pattern-tiny-edge "mesh.edge_length_cm = 0.001: allowed 0.2 to 20" "$T/o6.ply" -- "$VFIT" pattern mesh "$T/tiny_mesh.json" -o "$T/o6.ply"

# --- accepted as if valid ---
expect accepted-edge-cm-nan "--edge-cm: nan: not a finite number" "$T/d1" -- "$VFIT" dataset --pattern "$T/dress.json" -o "$T/d1" --edge-cm nan
expect accepted-clearance-negative "--clearance-mm: -3: allowed: 0 to 50" "$T/o7.ply" -- "$VFIT" refine --body "$T/body.obj" --garment "$T/body.obj" -o "$T/o7.ply" --clearance-mm -3
expect accepted-max-drape-nan "--max-drape-s: nan" "$T/d2" -- "$VFIT" dataset --pattern "$T/dress.json" -o "$T/d2" --max-drape-s nan
expect accepted-max-relax-nan "--max-relax-s: nan" "$T/d2" -- "$VFIT" dataset --pattern "$T/dress.json" -o "$T/d2" --max-relax-s nan
expect accepted-shard-1/2/3 "--shard: 1/2/3: expected K/N" "$T/d3" -- "$VFIT" dataset --pattern "$T/dress.json" -o "$T/d3" --shard 1/2/3
expect accepted-shard-1/2x "--shard: 1/2x: expected K/N" "$T/d4" -- "$VFIT" dataset --pattern "$T/dress.json" -o "$T/d4" --shard 1/2x
scene "$T/neg_duration.json" '{"type": "rectangle", "size": [0.3, 0.3]}' ', "duration": -1'
expect accepted-negative-duration "duration = -1: allowed" "$T/o8.ply" -- "$VFIT" sim "$T/neg_duration.json" -o "$T/o8.ply"
scene "$T/neg_friction.json" '{"type": "rectangle", "size": [0.3, 0.3]}' ', "friction": -0.5'
expect accepted-negative-friction "friction = -0.5: allowed" "$T/o9.ply" -- "$VFIT" sim "$T/neg_friction.json" -o "$T/o9.ply"
scene "$T/neg_sphere.json" '{"type": "rectangle", "size": [0.3, 0.3]}' ', "obstacles": [{"type": "sphere", "centre": [0, 0, 0], "radius": -1}]'
expect accepted-negative-sphere "obstacles[0].radius = -1: allowed" "$T/o10.ply" -- "$VFIT" sim "$T/neg_sphere.json" -o "$T/o10.ply"
scene "$T/box.json" '{"type": "rectangle", "size": [0.3, 0.3]}' ', "obstacles": [{"type": "box", "min": [1, 0, 0], "max": [0, 1, 1]}]'
expect accepted-box-min-above-max "must be below max" "$T/o11.ply" -- "$VFIT" sim "$T/box.json" -o "$T/o11.ply"
expect accepted-negative-decay "--decay: -1: allowed" "$T/r.rule" -- "$VFIT" train --drapes "$T" -o "$T/r.rule" --decay -1
expect accepted-negative-weight "--w-damping: -1: allowed: above 0" "$T/o12.ply" -- "$VFIT" refine --body "$T/body.obj" --garment "$T/body.obj" -o "$T/o12.ply" --w-damping -1

# --- clobbering an input ---
cp "$T/body.obj" "$T/keep.obj"
expect clobber-drape-onto-body "would overwrite the input" "" -- "$VFIT" drape --pattern "$T/dress.json" --body "$T/body.obj" -o "$T/body.obj"
cmp -s "$T/body.obj" "$T/keep.obj" || { echo "FAIL clobber-drape-onto-body: the body changed"; fails=$((fails + 1)); }
cp "$T/dress.json" "$T/keep.json"
expect clobber-pattern-export "would overwrite the input" "" -- "$VFIT" pattern export "$T/dress.json" --size M -o "$T/dress.json"
expect clobber-pattern-svg "would overwrite the input" "" -- "$VFIT" pattern svg "$T/dress.json" -o "$T/dress.json"
cmp -s "$T/dress.json" "$T/keep.json" || { echo "FAIL clobber-pattern: the pattern changed"; fails=$((fails + 1)); }
expect clobber-refine-garment "would overwrite the input" "" -- "$VFIT" refine --body "$T/body.obj" --garment "$T/keep.obj" -o "$T/keep.obj"

# --- partial output on failure ---
mkdir -p "$T/bodies_empty"
touch "$T/afile"
expect transfer-without-reference "--transfer: needs --from" "$T/o_tr.ply" -- "$VFIT" drape --pattern "$T/dress.json" --body "$T/body.obj" -o "$T/o_tr.ply" --transfer
expect partial-png-under-a-file "cannot create folder" "$T/o13.ply" -- "$VFIT" drape --pattern "$T/dress.json" --body "$T/body.obj" -o "$T/o13.ply" --png "$T/afile/x.png"

# --- a second run on a folder in use ---
mkdir -p "$T/locked"
"$VFIT" bodies --per-class 1 --test-per-class 0 -o "$T/bodies3" >/dev/null 2>&1
sleep 60 &
holder=$!
echo "$holder $(hostname) 0 vfit dataset" >"$T/locked/.vfit-lock"
expect locked-dataset-folder "in use by vfit dataset (process $holder" "$T/locked/garment.json" -- "$VFIT" dataset --pattern "$T/dress.json" --bodies "$T/bodies3" --edge-cm 5 -o "$T/locked"
mkdir -p "$T/locked_bodies" "$T/locked_table1"
echo "$holder $(hostname) 0 vfit bodies" >"$T/locked_bodies/.vfit-lock"
expect locked-bodies-folder "in use by vfit bodies (process $holder" "$T/locked_bodies/manifest.json" -- "$VFIT" bodies --per-class 1 --test-per-class 0 --no-sheet -q -o "$T/locked_bodies"
echo "$holder $(hostname) 0 vfit table1" >"$T/locked_table1/.vfit-lock"
expect locked-table1-folder "in use by vfit table1 (process $holder" "$T/locked_table1/table1.md" -- "$VFIT" table1 --rule "$T/none.rule" --drapes "$T/none" -o "$T/locked_table1"
kill "$holder" 2>/dev/null

# --- fields of vfit's own files, checked where they are read (FILE: FIELD = VALUE: allowed) ---
cp -r "$T/bodies3" "$T/bodies_bad"
python3 - "$T/bodies_bad/manifest.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1])); m["bodies"][0]["sliders"]["weight"] = 3; json.dump(m, open(sys.argv[1], "w"))
PY
expect manifest-slider-out-of-range "manifest.json: bodies[0].sliders.weight = 3: allowed 0 to 1" "$T/d5" -- "$VFIT" dataset --pattern "$T/dress.json" --bodies "$T/bodies_bad" --edge-cm 5 -o "$T/d5"
python3 - "$T/bodies_bad/manifest.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1])); m["bodies"][0]["sliders"]["weight"] = 0.5; m["bodies"][0]["id"] = "../escape"; json.dump(m, open(sys.argv[1], "w"))
PY
expect manifest-id-with-a-path 'bodies[0].id = "../escape": allowed letters' "$T/d6" -- "$VFIT" dataset --pattern "$T/dress.json" --bodies "$T/bodies_bad" --edge-cm 5 -o "$T/d6"
python3 - "$T/bodies_bad/manifest.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1])); m["bodies"][0]["id"] = m["bodies"][1]["id"]; json.dump(m, open(sys.argv[1], "w"))
PY
expect manifest-duplicate-id "the id is listed twice" "$T/d7" -- "$VFIT" dataset --pattern "$T/dress.json" --bodies "$T/bodies_bad" --edge-cm 5 -o "$T/d7"
cp "$T/body.obj" "$T/badjoint.obj"
python3 - "$T/body.obj.json" "$T/badjoint.obj.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1])); k = next(iter(m["joints_m"])); m["joints_m"][k] = [0, "up", 0]; json.dump(m, open(sys.argv[2], "w"))
PY
expect body-sidecar-joint-not-a-number ': not a number' "$T/o16.ply" -- "$VFIT" drape --pattern "$T/dress.json" --body "$T/badjoint.obj" --edge-cm 5 -o "$T/o16.ply"
mkdir -p "$T/fake_drapes"
echo '{"garment": "dress", "size": "M", "vertices": -5}' >"$T/fake_drapes/garment.json"
echo '{"rows": [{"id": "body_000"}]}' >"$T/fake_drapes/index.json"
echo '{"bodies": []}' >"$T/fake_drapes/summary.json"
expect dataset-vertex-count "garment.json: vertices = -5: allowed 3 to 2000000" "$T/r2.rule" -- "$VFIT" train --drapes "$T/fake_drapes" -o "$T/r2.rule"
echo '{"garment": "dress", "size": "M", "vertices": 900}' >"$T/fake_drapes/garment.json"
expect dataset-index-unknown-row 'index.json: rows[0].id = "body_000": not a body of summary.json' "$T/r3.rule" -- "$VFIT" train --drapes "$T/fake_drapes" -o "$T/r3.rule"
echo '{"bodies": [{"id": "body_000", "split": "train", "size_class": "S", "status": "great"}]}' >"$T/fake_drapes/summary.json"
expect dataset-summary-status 'summary.json: bodies[0].status = "great": allowed ok, not_at_rest' "$T/r4.rule" -- "$VFIT" train --drapes "$T/fake_drapes" -o "$T/r4.rule"
python3 - "$SRC/data/fabrics/cotton_jersey.json" "$T/bad_fabric.json" <<'PY'
import json, sys
f = json.load(open(sys.argv[1])); f["density_kg_per_m2"] = -0.2; json.dump(f, open(sys.argv[2], "w"))
PY
scene "$T/fabric_scene.json" '{"type": "rectangle", "size": [0.3, 0.3]}' ', "fabric": "'"$T/bad_fabric.json"'"'
expect fabric-negative-density "bad_fabric.json: density_kg_per_m2 = -0.2: allowed 0.001 to 10 kg/m²" "$T/o17.ply" -- "$VFIT" sim "$T/fabric_scene.json" -o "$T/o17.ply"

# --- fit reports (issue 14): a rules folder without every size, an unknown garment ---
mkdir -p "$T/rules_empty"
expect fit-missing-size "tshirt-S.rule: missing" "$T/fit1" -- "$VFIT" fit --rules "$T/rules_empty" --garment tshirt --bust 84 -o "$T/fit1"
expect fit-unknown-garment "no pattern for garment 'trousers'" "$T/fit2" -- "$VFIT" fit --rules "$T/rules_empty" --garment trousers --bust 84 -o "$T/fit2"
expect fit-output-is-a-file "must be a folder" "" -- "$VFIT" fit --rules "$T/rules_empty" --garment tshirt --bust 84 -o "$T/body.obj"

# --- unclear messages ---
scene "$T/dt_text.json" '{"type": "rectangle", "size": [0.3, 0.3]}' ', "dt": "fast"'
expect unclear-type-error 'dt = "fast": not a number' "$T/o14.ply" -- "$VFIT" sim "$T/dt_text.json" -o "$T/o14.ply"
scene "$T/size_text.json" '{"type": "rectangle", "size": "big"}' ''
expect unclear-size-not-array 'cloth.size = "big": must be [width, depth]' "$T/o15.ply" -- "$VFIT" sim "$T/size_text.json" -o "$T/o15.ply"

echo "$((n - fails)) of $n bad-input cases behave"
[ "$fails" -eq 0 ]
