#!/usr/bin/python3
"""A stand-in for the pushflow CLI in the soak's tests: `validate` passes, `inspect sim_world --markdown` lists the
world's defaults soak.py reads, and `run ... --set executor.seed=S --profile P` writes a profile that passes every
check of the soak, in well under a second, so that soak.py's own behaviour (signals, children, what it writes) is
what is tested.

Environment:
  PUSHFLOW_TEST_DOUBLE_DIR        a folder: every run writes its pid to run.PID there
  PUSHFLOW_TEST_DOUBLE_HANG_SEEDS runs of these seeds (comma-separated) do not end: each starts a child that ignores
                                  SIGINT and SIGTERM (and holds none of the run's output pipes), writes
                                  "PID CHILD_PID" to hanging.PID and sleeps; SIGINT or SIGTERM ends the run (not its
                                  child) with 128 + the signal's number, as pushflow exits
"""

import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                                "experiments", "tests"))
from process_testing import hang  # noqa: E402

WORLD = {"cmd_timeout_s": 0.5, "v_max_mps": 0.5, "a_max_mps2": 1.5, "w_max_radps": 1.0, "alpha_max_radps2": 3.0,
         "pose_hz": 120}


def profile():
    fault = {"received": 10, "dropped_random": 0, "dropped_burst": 0, "emitted": 10, "held_at_close": 0,
             "duplicated": 0, "emitted_out_of_order": 0}
    return {"end_reason": "stopped by world: trial 0 success at 5.0 s",
            "metrics": {"blind.blind_motion_max_s": 0.1, "blind.estimate_gap_max_s": 0.2, "world.success": 1,
                        **{"fault." + k: v for k, v in fault.items()}},
            "edges": [{"from": "world.image", "to": "fault.image", "packets": 10, "drops": {}},
                      {"from": "fault.image_out", "to": "roi.image", "packets": 10, "drops": {}}],
            "nodes": []}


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
    if state:
        with open(os.path.join(state, f"run.{os.getpid()}"), "w") as f:
            f.write(f"{os.getpid()}\n")
    seed = next(a for a in argv if a.startswith("executor.seed=")).split("=")[1]
    if seed in os.environ.get("PUSHFLOW_TEST_DOUBLE_HANG_SEEDS", "").split(","):
        hang(state)
        return 0
    with open(argv[argv.index("--profile") + 1], "w") as f:
        json.dump(profile(), f)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
