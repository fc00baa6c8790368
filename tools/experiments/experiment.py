#!/usr/bin/python3
"""Reproduce one of the thesis' experiments in simulation: run its graphs on fixed seeds, write a markdown table
(table.md), the figures behind it (results.json) and PNG plots into the output folder, and print the table.

  roi         Experiment 1, Table 3 + Figure 7: RoI from the full-frame detector, the true pose, or the prediction
  ransac      Experiment 2, Figure 8: RANSAC/PnP iterations against estimate and prediction accuracy
  init_guess  Experiment 3, Figure 9: the same with and without the prediction as PnP's initial guess
  pushing     Experiment 4, Table 4 + Figure 5: MoCap against vision feedback, 35 trials per goal with --full
  latency     the vision loop's per-node latency profile, Chrome trace and bar chart

Every run is one `pushflow run` with fixed seeds (10000.., which no tuning saw); each table row names its seeds.
Run from anywhere; graphs and models are found from the repository root.

SIGINT (Ctrl-C) or SIGTERM stops the run under way (and its processes) and writes table.md and results.json of the
runs that finished, marked as stopped.

exit codes: 0 ok, 1 bad command line, 3 a pushflow run failed (its command and error are printed), 130 stopped by
SIGINT, 143 stopped by SIGTERM
"""

import argparse
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import common as c  # noqa: E402
import exp_init_guess  # noqa: E402
import exp_latency  # noqa: E402
import exp_pushing  # noqa: E402
import exp_ransac  # noqa: E402
import exp_roi  # noqa: E402

EXPERIMENTS = {
    "roi": exp_roi,
    "ransac": exp_ransac,
    "init_guess": exp_init_guess,
    "pushing": exp_pushing,
    "latency": exp_latency,
}


class Parser(argparse.ArgumentParser):
    def error(self, message):  # a bad command line exits 1, not argparse's 2
        self.print_usage(sys.stderr)
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        sys.exit(c.EXIT_USAGE)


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
    p.add_argument("--pushflow", metavar="BIN", default=c.DEFAULT_PUSHFLOW,
                   help="the pushflow CLI (default: build/release/bin/pushflow)")
    p.add_argument("--nice", type=int, default=10, metavar="N",
                   help="run pushflow at this niceness, so builds keep priority (default 10; 0: not niced)")
    args = p.parse_args(argv)
    if args.full and args.tiny:
        p.error("--full and --tiny exclude each other")
    if not (os.path.isfile(args.pushflow) and os.access(args.pushflow, os.X_OK)):
        p.error(f"--pushflow {args.pushflow}: not an executable file (build it: cmake --build build/release)")
    if not 0 <= args.nice <= 19:
        p.error("--nice must be in 0..19")
    try:
        import matplotlib  # noqa: F401
        import numpy  # noqa: F401
    except ImportError as e:
        p.error(f"{e.name} is missing from {sys.executable}: run with Debian's /usr/bin/python3 (the shebang)")
    size = "full" if args.full else "tiny" if args.tiny else "default"
    out = os.path.abspath(args.out or os.path.join(c.REPO, "experiments_output", args.name))
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as e:
        p.error(f"--out {out}: {e.strerror}")
    module = EXPERIMENTS[args.name]
    with c.StopSignals() as stop:
        runner = c.Runner(args.name, os.path.abspath(args.pushflow), out, nice=args.nice, stop=stop)
        builds = runner.builds_at_start
        print(f"{args.name}: {module.describe(size)} -> {out}" +
              (f" (builds running: {builds})" if builds else ""), file=sys.stderr, flush=True)
        started = time.monotonic()
        try:
            md = module.run(runner, size, tiny=size == "tiny")
        except c.RunFailed as e:
            print(f"{args.name}: {e}", file=sys.stderr)
            return c.EXIT_RUN_FAILED
    print(md)
    if stop.received:
        stopped = c.stopped_text(stop.signal_name, runner.runs_finished, runner.runs_planned)
        print(f"{args.name}: {stopped}; wrote {out}/table.md and results.json of the finished ones", file=sys.stderr)
        return stop.exit_code
    print(f"{args.name}: {fmt_minutes(time.monotonic() - started)}; wrote {out}/table.md, results.json and the "
          "PNGs", file=sys.stderr)
    return c.EXIT_OK


def fmt_minutes(s):
    return f"{int(s // 60)} min {s % 60:.0f} s"


if __name__ == "__main__":
    sys.exit(main())
