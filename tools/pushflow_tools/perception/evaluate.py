"""pushflow-evaluate-perception: pose accuracy of an estimator graph on a BOP split, as a table; optionally swept
over a setting. For every setting it runs the graph (default graphs/eval_bop_zebrapose.pbtxt: RoI from the
ground-truth box, zebrapose, PnP with 150 iterations), writes a BOP results CSV, scores it with
pushflow-pose-metrics --split and takes the per-node time medians from the run's profile.

    /usr/bin/python3 tools/train_perception/evaluate.py --dataset data/perception
    /usr/bin/python3 tools/train_perception/evaluate.py --dataset data/tune --sweep pnp.threshold_px=2,4,6,8
    /usr/bin/python3 tools/train_perception/evaluate.py --dataset data/perception \\
        --graph graphs/eval_bop_cnn_detector.pbtxt --set codes.model=plugins/loop/zebrapose/assets/zebrapose_small.model.pbtxt

A run that fails is reported with its command and the last lines of its error output. Exit codes: 0 ok, 1 bad
arguments (a --json that cannot be written too, checked before the runs), 2 a run failed.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

from pushflow_tools.perception.cli import EXIT_OK, EXIT_STEP_FAILED, ROOT, Parser

STDERR_LINES = 12  # of a failed run's error output, in its report


class StepFailed(Exception):
    """A run or its scoring failed; the message says which and why."""


def last_lines(text):
    return "\n".join(text.strip().splitlines()[-STDERR_LINES:])


def run_once(args, settings, work):
    bin_dir = os.path.join(args.build_dir, "bin")
    csv = os.path.join(work, "results.csv")
    profile = os.path.join(work, "profile.json")
    command = [os.path.join(bin_dir, "pushflow"), "run", args.graph, "--quiet", "--profile", profile,
               "--set", f"player.dataset_dir={args.dataset}", "--set", f"player.split={args.split}",
               "--set", f"accuracy.results_csv={csv}"]
    if args.max_images:
        command += ["--set", f"player.max_images={args.max_images}"]
    for s in settings:
        command += ["--set", s]
    run = subprocess.run(command, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if run.returncode != 0:
        raise StepFailed(f"the run failed (exit {run.returncode}): {' '.join(command)}\n{last_lines(run.stderr)}")
    metrics = subprocess.run(
        [os.path.join(bin_dir, "pushflow-pose-metrics"), "--results", csv, "--split",
         os.path.join(args.dataset, args.split), "--model", os.path.join(args.dataset, "models", "obj_000001.ply"),
         "--models-info", os.path.join(args.dataset, "models", "models_info.json")],
        cwd=ROOT, capture_output=True, text=True)
    if metrics.returncode != 0:
        raise StepFailed(f"pushflow-pose-metrics failed (exit {metrics.returncode}):\n{last_lines(metrics.stderr)}")
    row = None
    for line in metrics.stdout.splitlines():
        fields = line.split()
        if len(fields) == 9 and fields[0].isdigit():
            row = fields
    if row is None:
        raise StepFailed(f"no table row in pushflow-pose-metrics' output:\n{last_lines(metrics.stdout)}")
    with open(profile) as f:
        nodes = {n["name"]: n for n in json.load(f)["nodes"]}
    times = {name: 1e-6 * nodes[name]["compute"]["p50_ns"] for name in ("roi", "codes", "pnp") if name in nodes}
    return {"targets": int(row[1]), "estimated": int(row[2]), "add_mean_mm": float(row[4]),
            "add_median_mm": float(row[5]), "auc_add": float(row[6]), "recall_01d": float(row[7]), "times": times}


def check_json(p, path):
    """Refuses a --json the rows could not be written to, before the runs."""
    if os.path.isdir(path):
        p.error(f"--json {path} is a folder: name the file to write")
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        p.error(f"--json {path}: its folder {folder} does not exist")
    if not os.access(path if os.path.exists(path) else folder, os.W_OK):
        p.error(f"--json {path}: not writable")


def main(argv=None):
    p = Parser(prog="pushflow-evaluate-perception", description=__doc__,
               formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--dataset", required=True)
    p.add_argument("--split", default="test")
    p.add_argument("--graph", default=os.path.join(ROOT, "graphs", "eval_bop_zebrapose.pbtxt"))
    p.add_argument("--set", action="append", default=[], metavar="NODE.PARAM=VALUE", help="setting of every run")
    p.add_argument("--sweep", default="", metavar="NODE.PARAM=V1,V2,...", help="one run per value")
    p.add_argument("--max-images", type=int, default=0, help="at most this many images of the split (0: all)")
    p.add_argument("--build-dir", default=os.path.join(ROOT, "build", "release"))
    p.add_argument("--json", default="", metavar="FILE", help="also write the rows as JSON")
    args = p.parse_args(argv)
    if args.max_images < 0:
        p.error("--max-images must be 0 (all) or more")
    if args.json:
        check_json(p, args.json)
    args.dataset = os.path.abspath(args.dataset)
    if not os.path.isdir(os.path.join(args.dataset, args.split)):
        p.error(f"no split '{args.split}' in '{args.dataset}'")
    sweeps = [[]]
    if args.sweep:
        m = re.fullmatch(r"([\w.]+)=(.+)", args.sweep)
        if not m:
            p.error("--sweep must look like node.param=v1,v2,...")
        sweeps = [[f"{m.group(1)}={v}"] for v in m.group(2).split(",")]
    rows = []
    print(f"{'setting':32} {'estimated':>10} {'ADD mean mm':>12} {'ADD median mm':>14} {'AUC ADD':>8} "
          f"{'recall 0.1d':>11}  node p50 ms")
    for sweep in sweeps:
        with tempfile.TemporaryDirectory() as work:
            try:
                r = run_once(args, args.set + sweep, work)
            except StepFailed as e:
                print(f"pushflow-evaluate-perception: {e}", file=sys.stderr)
                return EXIT_STEP_FAILED
        r["setting"] = " ".join(sweep) or "(graph as is)"
        rows.append(r)
        times = ", ".join(f"{k} {v:.2f}" for k, v in r["times"].items() if v is not None)
        print(f"{r['setting']:32} {r['estimated']:>5}/{r['targets']:<4} {r['add_mean_mm']:12.2f} "
              f"{r['add_median_mm']:14.2f} {r['auc_add']:8.4f} {r['recall_01d']:11.4f}  {times}", flush=True)
    if args.json:
        try:
            with open(args.json, "w") as f:
                json.dump({"dataset": args.dataset, "split": args.split, "graph": args.graph, "settings": args.set,
                           "rows": rows}, f, indent=1)
        except OSError as e:
            print(f"pushflow-evaluate-perception: cannot write --json {args.json}: {e.strerror}", file=sys.stderr)
            return EXIT_STEP_FAILED
    return EXIT_OK

