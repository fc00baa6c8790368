"""How a sweep scales with the executor, on this machine: one experiment (default `pushing`, 40 runs in the SIM clock
with nothing charged, so its results do not depend on the load) run to its end on each executor in turn, each into
a fresh folder, and a table of the wall times against `local --jobs 1` measured in the same command.

  scaling.py [--experiment NAME] [--out DIR] [--pushflow BIN]

Executors: local --jobs 1, dask --workers 1, local --jobs 2, dask --workers 2. The Dask overhead of a run is the
difference of the wall time to local's with as many runs at once, per run and against a run's mean wall time: of the
whole command (the Dask LocalCluster's start, a second or so, is in it) and of running the runs alone. The per-trial
results (end reason and metrics) of every executor are compared with local --jobs 1's: the table says whether they
are identical.

exit codes: 0 ok, 1 bad command line, 3 a sweep failed, 4 the executors' results differ
"""

import argparse
import json
import os
import shutil
import subprocess
import sys
import time

from .. import paths
from ..cli import EXIT_OK, EXIT_RUN_FAILED, Parser
from ..report import fmt_duration, git_commit, markdown_table

EXIT_DIFFER = 4
EXECUTORS = (("local --jobs 1", ["--executor", "local", "--jobs", "1"], 1),
             ("dask --workers 1", ["--executor", "dask", "--workers", "1"], 1),
             ("local --jobs 2", ["--executor", "local", "--jobs", "2"], 2),
             ("dask --workers 2", ["--executor", "dask", "--workers", "2"], 2))
EXPERIMENT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "main.py")


def per_trial(results):
    """What must not depend on the executor: each trial's end and metrics."""
    return [(t["label"], t["seed"], t["end_reason"], t["metrics"]) for t in results["trials"]]


def main(argv=None):
    p = Parser(prog="scaling.py", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--experiment", default="pushing", help="the experiment to run (default pushing)")
    p.add_argument("--full", action="store_true", help="its --full size")
    p.add_argument("--out", metavar="DIR", default=os.path.join(paths.OUTPUT_DIR, "scaling"),
                   help="output folder (default experiments_output/scaling); each executor's sweep goes below it")
    p.add_argument("--pushflow", metavar="BIN", default=paths.DEFAULT_PUSHFLOW)
    args = p.parse_args(argv)
    out = os.path.abspath(args.out)
    rows, base, reference, records = [], {}, None, []
    identical_all = True
    for name, flags, at_once in EXECUTORS:
        sweep_dir = os.path.join(out, name.replace(" --", "_").replace(" ", ""))
        shutil.rmtree(sweep_dir, ignore_errors=True)
        cmd = [sys.executable, "-m", "pushflow_tools.experiments.main", args.experiment, "--out", sweep_dir,
               "--pushflow", args.pushflow] + (["--full"] if args.full else []) + flags
        print(f"scaling.py: {name}: {args.experiment} -> {sweep_dir}", file=sys.stderr, flush=True)
        start = time.monotonic()
        r = subprocess.run(cmd, cwd=os.path.dirname(os.path.dirname(os.path.dirname(EXPERIMENT))),
                           stdout=subprocess.DEVNULL)
        wall = time.monotonic() - start
        if r.returncode != 0:
            print(f"scaling.py: {name} failed (exit {r.returncode}): {' '.join(cmd)}", file=sys.stderr)
            return EXIT_RUN_FAILED
        with open(os.path.join(sweep_dir, "results.json")) as f:
            results = json.load(f)
        trials = per_trial(results)
        run_wall = [t["wall_s"] for t in results["trials"]]
        runs_s = results["runtime_s"]  # from the first run's start: without Python's and the cluster's start
        if reference is None:
            reference = trials
        identical = trials == reference
        identical_all &= identical
        base.setdefault(at_once, (wall, runs_s))
        n = len(trials)
        mean_run = sum(run_wall) / n

        def overhead(total, local_total):
            per_run = (total - local_total) / n
            return f"{per_run * 1000:+.0f} ms ({100 * per_run / mean_run:+.1f}%)"
        local = name.startswith("local")
        rows.append([name, n, fmt_duration(wall), f"{wall:.1f}", f"{runs_s:.1f}", f"{base[1][0] / wall:.2f}x",
                     f"{mean_run:.2f}", "-" if local else overhead(wall, base[at_once][0]),
                     "-" if local else overhead(runs_s, base[at_once][1]), "yes" if identical else "NO"])
        records.append({"executor": name, "runs": n, "wall_s": round(wall, 2), "runs_wall_s": runs_s,
                        "mean_run_wall_s": round(mean_run, 3), "identical_to_local_jobs_1": identical})
    header = ["executor", "runs", "wall (min:s)", "wall (s)", "of it running the runs (s)",
              "speed-up over local --jobs 1", "mean run wall (s)",
              "Dask overhead per run (whole command), against local with as many at once",
              "Dask overhead per run (running the runs)", "per-trial results identical"]
    md = (f"# Scaling of one sweep: `{args.experiment}{' --full' if args.full else ''}` on this machine\n\n"
          f"`tools/experiments/scaling.py --experiment {args.experiment}{' --full' if args.full else ''}` on "
          f"{os.cpu_count()} CPUs, commit {git_commit()}, {time.strftime('%Y-%m-%d %H:%M')}. Wall: the whole "
          "command, the Dask LocalCluster's start included.\n\n" + markdown_table(header, rows) + "\n")
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "table.md"), "w") as f:
        f.write(md)
    with open(os.path.join(out, "results.json"), "w") as f:
        json.dump({"experiment": args.experiment, "full": args.full, "sweeps": records}, f, indent=1)
    print(md)
    return EXIT_OK if identical_all else EXIT_DIFFER
