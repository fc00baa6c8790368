"""The fault soak: many randomised trials of the pushing loops with a fault_injector on one edge, each checked, and
a table of how each fault kind went.

The graphs are graphs/soak_vision.pbtxt (camera edge, the zebrapose CNN reads the pixels) and
graphs/soak_mocap.pbtxt (motion-capture edge into the state estimator). Each graph's experiment sweeps (goal x
`fault.fault` preset) give its combinations; trial i runs combination i mod (number of combinations, both graphs
interleaved) on seed SEED + i, so every trial has its own initial conditions and its own fault pattern. A trial is
one `pushflow run GRAPH --set executor.seed=S --set world.goal=G --set fault.fault=K --profile P`
in its own process group, run by the package's runner on this machine (--executor local --jobs N) or on Dask
distributed (--executor dask), and it passes when:

  finished   exit code 0 within --timeout-s of wall time (else: crash, a signal or an error exit; or hang, killed);
             for a fault kind that must stop the run with a named error (EXPECTED_ERRORS: `delay_stamp`, a pose
             clock 0.1-0.2 s late, which the state estimator stops on after its clock_offset_timeout_s, naming the
             offset) instead: a non-zero exit within --timeout-s whose end reason is that error. An exit 0 fails
             ("expected error missing"), and so does another error or a signal (crash); the offset it names is
             kept per trial (expected_error) and their range is in the table
  clean      nothing of its process group is left running afterwards
  not blind  blind.blind_motion_max_s (the longest the robot kept moving after its last valid estimate) is at most
             the world's cmd_timeout_s + braking time (max(v_max/a_max, w_max/alpha_max)) + 5 servo time constants
             + two pose periods, with the world's parameters as `pushflow inspect sim_world` reports them
  counted    every packet the fault node received is accounted for: received = dropped_random + dropped_burst +
             (emitted + held_at_close - duplicated); the edge out of it carries exactly `emitted` packets and refuses
             exactly `emitted_out_of_order` of them as stamp_decreased; the edge into it carries `received`

The table adds, per fault kind, the success rate (world.success; trials cut short by --duration have none), what
was dropped or corrupted and why, the queue drops on the faulty edge, and the downstream rejections: the estimator's
malformed poses, outliers, restarts, skipped poses (out of order, duplicates) and states it could not make ready for
want of a robot state of the measurement's time, the RoIs the CNN found no correspondences in, and the frames PnP turned
into no pose.

  tools/soak/soak.py                       1000 trials, experiments_output/soak/
  tools/soak/soak.py --trials 10 --duration 6 --jobs 2 --out /tmp/soak_tiny     the ctest's size
  tools/soak/soak.py --executor dask --workers 8                 1000 trials on a LocalCluster of 8 workers

Every trial that ends leaves its result in OUT/runs/ and a line in the run table OUT/runs.md; the same command
again runs only the trials without a result (an interrupted soak goes on where it stopped).

SIGINT (Ctrl-C) or SIGTERM (`timeout`'s) stops the trials under way with their process groups (killed when still
there 10 s later), starts no other, and writes table.md, results.json and summary.json of the finished trials, marked
as stopped; an error kills the trials under way too.

exit codes: 0 every trial passed, 1 bad command line, 3 a trial failed a check (listed), 4 a graph did not validate,
130 stopped by SIGINT, 143 stopped by SIGTERM
"""

import argparse
import json
import os
import re
import subprocess
import sys
import time

from . import executors, paths
from .cli import Parser, number
from .experiments import REPORT_SEED
from .report import clean_nan, fmt_duration, git_commit, markdown_table, ranges
from .runner import Runner
from .runs import Trial, end_category
from .signals import StopSignals

REPO = paths.ROOT
DEFAULT_GRAPHS = ("graphs/soak_vision.pbtxt", "graphs/soak_mocap.pbtxt")
EXIT_OK, EXIT_USAGE, EXIT_CHECK_FAILED, EXIT_INVALID = 0, 1, 3, 4
FAULT_EDGES = {"image": "image_out", "pose": "pose_out"}
# Fault kinds whose every trial must end with an error, by the pattern of the run's end reason (the node's stop
# request) and what the error is called. Group 1 of the pattern is the figure the error names.
EXPECTED_ERRORS = {
    "delay_stamp": (re.compile(r"^stopped by estimator: object poses are stamped (\d+(?:\.\d+)?) s after the newest "
                               r"robot state .*the two streams' clocks disagree"), "the clock-offset error"),
}


def sweep_values(graph_path, key):
    """The values of the experiment sweep that sets `key` in a graph file (protobuf text, read by pattern)."""
    with open(os.path.join(REPO, graph_path)) as f:
        text = f.read()
    for block in re.findall(r"sweep\s*\{([^}]*)\}", text):
        if re.search(r'key:\s*"' + re.escape(key) + '"', block):
            return re.findall(r'values:\s*"([^"]*)"', block)
    return []


def world_defaults(pushflow):
    """The world's parameters that bound how long a robot may move without commands, from `pushflow inspect`."""
    out = subprocess.run([pushflow, "inspect", "sim_world", "--markdown"], cwd=REPO, text=True,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, check=True).stdout
    p = {}
    for name in ("cmd_timeout_s", "v_max_mps", "a_max_mps2", "w_max_radps", "alpha_max_radps2", "pose_hz"):
        m = re.search(r"\| `" + name + r"` \| \w+ \| `([^`]*)` \|", out)
        if not m:
            raise SystemExit(f"soak.py: `pushflow inspect sim_world` lists no default for {name}")
        p[name] = float(m.group(1))
    return p


def blind_bound_s(w, servo_time_constant_s=0.02):
    braking = max(w["v_max_mps"] / w["a_max_mps2"], w["w_max_radps"] / w["alpha_max_radps2"])
    return w["cmd_timeout_s"] + braking + 5 * servo_time_constant_s + 2.0 / w["pose_hz"]


def edge(profile, frm=None, to=None):
    for e in profile.get("edges", []):
        if (frm is None or e["from"] == frm) and (to is None or e["to"] == to):
            return e
    return None


def fault_edges(profile):
    """The edge into the fault node and the edges out of it."""
    into = [e for e in profile.get("edges", []) if e["to"].startswith("fault.")]
    out = [e for e in profile.get("edges", []) if e["from"].startswith("fault.")]
    return into, out


def judge(trial, timeout_s, bound_s):
    """A trial the runner ran, as the soak's record of it: its checks (problems) and what the table counts."""
    t = dict(trial.tags, graph=trial.graph, goal=trial.goal, seed=trial.seed, command=trial.replay_command(),
             wall_s=round(trial.wall_s, 2), exit=trial.exit, hang=trial.hang, left_running=trial.left_running)
    expected = EXPECTED_ERRORS.get(t["fault"])
    t["expected_error"] = None  # the figure an expected error named, when the run ended with it
    t["expected_error_missing"] = bool(expected) and not trial.hang and trial.exit == 0
    if expected and not trial.hang and trial.exit > 0:
        m = expected[0].search(trial.end_reason)
        if m:
            t["expected_error"] = float(m.group(1))
    t["crash"] = not trial.hang and trial.exit != 0 and t["expected_error"] is None
    t["stderr_tail"] = "\n".join(trial.log_tail.splitlines()[-5:]) if (t["crash"] or trial.hang) else ""
    t["problems"] = []
    if trial.hang:
        t["problems"].append(f"hang: killed after {timeout_s} s")
    if t["crash"]:
        t["problems"].append(f"crash: exit {trial.exit}" + (f", not {expected[1]}" if expected else ""))
    if t["expected_error_missing"]:
        t["problems"].append(f"expected error missing: exit 0, the run should have ended with {expected[1]}")
    if trial.left_running:
        t["problems"].append("left processes running")
    profile = trial.profile
    if trial.hang or t["crash"] or not profile:
        t["metrics"], t["end"] = {}, "failed"
        return t
    m = profile.get("metrics", {})
    t["metrics"] = m
    t["end_reason"] = trial.end_reason
    t["end"] = end_category(trial.end_reason) if "trial" in trial.end_reason else "cut short"
    blind = m.get("blind.blind_motion_max_s")
    if blind is None:
        t["problems"].append("no blind_motion_max_s recorded")
    elif blind > bound_s:
        t["problems"].append(f"drove blind: moved {blind:.3f} s after the last valid estimate (bound {bound_s:.3f} s)")
    t["problems"] += accounting_problems(profile, m)
    into, out = fault_edges(profile)
    t["fault_edge_queue_drops"] = sum(v for e in out for k, v in e["drops"].items() if k != "stamp_decreased")
    t["fault_edge_queue_drop_reasons"] = {k: v for e in out for k, v in e["drops"].items() if k != "stamp_decreased"}
    # Frames PnP turned into no pose: its own count, or (from a build whose pnp records none) its invocations
    # minus the poses it sent on.
    pnp = next((n for n in profile.get("nodes", []) if n["name"] == "pnp"), None)
    pnp_out = edge(profile, "pnp.object_pose", "switch.vision")
    t["pnp_no_pose"] = m.get("pnp.no_pose", pnp["invocations"] - pnp_out["packets"] if pnp and pnp_out else None)
    return t


def accounting_problems(profile, m):
    f = {k[len("fault."):]: int(v) for k, v in m.items() if k.startswith("fault.")}
    if "received" not in f:
        return ["the fault node recorded no counters"]
    problems = []
    kept = f["emitted"] + f["held_at_close"] - f["duplicated"]
    if f["received"] != f["dropped_random"] + f["dropped_burst"] + kept:
        problems.append(f"fault counters do not add up: received {f['received']} != dropped {f['dropped_random']} + "
                        f"{f['dropped_burst']} + kept {kept}")
    into, out = fault_edges(profile)
    if len(into) != 1 or not out:
        return problems + [f"expected one edge into the fault node and at least one out, got {len(into)} / {len(out)}"]
    taken = into[0]["packets"] - sum(into[0]["drops"].values())
    if taken != f["received"]:
        problems.append(f"edge {into[0]['from']} -> {into[0]['to']} delivered {taken} packets, the fault node "
                        f"received {f['received']}")
    for e in out:
        if e["packets"] != f["emitted"]:
            problems.append(f"edge {e['from']} -> {e['to']} carried {e['packets']} packets, the fault node emitted "
                            f"{f['emitted']}")
        refused = e["drops"].get("stamp_decreased", 0)
        if refused != f["emitted_out_of_order"]:
            problems.append(f"edge {e['from']} -> {e['to']} refused {refused} packets as stamp_decreased, the fault "
                            f"node emitted {f['emitted_out_of_order']} out of order")
    return problems


def plan(args):
    combos = []
    per_graph = []
    for g in args.graphs:
        goals = sweep_values(g, "world.goal") or ["5,0"]
        faults = sweep_values(g, "fault.fault")
        if not faults:
            raise SystemExit(f"soak.py: {g} has no experiment sweep over fault.fault")
        per_graph.append([(g, k, goal) for k in faults for goal in goals])
    # Interleave the graphs so that a short soak still covers both.
    for i in range(max(len(p) for p in per_graph)):
        for p in per_graph:
            if i < len(p):
                combos.append(p[i])
    trials = []
    extra = (["--duration", str(args.duration)] if args.duration else []) + [
        x for d in args.plugin_path for x in ("--plugin-path", d)]
    for i in range(args.trials):
        g, k, goal = combos[i % len(combos)]
        trials.append(Trial(label=f"{os.path.basename(g)} fault={k} goal={goal} seed={args.seed + i}", graph=g,
                            seed=args.seed + i, goal=goal, sets=[f"fault.fault={k}"], extra_args=extra,
                            timeout_s=args.timeout_s, tags={"index": i, "fault": k}))
    return trials


def fmt_counts(d):
    return ", ".join(f"{k} {v}" for k, v in d.items() if v) or "-"


def summarize(trials, bound_s):
    groups = {}
    for t in trials:
        groups.setdefault((os.path.basename(t["graph"]).replace(".pbtxt", ""), t["fault"]), []).append(t)
    rows, summary = [], []
    fault_keys = ("dropped_random", "dropped_burst", "delayed", "duplicated", "reordered", "stamp_backwards",
                  "black_frames", "noise_block_frames", "nan_poses", "non_unit_quaternions")
    for (graph, fault), ts in sorted(groups.items()):
        ok = [t for t in ts if not t["problems"]]
        judged = [t for t in ts if "world.success" in t["metrics"]]
        succ = sum(t["metrics"]["world.success"] for t in judged)

        def total(key):
            return int(sum(t["metrics"].get(key, 0) for t in ts))
        faults = {k: total("fault." + k) for k in fault_keys}
        refused = total("fault.emitted_out_of_order")
        queue = {}
        for t in ts:
            for k, v in t.get("fault_edge_queue_drop_reasons", {}).items():
                queue[k] = queue.get(k, 0) + v
        rejected = {"malformed": total("estimator.malformed_poses"), "outliers": total("estimator.outliers_rejected"),
                    "restarts": total("estimator.restarts"), "skipped": total("estimator.skipped_poses"),
                    "not ready, no robot state": total("estimator.states_without_robot")}
        no_pose = [t["pnp_no_pose"] for t in ts if t.get("pnp_no_pose") is not None]
        if no_pose:
            rejected["pnp no pose"] = sum(no_pose)
        if any("codes.rois_without_correspondences" in t["metrics"] for t in ts):
            rejected["CNN empty RoIs"] = total("codes.rois_without_correspondences")
        blind = [t["metrics"]["blind.blind_motion_max_s"] for t in ts if "blind.blind_motion_max_s" in t["metrics"]]
        gaps = [t["metrics"]["blind.estimate_gap_max_s"] for t in ts if "blind.estimate_gap_max_s" in t["metrics"]]
        seed_list = sorted(t["seed"] for t in ts)
        seeds = ranges(seed_list) if len(seed_list) <= 4 else f"{len(seed_list)} in {seed_list[0]}..{seed_list[-1]}"
        named = [t["expected_error"] for t in ts if t.get("expected_error") is not None]
        expected_error = (f"{len(named)}/{len(ts)}" + (f" (names {min(named):.3f}..{max(named):.3f})" if named else "")
                          if fault in EXPECTED_ERRORS else "-")
        row = [graph, fault, len(ts), f"{len(ok)}/{len(ts)}",
               f"{int(succ)}/{len(judged)} ({100.0 * succ / len(judged):.0f}%)" if judged else "-",
               sum(t.get("crash", False) for t in ts), sum(t.get("hang", False) for t in ts),
               sum(t.get("left_running", False) for t in ts), expected_error,
               f"{max(blind):.3f}" if blind else "-", f"{max(gaps):.2f}" if gaps else "-",
               total("fault.received"), fmt_counts(faults), refused, fmt_counts(queue), fmt_counts(rejected),
               f"{max(t['wall_s'] for t in ts):.1f}", seeds]
        rows.append(row)
        summary.append({"graph": graph, "fault": fault, "trials": len(ts), "passed": len(ok), "judged": len(judged),
                        "successes": int(succ), "crashes": row[5], "hangs": row[6], "left_running": row[7],
                        "expected_errors": len(named) if fault in EXPECTED_ERRORS else None,
                        "expected_error_range": [min(named), max(named)] if named else None,
                        "blind_motion_max_s": max(blind) if blind else None,
                        "estimate_gap_max_s": max(gaps) if gaps else None, "received": total("fault.received"),
                        "faults": faults, "refused_out_of_order": refused, "queue_drops": queue,
                        "downstream_rejections": rejected, "seeds": seeds})
    header = ["graph", "fault", "trials", "checks passed", "success", "crash", "hang", "left running",
              "ended with the expected error (the figure it names)",
              f"max blind motion (s, bound {bound_s:.3f})", "max estimate gap (s)", "packets into the fault",
              "dropped / changed by the fault, by kind", "refused by the runtime: stamp_decreased",
              "queue drops after the fault", "rejected downstream", "max wall (s)", "seeds"]
    return markdown_table(header, rows), summary


def write_outputs(out_dir, results, trials, notes, table):
    md = ("# Fault soak\n\n" + "".join(f"{n}\n\n" for n in notes) + table + "\n\n"
          f"Ran {results['started']} at commit {results['git_commit']}: {fmt_duration(results['runtime_s'])} "
          f"(min:s).\n")
    with open(os.path.join(out_dir, "table.md"), "w") as f:
        f.write(md)
    # The same without the per-trial metrics and profiles: small enough to keep beside the README.
    compact = dict(results, trials=[{k: t.get(k) for k in ("index", "graph", "fault", "goal", "seed", "end", "exit",
                                                            "wall_s", "expected_error", "problems")}
                                    | {"success": t["metrics"].get("world.success"),
                                       "blind_motion_max_s": t["metrics"].get("blind.blind_motion_max_s")}
                                    for t in trials])
    compact = clean_nan(compact)
    with open(os.path.join(out_dir, "summary.json"), "w") as f:  # one line per trial
        head = json.dumps({k: v for k, v in compact.items() if k != "trials"}, indent=1)
        f.write(head[:-2] + ',\n "trials": [\n  ' + ",\n  ".join(json.dumps(t) for t in compact["trials"])
                + "\n ]\n}\n")
    return md


def retable(results_path, out_dir):
    with open(results_path) as f:
        results = json.load(f)
    trials = results["trials"]
    for t in trials:
        t.setdefault("metrics", {})
        t.setdefault("problems", [])
    table, results["summary"] = summarize(trials, results["blind_bound_s"])
    os.makedirs(out_dir, exist_ok=True)
    md = write_outputs(out_dir, results, trials, notes_of(results, trials), table)
    print(md)
    return EXIT_OK


def stopped_text(results):
    """'stopped by SIGINT after 2 of 4 trials' for a soak a signal stopped, else ''."""
    if not results.get("interrupted"):
        return ""
    return f"stopped by {results['interrupted']} after {results['trials_finished']} of {results['trials_total']} trials"


def notes_of(results, trials):
    stopped = stopped_text(results)
    w, failed = results["world"], [t for t in trials if t["problems"]]
    first, planned = results["seed"], results["trials_total"]
    notes = [f"`{results['command']}`: {planned} trials over {', '.join(results['graphs'])}, seeds {first}.."
             f"{first + planned - 1} (trial i on seed {first} + i), "
             + (f"duration cut to {results['duration_s']} s, " if results["duration_s"] else "")
             + f"on {results.get('ran_on', str(results.get('jobs')) + ' at a time')}, "
             f"wall-time bound {results['timeout_s']:.0f} s per trial.",
             f"Blind-motion bound {results['blind_bound_s']:.3f} s = cmd_timeout_s {w['cmd_timeout_s']} + braking "
             f"{max(w['v_max_mps'] / w['a_max_mps2'], w['w_max_radps'] / w['alpha_max_radps2']):.3f}"
             f" + 5 x 0.02 s servo lag + 2 pose periods (1/{w['pose_hz']:.0f} s), from `pushflow inspect sim_world`.",
             f"{len(trials) - len(failed)} of {len(trials)}{' finished' if stopped else ''} trials passed every "
             "check."]
    if stopped:
        notes.insert(0, f"**Partial: {stopped}; the table holds the finished trials only.**")
    if failed:
        notes.append("Failed: " + "; ".join(f"trial {t['index']} ({os.path.basename(t['graph'])} {t['fault']} seed "
                                            f"{t['seed']}): {', '.join(t['problems'])}" for t in failed[:20]))
    return notes


def main(argv=None):
    p = Parser(prog="soak.py", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--trials", type=number(int, 1), default=1000,
                   help="trials in all, over both graphs (default 1000)")
    p.add_argument("--out", metavar="DIR", default=os.path.join(paths.OUTPUT_DIR, "soak"),
                   help="output folder (default experiments_output/soak)")
    p.add_argument("--graphs", nargs="+", default=list(DEFAULT_GRAPHS), metavar="GRAPH",
                   help="soak graphs, relative to the repository root (default: both)")
    p.add_argument("--seed", type=number(int, 0), default=REPORT_SEED, help="seed of trial 0 (default 10000)")
    p.add_argument("--duration", type=number(float, 0), default=0,
                   help="override executor.duration_s (0: the graph's)")
    p.add_argument("--timeout-s", type=number(float, 0, above=True), default=120,
                   help="wall-time bound of one trial (default 120 s)")
    p.add_argument("--nice", type=number(int, 0, 19), default=0, help="niceness of the runs (default 0)")
    p.add_argument("--pushflow", metavar="BIN", default=paths.DEFAULT_PUSHFLOW)
    p.add_argument("--plugin-path", action="append", default=[], metavar="DIR",
                   help="also load plugins from DIR (they replace the tree's of the same name)")
    p.add_argument("--retry-failed", action="store_true",
                   help="run the trials of an earlier soak into OUT that exited non-zero or hung again")
    p.add_argument("--retable", metavar="RESULTS_JSON",
                   help="run nothing: write table.md and summary.json again from an earlier results.json")
    executors.add_arguments(p)
    args = p.parse_args(argv)
    if args.retable:
        return retable(args.retable, args.out)
    if args.seed + args.trials > 2 ** 64:
        p.error(f"argument --seed: seeds {args.seed}..{args.seed + args.trials - 1} pass the largest, 2^64 - 1")
    if not (os.path.isfile(args.pushflow) and os.access(args.pushflow, os.X_OK)):
        p.error(f"argument --pushflow: {args.pushflow} is not an executable file (build it: cmake --build "
                "build/release)")
    for g in args.graphs:
        if not os.path.isfile(os.path.join(REPO, g)):
            p.error(f"argument --graphs: no graph file {g} in {REPO}")
    executors.check_arguments(args, p)
    if args.jobs and args.jobs <= executors.cpus():  # above the CPUs the executor cuts it to them, saying so
        args.jobs = min(args.jobs, args.trials)
    args.out = os.path.abspath(args.out)
    print(f"soak.py: {args.trials} trials of {', '.join(args.graphs)}, at most {args.timeout_s:g} s each -> "
          f"{args.out}", file=sys.stderr, flush=True)
    with StopSignals() as stop:
        return soak(args, argv, stop)


def soak(args, argv, stop):
    for g in args.graphs:
        cmd = [args.pushflow, "validate", g] + [x for d in args.plugin_path for x in ("--plugin-path", d)]
        v = subprocess.run(cmd, cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if v.returncode != 0:
            print(f"soak.py: {g} does not validate:\n{v.stdout}", file=sys.stderr)
            return EXIT_INVALID
    world = world_defaults(args.pushflow)
    bound_s = blind_bound_s(world)
    trials = plan(args)
    started = time.strftime("%Y-%m-%d %H:%M:%S")
    commit = git_commit()
    if stop.received:
        print(f"soak.py: stopped by {stop.signal_name} before the first trial", file=sys.stderr)
        return stop.exit_code
    t0 = time.monotonic()
    executor = executors.from_arguments(args, sys.stderr)
    try:
        runner = Runner("soak", args.out, executor, stop, os.path.abspath(args.pushflow), REPO,
                        retry_failed=args.retry_failed, nice=args.nice)
        finished = [judge(trial, args.timeout_s, bound_s) for trial in runner.run(trials, keep_failed=True)]
    finally:
        executor.close()
    runtime_s = time.monotonic() - t0

    table, summary = summarize(finished, bound_s)
    failed = [t for t in finished if t["problems"]]
    command = "tools/soak/soak.py " + " ".join(argv if argv is not None else sys.argv[1:])
    results = {"command": command.strip(), "graphs": args.graphs, "trials_total": len(trials), "seed": args.seed,
               "duration_s": args.duration, "timeout_s": args.timeout_s, "ran_on": executor.description,
               "sweep": runner.record(), "world": world, "blind_bound_s": bound_s, "started": started,
               "runtime_s": round(runtime_s, 1), "git_commit": commit}
    if stop.received:
        results.update(interrupted=stop.signal_name, trials_finished=len(finished))
    results.update(summary=summary, trials=[{k: v for k, v in t.items() if k != "stderr_tail" or v}
                                            for t in finished])
    with open(os.path.join(args.out, "results.json"), "w") as f:
        json.dump(clean_nan(results), f, indent=1)
    md = write_outputs(args.out, results, finished, notes_of(results, finished), table)
    print(md)
    print(f"wrote {os.path.join(args.out, 'table.md')}, results.json, summary.json and the run table runs.md",
          file=sys.stderr)
    if stop.received:
        print(f"soak.py: {stopped_text(results)}; the files hold the finished ones, and the same command goes on "
              "from there", file=sys.stderr)
        return stop.exit_code
    return EXIT_CHECK_FAILED if failed else EXIT_OK
