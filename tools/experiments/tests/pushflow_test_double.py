#!/usr/bin/python3
"""A stand-in for the pushflow CLI in the experiment runners' tests: `run ... --profile P` writes a small profile
and exits 0, in well under a second, so the runners' own behaviour (signals, what they write) is what is tested.

Environment:
  PUSHFLOW_TEST_DOUBLE_DIR        a folder: every run appends its pid to runs.txt there
  PUSHFLOW_TEST_DOUBLE_HANG_FROM  the runs from this one (1-based) on do not end: each starts a child that ignores
                                  SIGINT and SIGTERM (and holds none of the run's output pipes), writes
                                  "PID CHILD_PID" to hanging.PID and sleeps; SIGINT or SIGTERM ends the run (not
                                  its child) with 128 + the signal's number, as pushflow exits
"""

import json
import os
import sys

from process_testing import hang


def profile():
    node = {"invocations": 10, "compute": {"count": 10, "mean_ns": 1e6, "p50_ns": 1e6, "p90_ns": 1.5e6,
                                           "p99_ns": 2e6, "max_ns": 2e6}}
    return {"end_reason": "stopped by world: trial 0 success at 5.0 s",
            "metrics": {"accuracy.estimates": 10, "accuracy.add_mm": 5.0, "accuracy.roi_miou": 0.9,
                        "accuracy.auc_add_thesis": 0.98, "accuracy.bop_add_recall": 0.99,
                        "world.final_goal_distance_m": 0.5, "world.success": 1, "world.episode_duration_s": 12.0},
            "nodes": [dict(node, name=name, plugin=name) for name in ("roi", "codes", "pnp")], "latency": []}


def main(argv):
    if argv[:1] != ["run"]:
        print(f"pushflow test double: only `run` is played, not {argv[:1]}", file=sys.stderr)
        return 1
    state = os.environ.get("PUSHFLOW_TEST_DOUBLE_DIR", "")
    runs = 0
    if state:
        with open(os.path.join(state, "runs.txt"), "a") as f:
            f.write(f"{os.getpid()}\n")
        runs = len(open(os.path.join(state, "runs.txt")).read().split())
    hang_from = int(os.environ.get("PUSHFLOW_TEST_DOUBLE_HANG_FROM", "0"))
    if hang_from and runs >= hang_from:
        hang(state)
        return 0
    path = argv[argv.index("--profile") + 1]
    with open(path, "w") as f:
        json.dump(profile(), f)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
