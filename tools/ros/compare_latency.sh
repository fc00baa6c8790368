#!/usr/bin/env bash
# What splitting push_vision across two processes over ROS 1 costs in latency: RUNS pushes of the single-process
# graph (graphs/push_vision.pbtxt on the WALL clock) and RUNS of the split one (tools/ros/run_split.sh), seed 1,
# goal (5, 0), one after the other, then a table of the time from a camera frame's stamp to its pose:
#   single process   world -> pnp, the profiler's end-to-end latency (the pose leaves PnP)
#   split            the pose arriving back in the robot process (the age of vision_in.pose on arrival, from the
#                    profile's edges: the image out over ROS, RoI, CNN and PnP in the perception process, the pose
#                    back over ROS), and the image's one hop into the perception process (the age of camera.image)
# Percentiles are per run; the table gives their median over the runs. WALL-clock figures depend on the machine's
# load: run it on an idle machine.
#
# usage: tools/ros/compare_latency.sh [RUNS (3)] [OUT_DIR]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
pushflow=${PUSHFLOW:-$root/build/release/bin/pushflow}
runs=${1:-3}
out=${2:-$(mktemp -d /tmp/pushflow_latency_XXXXXX)}
mkdir -p "$out"
cd "$root"
for i in $(seq "$runs"); do
  echo "compare_latency: single process, run $i of $runs" >&2
  "$pushflow" run graphs/push_vision.pbtxt --set executor.clock=WALL --quiet \
    --profile "$out/single_$i.json" > "$out/single_$i.log" 2>&1
  echo "compare_latency: two processes, run $i of $runs" >&2
  bash tools/ros/run_split.sh "$out/split_$i" > "$out/split_$i.log" 2>&1
done
python3 - "$out" "$runs" <<'PY'
import json, os, statistics, sys
out, runs = sys.argv[1], int(sys.argv[2])
def load(path):
    with open(path) as f:
        return json.load(f)
# (p50, p99) in ms of how old an output's packets were on arrival at their first consumer (the executor's edge age).
def age_ms(profile, output):
    for e in profile.get("edges", []):
        if e.get("from") == output:
            return (e["age"]["p50_ns"] / 1e6, e["age"]["p99_ns"] / 1e6)
    raise KeyError(f"no edge from {output}")
rows = {"single process: camera frame -> pose out of PnP": [], "split: camera frame -> pose back in the robot process": [],
        "split: camera frame -> image in the perception process (one hop)": []}
success = {"single": [], "split": []}
for i in range(1, runs + 1):
    single = load(os.path.join(out, f"single_{i}.json"))
    for l in single.get("latency", []):
        if l.get("from") == "world" and l.get("to") == "pnp":
            h = l.get("latency", l)
            rows["single process: camera frame -> pose out of PnP"].append((h["p50_ns"] / 1e6, h["p99_ns"] / 1e6))
    success["single"].append(single.get("metrics", {}).get("world.success", float("nan")))
    robot = load(os.path.join(out, f"split_{i}", "robot_profile.json"))
    perception = load(os.path.join(out, f"split_{i}", "perception_profile.json"))
    rows["split: camera frame -> pose back in the robot process"].append(age_ms(robot, "vision_in.pose"))
    rows["split: camera frame -> image in the perception process (one hop)"].append(age_ms(perception, "camera.image"))
    success["split"].append(robot.get("metrics", {}).get("world.success", float("nan")))
print(f"| path | p50 (ms) | p99 (ms) | runs |")
print("|---|---|---|---|")
for name, values in rows.items():
    if values:
        print(f"| {name} | {statistics.median(v[0] for v in values):.2f} | {statistics.median(v[1] for v in values):.2f} "
              f"| {len(values)} |")
print(f"pushes that succeeded: single process {sum(s == 1 for s in success['single'])}/{runs}, "
      f"split {sum(s == 1 for s in success['split'])}/{runs}; files in {out}")
PY
