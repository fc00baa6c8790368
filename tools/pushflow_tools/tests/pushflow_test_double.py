#!/usr/bin/python3
"""A test double of the pushflow CLI for the tests of the package's tools (experiment.py, soak.py, the runner and
its executors): it plays pushflow in well under a second, so that what is tested is the tools' own behaviour
(signals, children, resuming, what they write), not pushflow's.

  validate GRAPH ...                   passes (exit 0)
  inspect sim_world --markdown         lists the world's defaults soak.py reads (a markdown table)
  run GRAPH --set executor.seed=S ... --profile P
                                       writes a profile with the experiments' metrics (accuracy, world, the
                                       roi / codes / pnp nodes' compute) and one that passes every check of the
                                       soak (fault counters that add up, the fault node's edges, blind motion);
                                       accuracy.add_mm = 1 + S % 7, so that runs of other seeds differ

Environment:
  PUSHFLOW_TEST_DOUBLE_DIR         a folder: every run appends its pid to runs.txt there and writes it to run.PID
  PUSHFLOW_TEST_DOUBLE_HANG_FROM   the runs from this one (1-based, counted in runs.txt) on do not end
  PUSHFLOW_TEST_DOUBLE_HANG_SEEDS  runs of these seeds (comma-separated) do not end
  PUSHFLOW_TEST_DOUBLE_SLOW_SEEDS  runs of these seeds (comma-separated) write their pid to slow.PID and sleep
                                   PUSHFLOW_TEST_DOUBLE_SLOW_S seconds (default 3) before they write the profile
A run that does not end starts a child that ignores SIGINT and SIGTERM (and holds none of the run's output pipes),
writes "PID CHILD_PID" to hanging.PID and sleeps; SIGINT or SIGTERM ends the run (not its child) with 128 + the
signal's number, as pushflow exits (process_testing.hang).
"""

import json
import os
import sys
import time

from process_testing import hang  # this script's own folder

WORLD = {"cmd_timeout_s": 0.5, "v_max_mps": 0.5, "a_max_mps2": 1.5, "w_max_radps": 1.0, "alpha_max_radps2": 3.0,
         "pose_hz": 120}


def profile(seed):
    node = {"invocations": 10, "compute": {"count": 10, "mean_ns": 1e6, "p50_ns": 1e6, "p90_ns": 1.5e6,
                                           "p99_ns": 2e6, "max_ns": 2e6}}
    fault = {"received": 10, "dropped_random": 0, "dropped_burst": 0, "emitted": 10, "held_at_close": 0,
             "duplicated": 0, "emitted_out_of_order": 0}
    metrics = {"accuracy.estimates": 10, "accuracy.add_mm": 1.0 + seed % 7, "accuracy.roi_miou": 0.9,
               "accuracy.auc_add_thesis": 0.98, "accuracy.bop_add_recall": 0.99,
               "pred_accuracy.estimates": 10, "pred_accuracy.add_mm": 2.0 + seed % 5,
               "prediction_error.translation_error_m": 0.004, "prediction_error.rotation_error_deg": 0.5,
               "world.final_goal_distance_m": 0.5, "world.success": 1, "world.episode_duration_s": 12.0,
               "blind.blind_motion_max_s": 0.1, "blind.estimate_gap_max_s": 0.2,
               **{"fault." + k: v for k, v in fault.items()}}
    return {"end_reason": "stopped by world: trial 0 success at 5.0 s", "metrics": metrics,
            "edges": [{"from": "world.image", "to": "fault.image", "packets": 10, "drops": {}},
                      {"from": "fault.image_out", "to": "roi.image", "packets": 10, "drops": {}}],
            "nodes": [dict(node, name=name, plugin=name) for name in ("roi", "codes", "pnp")], "latency": []}


def seeds(variable):
    return {int(s) for s in os.environ.get(variable, "").split(",") if s.strip()}


def main(argv):
    verb = argv[0] if argv else ""
    if verb == "validate":
        return 0
    if verb == "inspect":
        print("| param | type | default |\n|---|---|---|")
        for name, value in WORLD.items():
            print(f"| `{name}` | double | `{value}` |")
        return 0
    if verb != "run":
        print(f"pushflow test double: no verb {verb!r}", file=sys.stderr)
        return 1
    state = os.environ.get("PUSHFLOW_TEST_DOUBLE_DIR", "")
    runs = 0
    if state:
        with open(os.path.join(state, "runs.txt"), "a") as f:
            f.write(f"{os.getpid()}\n")
        with open(os.path.join(state, f"run.{os.getpid()}"), "w") as f:
            f.write(f"{os.getpid()}\n")
        runs = len(open(os.path.join(state, "runs.txt")).read().split())
    seed = int(next(a for a in argv if a.startswith("executor.seed=")).split("=")[1])
    hang_from = int(os.environ.get("PUSHFLOW_TEST_DOUBLE_HANG_FROM", "0"))
    if (hang_from and runs >= hang_from) or seed in seeds("PUSHFLOW_TEST_DOUBLE_HANG_SEEDS"):
        hang(state)
        return 0
    if seed in seeds("PUSHFLOW_TEST_DOUBLE_SLOW_SEEDS"):
        if state:
            with open(os.path.join(state, f"slow.{os.getpid()}"), "w") as f:
                f.write(f"{os.getpid()}\n")
        time.sleep(float(os.environ.get("PUSHFLOW_TEST_DOUBLE_SLOW_S", "3")))
    with open(argv[argv.index("--profile") + 1], "w") as f:
        json.dump(profile(seed), f)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
