#!/usr/bin/python3
"""The fault soak: many randomised trials of the pushing loops with a fault_injector on one edge, each checked, and
a table of how each fault kind went.

The graphs are graphs/soak_vision.pbtxt (camera edge, the zebrapose CNN reads the pixels) and
graphs/soak_mocap.pbtxt (motion-capture edge into the state estimator). Each graph's experiment sweeps (goal x
`fault.fault` preset) give its combinations; trial i runs combination i mod (number of combinations, both graphs
interleaved) on seed SEED + i, so every trial has its own initial conditions and its own fault pattern. A trial is
one `pushflow run GRAPH --set executor.seed=S --set world.goal=G --set fault.fault=K --profile P`
in its own process group, and it passes when:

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

SIGINT (Ctrl-C) or SIGTERM (`timeout`'s) stops the trials under way with their process groups (killed when still
there 10 s later), starts no other, and writes table.md, results.json and summary.json of the finished trials, marked
as stopped; an error kills the trials under way too.

exit codes: 0 every trial passed, 1 bad command line, 3 a trial failed a check (listed), 4 a graph did not validate,
130 stopped by SIGINT, 143 stopped by SIGTERM
"""

import argparse
import json
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor, as_completed

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(REPO, "tools", "experiments"))
import common as c  # noqa: E402

DEFAULT_GRAPHS = ("graphs/soak_vision.pbtxt", "graphs/soak_mocap.pbtxt")
EXIT_OK, EXIT_USAGE, EXIT_CHECK_FAILED, EXIT_INVALID = 0, 1, 3, 4
FAULT_EDGES = {"image": "image_out", "pose": "pose_out"}
# Fault kinds whose every trial must end with an error, by the pattern of the run's end reason (the node's stop
# request) and what the error is called. Group 1 of the pattern is the figure the error names.
EXPECTED_ERRORS = {
    "delay_stamp": (re.compile(r"^stopped by estimator: object poses are stamped (\d+(?:\.\d+)?) s after the newest "
                               r"robot state .*the two streams' clocks disagree"), "the clock-offset error"),
}


class Parser(argparse.ArgumentParser):
    def error(self, message):
        self.print_usage(sys.stderr)
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        sys.exit(EXIT_USAGE)


def number(parse, low, high=None, above=False):
    """An argparse type: a finite int or float (parse) of at least low (above low, with above) and at most high; a
    value out of range is an error that names the option."""
    kind = "a whole number" if parse is int else "a finite number"
    wanted = f"{kind} in {low}..{high}" if high is not None else f"{kind} {'>' if above else '>='} {low}"

    def check(text):
        try:
            value = parse(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"'{text}' is not {kind}") from None
        if not math.isfinite(value) or value < low or (above and value == low) or (high is not None and value > high):
            raise argparse.ArgumentTypeError(f"'{text}' is not {wanted}")
        return value
    return check


def sweep_values(graph_path, key):
    """The values of the experiment sweep that sets `key` in a graph file (protobuf text, read by pattern)."""
    text = open(os.path.join(REPO, graph_path)).read()
    for block in re.findall(r"sweep\s*\{([^}]*)\}", text):
        if re.search(r'key:\s*"' + re.escape(key) + '"', block):
            return re.findall(r'values:\s*"([^"]*)"', block)
    return []


def world_defaults(pushflow, env):
    """The world's parameters that bound how long a robot may move without commands, from `pushflow inspect`."""
    out = subprocess.run([pushflow, "inspect", "sim_world", "--markdown"], cwd=REPO, env=env, text=True,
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


def run_trial(t, args, env, bound_s, stop):
    """Runs trial t in a process group of its own and judges it; None when a stop signal ended it or came first."""
    cmd = [args.pushflow, "run", t["graph"], "--quiet", "--set", f"executor.seed={t['seed']}",
           "--set", f"world.goal={t['goal']}", "--set", f"fault.fault={t['fault']}",
           "--profile", t["profile"]]
    if args.duration:
        cmd += ["--duration", str(args.duration)]
    for p in args.plugin_path:
        cmd += ["--plugin-path", p]
    t["command"] = " ".join(cmd)
    start = time.monotonic()
    try:
        proc = stop.start(cmd, cwd=REPO, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                          preexec_fn=(lambda: os.nice(args.nice)) if args.nice else None)
    except c.Stopped:
        return None
    try:
        return judge_trial(t, proc, start, args, bound_s, stop)
    finally:
        stop.finished(proc)


def judge_trial(t, proc, start, args, bound_s, stop):
    try:
        _, stderr = proc.communicate(timeout=args.timeout_s)
        t["hang"] = False
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        _, stderr = proc.communicate()
        t["hang"] = True
    if stop.received and proc.returncode != 0:
        return None  # stopped by the signal: no trial's figures
    t["wall_s"] = round(time.monotonic() - start, 2)
    t["exit"] = proc.returncode
    expected = EXPECTED_ERRORS.get(t["fault"])
    t["expected_error"] = None  # the figure an expected error named, when the run ended with it
    t["expected_error_missing"] = False
    if expected and not t["hang"] and proc.returncode > 0 and os.path.exists(t["profile"]):
        m = expected[0].search(json.load(open(t["profile"])).get("end_reason", ""))
        if m:
            t["expected_error"] = float(m.group(1))
    if expected and not t["hang"] and proc.returncode == 0:
        t["expected_error_missing"] = True
    t["crash"] = not t["hang"] and proc.returncode != 0 and t["expected_error"] is None
    try:  # the process group must be gone: no thread or child of the run outlives it
        os.killpg(proc.pid, 0)
        t["left_running"] = True
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        t["left_running"] = False
    t["stderr_tail"] = "\n".join(stderr.strip().splitlines()[-5:]) if (t["crash"] or t["hang"]) else ""
    t["problems"] = []
    if t["hang"]:
        t["problems"].append(f"hang: killed after {args.timeout_s} s")
    if t["crash"]:
        t["problems"].append(f"crash: exit {proc.returncode}" + (f", not {expected[1]}" if expected else ""))
    if t["expected_error_missing"]:
        t["problems"].append(f"expected error missing: exit 0, the run should have ended with {expected[1]}")
    if t["left_running"]:
        t["problems"].append("left processes running")
    if t["hang"] or t["crash"] or not os.path.exists(t["profile"]):
        t["metrics"], t["end"] = {}, "failed"
        return t
    profile = json.load(open(t["profile"]))
    m = profile.get("metrics", {})
    t["metrics"] = m
    t["end_reason"] = profile.get("end_reason", "")
    t["end"] = c.end_category(t["end_reason"]) if "trial" in t["end_reason"] else "cut short"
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
    for i in range(args.trials):
        g, k, goal = combos[i % len(combos)]
        trials.append({"index": i, "graph": g, "fault": k, "goal": goal, "seed": args.seed + i,
                       "profile": os.path.join(args.out, "runs", f"{i:04d}.profile.json")})
    return trials


def copy_replacing(src, dst):
    """Copies src to dst by a rename over it: a process still running the old dst (a binary, a loaded library) keeps
    its file, where writing into it fails ("Text file busy") or changes the code under it."""
    shutil.copy2(src, dst + ".new")
    os.replace(dst + ".new", dst)


def snapshot_build(args):
    """Copies the CLI, its libraries and the plugins into OUT/build, so that a rebuild of the tree during a long soak
    cannot change (or half-link) what runs. Returns the environment to run them with (and sets args.pushflow and
    args.plugin_path to the copies)."""
    src = os.path.dirname(os.path.dirname(os.path.abspath(args.pushflow)))
    dst = os.path.join(args.out, "build")
    for sub in ("bin", "lib", "plugins"):
        os.makedirs(os.path.join(dst, sub), exist_ok=True)
    copy_replacing(args.pushflow, os.path.join(dst, "bin", "pushflow"))
    for sub in ("lib", "plugins"):
        for name in os.listdir(os.path.join(src, sub)):
            if name.endswith(".so"):
                copy_replacing(os.path.join(src, sub, name), os.path.join(dst, sub, name))
    for extra in args.plugin_path:  # plugins built elsewhere go beside the tree's, and win
        for name in os.listdir(extra):
            if name.endswith(".so"):
                copy_replacing(os.path.join(extra, name), os.path.join(dst, "plugins", name))
    # The shared assets (box model, code book, PNN model) as committed, for the same reason.
    assets = os.path.join(dst, "assets")
    shutil.rmtree(assets, ignore_errors=True)
    os.makedirs(assets)
    archive = subprocess.run(["git", "archive", "HEAD", "plugins/assets"], cwd=REPO, stdout=subprocess.PIPE,
                             check=True).stdout
    subprocess.run(["tar", "-x", "-C", assets, "--strip-components=2"], input=archive, check=True)
    args.pushflow = os.path.join(dst, "bin", "pushflow")
    args.plugin_path = [os.path.join(dst, "plugins")]
    env = dict(os.environ)
    env["PUSHFLOW_ASSETS_DIR"] = assets
    env["LD_LIBRARY_PATH"] = os.path.join(dst, "lib") + (":" + env["LD_LIBRARY_PATH"] if env.get("LD_LIBRARY_PATH")
                                                         else "")
    return env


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
        seeds = c.ranges(seed_list) if len(seed_list) <= 4 else f"{len(seed_list)} in {seed_list[0]}..{seed_list[-1]}"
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
    return c.markdown_table(header, rows), summary


def write_outputs(out_dir, results, trials, notes, table):
    md = ("# Fault soak\n\n" + "".join(f"{n}\n\n" for n in notes) + table + "\n\n"
          f"Ran {results['started']} at commit {results['git_commit']}: {c.fmt_duration(results['runtime_s'])} "
          f"(min:s).\n")
    open(os.path.join(out_dir, "table.md"), "w").write(md)
    # The same without the per-trial metrics and profiles: small enough to keep beside the README.
    compact = dict(results, trials=[{k: t.get(k) for k in ("index", "graph", "fault", "goal", "seed", "end", "exit",
                                                            "wall_s", "expected_error", "problems")}
                                    | {"success": t["metrics"].get("world.success"),
                                       "blind_motion_max_s": t["metrics"].get("blind.blind_motion_max_s")}
                                    for t in trials])
    compact = c.clean_nan(compact)
    with open(os.path.join(out_dir, "summary.json"), "w") as f:  # one line per trial
        head = json.dumps({k: v for k, v in compact.items() if k != "trials"}, indent=1)
        f.write(head[:-2] + ',\n "trials": [\n  ' + ",\n  ".join(json.dumps(t) for t in compact["trials"])
                + "\n ]\n}\n")
    return md


def retable(results_path, out_dir):
    results = json.load(open(results_path))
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
             + f"{results['jobs']} at a time, wall-time bound {results['timeout_s']:.0f} s per trial.",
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
    p.add_argument("--out", metavar="DIR", default=os.path.join(REPO, "experiments_output", "soak"),
                   help="output folder (default experiments_output/soak)")
    p.add_argument("--graphs", nargs="+", default=list(DEFAULT_GRAPHS), metavar="GRAPH",
                   help="soak graphs, relative to the repository root (default: both)")
    p.add_argument("--seed", type=number(int, 0), default=c.REPORT_SEED, help="seed of trial 0 (default 10000)")
    p.add_argument("--duration", type=number(float, 0), default=0,
                   help="override executor.duration_s (0: the graph's)")
    p.add_argument("--timeout-s", type=number(float, 0, above=True), default=120,
                   help="wall-time bound of one trial (default 120 s)")
    p.add_argument("--jobs", type=number(int, 1), default=1,
                   help="trials run at once (default 1; at most the CPU count, more are cut to it)")
    p.add_argument("--nice", type=number(int, 0, 19), default=10, help="niceness of the runs (default 10)")
    p.add_argument("--pushflow", metavar="BIN", default=c.DEFAULT_PUSHFLOW)
    p.add_argument("--plugin-path", action="append", default=[], metavar="DIR",
                   help="also load plugins from DIR (they replace the tree's of the same name)")
    p.add_argument("--no-snapshot", action="store_true",
                   help="run the build tree's binaries in place instead of a copy in OUT/build")
    p.add_argument("--retable", metavar="RESULTS_JSON",
                   help="run nothing: write table.md and summary.json again from an earlier results.json")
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
    cpus = len(os.sched_getaffinity(0))
    if args.jobs > cpus:
        print(f"soak.py: --jobs {args.jobs} is more than the {cpus} CPUs here: running {cpus} at a time (trials that "
              "share a core run slower, and may pass --timeout-s as hangs)", file=sys.stderr)
        args.jobs = cpus
    args.jobs = min(args.jobs, args.trials)
    args.out = os.path.abspath(args.out)
    print(f"soak.py: {args.trials} trials of {', '.join(args.graphs)}, {args.jobs} at a time, at most "
          f"{args.timeout_s:g} s each -> {args.out}", file=sys.stderr, flush=True)
    with c.StopSignals() as stop:
        return soak(args, argv, stop)


def soak(args, argv, stop):
    os.makedirs(os.path.join(args.out, "runs"), exist_ok=True)
    env = dict(os.environ) if args.no_snapshot else snapshot_build(args)

    for g in args.graphs:
        cmd = [args.pushflow, "validate", g] + [x for d in args.plugin_path for x in ("--plugin-path", d)]
        v = subprocess.run(cmd, cwd=REPO, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if v.returncode != 0:
            print(f"soak.py: {g} does not validate:\n{v.stdout}", file=sys.stderr)
            return EXIT_INVALID
    world = world_defaults(args.pushflow, env)
    bound_s = blind_bound_s(world)
    trials = plan(args)
    started = time.strftime("%Y-%m-%d %H:%M:%S")
    commit = c._git_commit()  # what ran is the tree at the start (the binaries are copied then, too)
    if stop.received:
        print(f"soak.py: stopped by {stop.signal_name} before the first trial", file=sys.stderr)
        return stop.exit_code
    t0 = time.monotonic()
    finished = run_trials(trials, args, env, bound_s, stop)
    runtime_s = time.monotonic() - t0

    table, summary = summarize(finished, bound_s)
    failed = [t for t in finished if t["problems"]]
    command = "tools/soak/soak.py " + " ".join(argv if argv is not None else sys.argv[1:])
    results = {"command": command.strip(), "graphs": args.graphs, "trials_total": len(trials), "seed": args.seed,
               "duration_s": args.duration, "timeout_s": args.timeout_s, "jobs": args.jobs, "world": world,
               "blind_bound_s": bound_s, "started": started, "runtime_s": round(runtime_s, 1),
               "git_commit": commit, "builds_running_at_end": c.builds_running()}
    if stop.received:
        results.update(interrupted=stop.signal_name, trials_finished=len(finished))
    results.update(summary=summary, trials=[{k: v for k, v in t.items() if k != "stderr_tail" or v}
                                            for t in finished])
    with open(os.path.join(args.out, "results.json"), "w") as f:
        json.dump(c.clean_nan(results), f, indent=1)
    md = write_outputs(args.out, results, finished, notes_of(results, finished), table)
    print(md)
    print(f"wrote {os.path.join(args.out, 'table.md')}, results.json and summary.json", file=sys.stderr)
    if stop.received:
        print(f"soak.py: {stopped_text(results)}; the files hold the finished ones", file=sys.stderr)
        return stop.exit_code
    return EXIT_CHECK_FAILED if failed else EXIT_OK


def run_trials(trials, args, env, bound_s, stop):
    """Runs the trials, --jobs at a time, with a progress line as each ends; returns those that finished, in plan
    order. A stop signal ends the trials under way and starts no other; an error stops them all before it goes on."""
    t0 = time.monotonic()
    finished = []
    pool = ThreadPoolExecutor(max_workers=args.jobs)
    try:
        for future in as_completed([pool.submit(run_trial, t, args, env, bound_s, stop) for t in trials]):
            t = future.result()
            if t is None:
                continue
            finished.append(t)
            done = len(finished)
            elapsed = time.monotonic() - t0
            status = "ok" if not t["problems"] else "FAILED: " + "; ".join(t["problems"])
            print(f"[soak {done:>4}/{len(trials)}] {os.path.basename(t['graph'])} fault={t['fault']} goal={t['goal']} "
                  f"seed={t['seed']}: {t['end']}, {t['wall_s']:.1f} s, {status}  (elapsed "
                  f"{c.fmt_duration(elapsed)}, ETA {c.fmt_duration(elapsed / done * (len(trials) - done))})",
                  file=sys.stderr, flush=True)
    finally:
        stop.close()
        pool.shutdown(cancel_futures=True)
    return sorted(finished, key=lambda t: t["index"])


if __name__ == "__main__":
    sys.exit(main())
