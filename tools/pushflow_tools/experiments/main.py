"""Reproduce one of the thesis' experiments in simulation: run its graphs on fixed seeds, write a markdown table
(table.md), the figures behind it (results.json) and PNG plots into the output folder, and print the table.

  roi         Experiment 1, Table 3 + Figure 7: RoI from the full-frame detector, the true pose, or the prediction
  ransac      Experiment 2, Figure 8: RANSAC/PnP iterations against estimate and prediction accuracy
  init_guess  Experiment 3, Figure 9: the same with and without the prediction as PnP's initial guess
  pushing     Experiment 4, Table 4 + Figure 5: MoCap against vision feedback, 35 trials per goal with --full
  latency     the vision loop's per-node latency profile, Chrome trace and bar chart

Every run is one `pushflow run` with fixed seeds (10000.., which no tuning saw); each table row names its seeds.
Run from anywhere; graphs and models are found from the repository root (or the installed share/pushflow).

The runs execute on this machine (--executor local --jobs N) or on Dask distributed (--executor dask: a LocalCluster
of --workers N, or a running cluster by --scheduler-file / --scheduler). The results do not depend on where they ran.
Every run that ends leaves its result in OUT/runs/ and a line in the run table OUT/runs.md; the same command again
runs only the runs without a result, so an interrupted sweep goes on where it stopped. A failed run is listed with
its command and its log in table.md, and the sweep goes on (--retry-failed runs the failed ones again).

SIGINT (Ctrl-C) or SIGTERM stops the runs under way (and their processes) and writes table.md and results.json of
the runs that finished, marked as stopped.

exit codes: 0 ok, 1 bad command line, 3 a pushflow run failed (listed in table.md), 130 stopped by SIGINT, 143
stopped by SIGTERM
"""

import argparse
import os
import sys
import time

from .. import executors, paths
from ..cli import EXIT_OK, EXIT_RUN_FAILED, Parser
from ..report import stopped_text
from ..runner import Runner
from ..signals import StopSignals
from . import init_guess, latency, pushing, ransac, roi

EXPERIMENTS = {
    "roi": roi,
    "ransac": ransac,
    "init_guess": init_guess,
    "pushing": pushing,
    "latency": latency,
}


def sizes_text():
    return "\n".join(f"  {name:<11} default: {m.describe('default')}; --full: {m.describe('full')}"
                     for name, m in EXPERIMENTS.items())


def main(argv=None):
    p = Parser(prog="experiment.py", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter,
               epilog="sizes:\n" + sizes_text())
    p.add_argument("name", choices=list(EXPERIMENTS), metavar="NAME",
                   help="one of " + ", ".join(EXPERIMENTS))
    p.add_argument("--full", action="store_true", help="the thesis' size (35 trials; long: see sizes below)")
    p.add_argument("--tiny", action="store_true", help=argparse.SUPPRESS)  # the ctest's size: 1-2 runs a sweep
    p.add_argument("--out", metavar="DIR", help="output folder (default: experiments_output/NAME in the repository)")
    p.add_argument("--pushflow", metavar="BIN", default=paths.DEFAULT_PUSHFLOW,
                   help=f"the pushflow CLI (default: {paths.relative_to_root(paths.DEFAULT_PUSHFLOW)})")
    p.add_argument("--nice", type=int, default=0, metavar="N", help="run pushflow at this niceness (default 0)")
    p.add_argument("--retry-failed", action="store_true", help="run the failed runs of an earlier sweep again")
    executors.add_arguments(p)
    args = p.parse_args(argv)
    if args.full and args.tiny:
        p.error("--full and --tiny exclude each other")
    if not (os.path.isfile(args.pushflow) and os.access(args.pushflow, os.X_OK)):
        p.error(f"--pushflow {args.pushflow}: not an executable file (build it: cmake --build build/release)")
    if not 0 <= args.nice <= 19:
        p.error("--nice must be in 0..19")
    executors.check_arguments(args, p)
    try:
        import matplotlib  # noqa: F401
        import numpy  # noqa: F401
    except ImportError as e:
        p.error(f"{e.name} is missing from {sys.executable}: run with Debian's /usr/bin/python3 (the shebang)")
    size = "full" if args.full else "tiny" if args.tiny else "default"
    out = os.path.abspath(args.out or os.path.join(paths.OUTPUT_DIR, args.name))
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as e:
        p.error(f"--out {out}: {e.strerror}")
    module = EXPERIMENTS[args.name]
    print(f"{args.name}: {module.describe(size)} -> {out}", file=sys.stderr, flush=True)
    started = time.monotonic()
    with StopSignals() as stop:
        executor = executors.from_arguments(args, sys.stderr)
        try:
            runner = Runner(args.name, out, executor, stop, os.path.abspath(args.pushflow), paths.ROOT,
                            retry_failed=args.retry_failed, nice=args.nice)
            md = module.run(runner, size, tiny=size == "tiny")
        finally:
            executor.close()
    print(md)
    if stop.received:
        stopped = stopped_text(stop.signal_name, runner.runs_finished, runner.runs_planned)
        print(f"{args.name}: {stopped}; wrote {out}/table.md and results.json of the finished ones; the same "
              "command goes on from there", file=sys.stderr)
        return stop.exit_code
    if runner.failed:
        print(f"{args.name}: {len(runner.failed)} run(s) failed, listed in {out}/table.md", file=sys.stderr)
        return EXIT_RUN_FAILED
    print(f"{args.name}: {fmt_minutes(time.monotonic() - started)} on {executor.description}; wrote {out}/table.md, "
          "results.json and the PNGs", file=sys.stderr)
    return EXIT_OK


def fmt_minutes(s):
    return f"{int(s // 60)} min {s % 60:.0f} s"


if __name__ == "__main__":  # scaling.py runs it as python3 -m pushflow_tools.experiments.main
    sys.exit(main())
