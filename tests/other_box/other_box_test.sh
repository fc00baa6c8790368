#!/usr/bin/env bash
# A box of another size, end to end: its assets are made by the project's tools (make_box_assets draws the texture
# and writes the mesh, pushflow-surface-codes builds the code book), $PUSHFLOW_ASSETS_DIR points every plugin at
# them, and the vision loop with ground-truth codes (push_vision_ablation_gt_codes.pbtxt: RoI from the prediction,
# PnP on the new box's code book, the filter, MPPI) pushes the simulated 0.40 x 0.30 x 0.25 m box to the goal.
#   other_box_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
source=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$build/bin/make_box_assets" "$work" --size-m 0.40,0.30,0.25
"$build/bin/pushflow-surface-codes" --mesh "$work/obj_000001.ply" --out "$work/obj_000001.pfcodes" --levels 12 \
    --points-per-class 4 --seed 1

# A lighter box (2.0-2.4 kg: the same density as the shipped 4 kg box, roughly).
PUSHFLOW_ASSETS_DIR=$work "$build/bin/pushflow" run "$source/graphs/push_vision_ablation_gt_codes.pbtxt" \
    --set world.box_mass_kg=2.0,2.4 --set executor.seed=3 --profile "$work/profile.json" > "$work/log.txt" 2>&1 || {
  cat "$work/log.txt"; echo "other_box_test: the run failed"; exit 1; }

fail() { cat "$work/log.txt"; echo "other_box_test: $1"; exit 1; }
# Every plugin that reads the object read the new one.
grep -q "object bounding box 0.400 x 0.300 x 0.250 m from $work/obj_000001.ply" "$work/log.txt" ||
  fail "the RoI did not read the new box's model"
grep -q "levels from $work/obj_000001.pfcodes, mesh $work/obj_000001.ply" "$work/log.txt" ||
  fail "the code renderer did not read the new box's code book and mesh"
python3 - "$work/profile.json" <<'PY' || fail "the push or the estimate is not good enough"
import json, sys
m = json.load(open(sys.argv[1]))["metrics"]
print({k: v for k, v in m.items() if k.startswith(("world.", "accuracy."))})
ok = m["world.success"] == 1 and m["accuracy.estimates"] > 30 and m["accuracy.add_mm"] < 40
sys.exit(0 if ok else 1)
PY
echo "other_box_test: the 0.40 x 0.30 x 0.25 m box was pushed to the goal and estimated"
