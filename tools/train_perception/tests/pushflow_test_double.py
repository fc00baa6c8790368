#!/usr/bin/python3
"""A stand-in for the tools make_training_data.py and evaluate.py run, in their tests: linked into a fake build
folder as bin/pushflow, bin/pushflow-code-labels and bin/pushflow-pose-metrics, it plays the one its name says, in
well under a second, so that the scripts' own behaviour (checks, exit codes, what they leave) is what is tested.

  pushflow run GRAPH --set bop.output_dir=DIR ...   writes a dataset's skeleton into DIR (camera.json, train/, test/)
  pushflow run GRAPH --set accuracy.results_csv=C --profile P ...   writes C and a profile with node times
  pushflow-code-labels --dataset DIR                writes DIR/train/000000/code/
  pushflow-pose-metrics ...                         prints a table row

Environment:
  PUSHFLOW_TEST_DOUBLE_LOG   a file every call appends its command line to
  PUSHFLOW_TEST_DOUBLE_FAIL  the tool's name (pushflow, pushflow-code-labels, ...): it prints five lines of error to
                             stderr, the last "error: the last line", and exits 2
"""

import json
import os
import sys


def setting(argv, key):
    return next((a.split("=", 1)[1] for a in argv if a.startswith(key + "=")), None)


def main(argv):
    tool = os.path.basename(sys.argv[0])
    if os.environ.get("PUSHFLOW_TEST_DOUBLE_LOG"):
        with open(os.environ["PUSHFLOW_TEST_DOUBLE_LOG"], "a") as f:
            f.write(" ".join([tool] + argv) + "\n")
    if os.environ.get("PUSHFLOW_TEST_DOUBLE_FAIL") == tool:
        for i in range(4):
            print(f"{tool}: note {i}", file=sys.stderr)
        print("error: the last line", file=sys.stderr)
        return 2
    if tool == "pushflow" and setting(argv, "bop.output_dir"):
        out = setting(argv, "bop.output_dir")
        for split in ("train", "test"):
            os.makedirs(os.path.join(out, split, "000000", "rgb"), exist_ok=True)
        with open(os.path.join(out, "camera.json"), "w") as f:
            f.write("{}\n")
        with open(setting(argv, "driver.step_log"), "w") as f:
            f.write("t\n")
    elif tool == "pushflow":
        with open(setting(argv, "accuracy.results_csv"), "w") as f:
            f.write("scene_id,im_id,obj_id,score,R,t,time\n")
        node = {"compute": {"p50_ns": 2e6}}
        with open(argv[argv.index("--profile") + 1], "w") as f:
            json.dump({"nodes": [dict(node, name=n) for n in ("roi", "codes", "pnp")]}, f)
    elif tool == "pushflow-code-labels":
        os.makedirs(os.path.join(argv[argv.index("--dataset") + 1], "train", "000000", "code"), exist_ok=True)
    elif tool == "pushflow-pose-metrics":
        print("    1       10        10      99.0         5.00           4.00       0.9900       1.0000          1.00")
    else:
        print(f"pushflow test double: no tool {tool}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
