#!/usr/bin/python3
"""End-to-end check of the experiment runners: each one at its hidden --tiny size, then its files and their content.

  run_tiny.py [--pushflow BIN] [--out DIR] [NAME...]
"""

import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))         # tools/pushflow_tools/tests
TOOLS = os.path.dirname(os.path.dirname(HERE))
EXPERIMENT = os.path.join(TOOLS, "experiments", "experiment.py")
REPO = os.path.dirname(TOOLS)
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
FIGURES = {
    "roi": ["figure7_overlays.png", "roi_summary.png"],
    "ransac": ["figure8_ransac.png"],
    "init_guess": ["figure9_init_guess.png"],
    "pushing": ["figure5_trajectories.png"],
    "latency": ["latency_nodes.png"],
}
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print(f"  FAIL {what}", flush=True)


def finite(x, lo=-math.inf, hi=math.inf):
    return isinstance(x, (int, float)) and math.isfinite(x) and lo <= x <= hi


def check_common(name, out, res):
    md = open(os.path.join(out, "table.md")).read()
    check(md.startswith("# ") and "| " in md, f"{name}: table.md has a title and a table")
    check("seeds" in md, f"{name}: table.md names the seeds")
    check(res.get("experiment") == name and res.get("size") == "tiny", f"{name}: results.json names itself")
    check(finite(res.get("runtime_s"), 0), f"{name}: results.json has the runtime")
    for fig in FIGURES[name]:
        p = os.path.join(out, fig)
        ok = os.path.isfile(p) and os.path.getsize(p) > 2000
        check(ok and open(p, "rb").read(8) == PNG_MAGIC, f"{name}: {fig} is a PNG")
        check(fig in res.get("figures", []), f"{name}: results.json lists {fig}")
    return md


def check_roi(out, res):
    s = res["summary"]
    check(set(s) == {"detector", "optitrack", "ours"}, "roi: three sources")
    for src, v in s.items():
        check(finite(v["add_mm"], 0, 200), f"roi: {src} ADD {v['add_mm']} mm is sane")
        check(finite(v["roi_miou"], 0, 1), f"roi: {src} mIoU in [0, 1]")
        check(finite(v["auc_add_thesis"], 0, 1) and finite(v["bop_add_recall"], 0, 1), f"roi: {src} AUCs in [0, 1]")
        check(finite(v["pose_ms"], 0, 1000) and v["estimates"] > 0, f"roi: {src} posed frames and was timed")
    check(abs(s["optitrack"]["roi_miou"] - 1.0) < 1e-6, "roi: the true-pose RoI has mIoU 1")
    check(res["driving_identical_across_sources"], "roi: the driving is identical across sources")


def check_sweep(name, res, n_series):
    pts = res["points"]
    check(len(pts) == 2 * n_series, f"{name}: {2 * n_series} sweep points")
    for k, v in pts.items():
        check(finite(v["estimate_add_mm"], 0, 500), f"{name}: {k} estimate ADD sane")
        check(finite(v["prediction_add_mm"], 0, 1000), f"{name}: {k} prediction ADD sane")
        check(finite(v["estimator_ms"], 0, 1000), f"{name}: {k} estimator timed")


def check_pushing(out, res):
    s = res["summary"]
    for key in ("mocap/5,0", "mocap/4,2", "vision/5,0", "vision/4,2", "mocap/both", "vision/both"):
        check(key in s, f"pushing: row {key}")
    for key, v in s.items():
        check(sum(v["ends"].values()) == v["n"], f"pushing: {key} end reasons add up")
        check(finite(v["success_rate"], 0, 1), f"pushing: {key} success rate in [0, 1]")
        check(finite(v["accuracy_mean_m"], 0, 20), f"pushing: {key} accuracy sane")
    for t in res["trials"]:
        d = os.path.join(out, "trials", f"{t['tags']['config']}_{t['goal'].replace(',', '_')}_{t['seed']}")
        lines = open(os.path.join(d, "trajectory.csv")).read().splitlines() if os.path.isdir(d) else []
        check(len(lines) > 10 and lines[0].startswith("t_s,robot_x_m"), f"pushing: {d} has its path CSV")
    for f in res["failed"]:
        check(f["replay"].startswith("build/release/bin/pushflow run graphs/experiment_pushing_"),
              "pushing: a failed trial has its replay command")


def check_latency(out, res):
    for f in ("profile.json", "trace.json", "profile_table.txt"):
        check(os.path.isfile(os.path.join(out, f)) and os.path.getsize(os.path.join(out, f)) > 100,
              f"latency: {f} written")
    json.load(open(os.path.join(out, "trace.json")))
    names = {n["node"] for n in res["nodes"]}
    check({"world", "roi", "codes", "pnp", "mppi"} <= names, f"latency: the loop's nodes are profiled ({names})")
    check(all(finite(n["p50"], 0) and n["p99"] >= n["p50"] for n in res["nodes"]), "latency: p50 <= p99")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--pushflow", default=os.path.join(REPO, "build", "release", "bin", "pushflow"))
    p.add_argument("--out", default="/tmp/experiments_tiny")
    p.add_argument("names", nargs="*", default=list(FIGURES))
    a = p.parse_args()

    r = subprocess.run([sys.executable, EXPERIMENT, "nonsense"], capture_output=True, text=True)
    check(r.returncode == 1, "a bad NAME exits 1")
    r = subprocess.run([sys.executable, EXPERIMENT, "roi", "--pushflow", "/nonexistent"], capture_output=True,
                       text=True)
    check(r.returncode == 1, "a missing --pushflow exits 1")
    # A pushflow that fails: every run is listed in table.md with its command and its error, and the sweep exits 3.
    os.makedirs(a.out, exist_ok=True)
    failing = os.path.join(a.out, "failing_pushflow.sh")
    with open(failing, "w") as f:
        f.write("#!/bin/sh\necho 'graph error: for the test' >&2\nexit 2\n")
    os.chmod(failing, 0o755)
    failing_out = os.path.join(a.out, "failing")
    shutil.rmtree(failing_out, ignore_errors=True)  # else the runs of an earlier check are taken as done
    r = subprocess.run([sys.executable, EXPERIMENT, "pushing", "--tiny", "--pushflow", failing,
                        "--out", failing_out], capture_output=True, text=True)
    table = open(os.path.join(failing_out, "table.md")).read() if os.path.isfile(
        os.path.join(failing_out, "table.md")) else ""
    check(r.returncode == 3 and "4 run(s) failed" in r.stderr and table.count("graph error: for the test") == 4,
          f"failing runs are listed in table.md and exit 3 (exit {r.returncode}, stderr tail: {r.stderr[-500:]})")
    for name in a.names:
        out = os.path.join(a.out, name)
        shutil.rmtree(out, ignore_errors=True)  # a folder with results would only be resumed
        t0 = time.monotonic()
        r = subprocess.run([sys.executable, EXPERIMENT, name, "--tiny", "--pushflow", a.pushflow, "--out", out],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        print(f"{name}: exit {r.returncode} in {time.monotonic() - t0:.0f} s", flush=True)
        check(r.returncode == 0, f"{name}: exit 0 (stderr tail: {r.stderr[-1500:]})")
        if r.returncode != 0:
            continue
        check("| " in r.stdout, f"{name}: prints its table")
        check(r.stderr.count(f"[{name} ") >= 1 and "ETA" in r.stderr, f"{name}: one progress line per run")
        res = json.load(open(os.path.join(out, "results.json")))
        check_common(name, out, res)
        {"roi": lambda: check_roi(out, res),
         "ransac": lambda: check_sweep(name, res, 1),
         "init_guess": lambda: check_sweep(name, res, 4),
         "pushing": lambda: check_pushing(out, res),
         "latency": lambda: check_latency(out, res)}[name]()
    print("FAILED:\n  " + "\n  ".join(failures) if failures else "all experiment runners OK")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
