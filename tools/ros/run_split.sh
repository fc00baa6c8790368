#!/usr/bin/env bash
# The vision push of graphs/push_vision.pbtxt split across two processes connected through ROS 1, started by one
# command: a rosmaster on a free localhost port, graphs/split_perception.pbtxt (camera -> RoI -> CNN -> PnP) and
# graphs/split_robot.pbtxt (simulator, state estimator, MPPI, predictor), both on the WALL clock. It waits for the
# push to end, stops the perception process and the master, checks that none of them is left, and prints the
# outcome: the push's result, the pose accuracy over ROS, and the latencies.
#
# usage: tools/ros/run_split.sh [OUT_DIR] [-- extra arguments for the robot process, e.g. --set world.goal=4,2]
#   OUT_DIR (default: a new folder under /tmp) receives robot.log, perception.log, master.log and the two
#   profiles (robot_profile.json, perception_profile.json).
#   PUSHFLOW=path/to/pushflow   the binary (default: build/release/bin/pushflow)
# Exit code: the robot process's (0: the push ran to its end), 1 when something could not start.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
pushflow=${PUSHFLOW:-$root/build/release/bin/pushflow}
out=${1:-}
[[ $# -gt 0 ]] && shift
[[ ${1:-} == "--" ]] && shift
robot_args=("$@")
[[ -x $pushflow ]] || { echo "run_split: no pushflow binary at $pushflow (build it, or set PUSHFLOW)" >&2; exit 1; }
command -v rosmaster >/dev/null || { echo "run_split: rosmaster not found (install ros-core)" >&2; exit 1; }
[[ -n $out ]] || out=$(mktemp -d /tmp/pushflow_split_XXXXXX)
mkdir -p "$out"
out=$(cd "$out" && pwd)

master_pid="" perception_pid="" robot_pid=""
ros_home=$(mktemp -d /tmp/pushflow_split_ros_XXXXXX)

# Stops one process group we started: SIGINT first (pushflow drains and writes its profile), then SIGTERM, SIGKILL.
stop_group() {
  local pid=$1 first=${2:-INT}
  [[ -n $pid ]] && kill -0 "$pid" 2>/dev/null || return 0
  for sig in "$first" TERM KILL; do
    kill -"$sig" -- -"$pid" 2>/dev/null || true
    for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -0 "$pid" 2>/dev/null || break
  done
  wait "$pid" 2>/dev/null || true
}
cleanup() {
  stop_group "$robot_pid" INT
  stop_group "$perception_pid" INT
  stop_group "$master_pid" TERM
  rm -rf "$ros_home"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://127.0.0.1:$port ROS_HOME=$ros_home ROS_IP=127.0.0.1
# Each in its own process group (setsid), so that stopping it stops everything it started.
setsid rosmaster --core -p "$port" >"$out/master.log" 2>&1 &
master_pid=$!
for _ in $(seq 200); do
  (exec 3<>"/dev/tcp/127.0.0.1/$port") 2>/dev/null && break
  kill -0 "$master_pid" 2>/dev/null || { echo "run_split: rosmaster exited (see $out/master.log)" >&2; exit 1; }
  sleep 0.1
done
echo "run_split: rosmaster at $ROS_MASTER_URI (pid $master_pid)"

cd "$root"
setsid "$pushflow" run graphs/split_perception.pbtxt --profile "$out/perception_profile.json" \
  >"$out/perception.log" 2>&1 &
perception_pid=$!
# The perception process is ready once the master lists its subscribers of the camera and the prediction.
subscribed() {
  python3 - "$ROS_MASTER_URI" <<'PY'
import sys, xmlrpc.client
state = xmlrpc.client.ServerProxy(sys.argv[1]).getSystemState("/run_split")[2][1]
topics = {t for t, nodes in state if nodes}
sys.exit(0 if {"/zed/left/image_rect_color", "/pushflow/prediction"} <= topics else 1)
PY
}
for _ in $(seq 600); do
  subscribed && break
  kill -0 "$perception_pid" 2>/dev/null || { echo "run_split: the perception process exited (see $out/perception.log)" >&2; exit 1; }
  sleep 0.1
done
subscribed || { echo "run_split: the perception process did not subscribe within 60 s" >&2; exit 1; }
echo "run_split: perception process up (pid $perception_pid); starting the robot process"

set +e
setsid "$pushflow" run graphs/split_robot.pbtxt --profile "$out/robot_profile.json" "${robot_args[@]}" \
  >"$out/robot.log" 2>&1 &
robot_pid=$!
wait "$robot_pid"
robot_rc=$?
robot_pid=""
set -e
stop_group "$perception_pid" INT
perception_pid=""
stop_group "$master_pid" TERM
master_pid=""

left=$(pgrep -f "rosmaster --core -p $port" || true)
python3 - "$out" "$robot_rc" "${left:-none}" <<'PY'
import json, os, sys
out, rc, left = sys.argv[1], int(sys.argv[2]), sys.argv[3]
def load(name):
    try:
        with open(os.path.join(out, name)) as f:
            return json.load(f)
    except (OSError, ValueError):
        return {}
robot, perception = load("robot_profile.json"), load("perception_profile.json")
m = robot.get("metrics", {})
def metric(key, fmt="{:.2f}"):
    return fmt.format(m[key]) if key in m else "-"
# How old the packets of an output were on arrival at their first consumer (the executor's edge age), in ms.
def age_ms(profile, output, q):
    for e in profile.get("edges", []):
        if e.get("from") == output and "age" in e:
            return f"{e['age'][q] / 1e6:.2f}"
    return "-"
print(f"run_split: robot process exit code {rc}, end: {robot.get('end_reason', '-')}")
print(f"  push: success {metric('world.success', '{:.0f}')}, final box-to-goal distance "
      f"{metric('world.final_goal_distance_m')} m")
print(f"  vision poses over ROS: {metric('vision_in.pose_received', '{:.0f}')} received, "
      f"{metric('vision_in.pose_rejected', '{:.0f}')} rejected, "
      f"translation error {metric('vision_error.translation_error_m', '{:.4f}')} m")
print(f"  camera frame -> pose back in the robot process: p50 {age_ms(robot, 'vision_in.pose', 'p50_ns')} ms, "
      f"p99 {age_ms(robot, 'vision_in.pose', 'p99_ns')} ms")
print(f"  camera frame -> perception process (one ROS hop): p50 {age_ms(perception, 'camera.image', 'p50_ns')} ms, "
      f"p99 {age_ms(perception, 'camera.image', 'p99_ns')} ms")
for l in perception.get("latency", []):
    h = l.get("latency", l)
    print(f"  perception {l.get('from')} -> {l.get('to')}: p50 {h.get('p50_ns', 0) / 1e6:.2f} ms, "
          f"p99 {h.get('p99_ns', 0) / 1e6:.2f} ms")
print(f"  leftover processes: {left}")
print(f"  logs and profiles: {out}")
PY
exit "$robot_rc"
