"""What every experiment runner shares: running pushflow once per trial, progress with an ETA, stopping on SIGINT or
SIGTERM, reading the profile JSON a run leaves (end reason, the metrics nodes record, per-node compute histograms),
pooling trials, and writing table.md / results.json. tools/soak/soak.py uses it too.

A trial is one `pushflow run GRAPH --set executor.seed=S [--set world.goal=G] --profile P.json`:
the same seeds and settings that `pushflow run GRAPH --trials N --set executor.seed=S0` uses for its trials, one
process per trial so that each trial leaves its own profile (and pictures).
"""

import json
import math
import os
import re
import shlex
import signal
import subprocess
import sys
import threading
import time
from dataclasses import dataclass, field

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DEFAULT_PUSHFLOW = os.path.join(REPO, "build", "release", "bin", "pushflow")

# Exit codes of experiment.py; a stop by SIGINT or SIGTERM exits 128 + its number (130, 143), as pushflow does.
EXIT_OK, EXIT_USAGE, EXIT_RUN_FAILED = 0, 1, 3

# The thesis' goals (section 4.1).
GOALS = ("5,0", "4,2")
# Seeds no tuning saw (the controller was tuned on trials 1..35 of seed 1, the PnP threshold on seed 2, the CNNs'
# accuracy reported on seed 3).
REPORT_SEED = 10000


# A build relinking a library under a running experiment (several people share this tree) fails the load; the run
# is tried again a few times before it counts as failed.
RELINK_MARKS = ("file too short", "error while loading shared libraries", "invalid ELF header")
RELINK_RETRIES, RELINK_WAIT_S = 3, 20


class RunFailed(Exception):
    """A pushflow run exited non-zero (an invalid graph, a plugin that failed to open, a stall...)."""


class Stopped(Exception):
    """No run starts once SIGINT or SIGTERM arrived."""


class StopSignals:
    """SIGINT and SIGTERM stop a runner as they stop `pushflow run --trials`: the runs it started (each in its own
    process group, through start()) get the signal, the runner starts no new one and writes what finished, and exits
    exit_code (128 + the signal's number: 130, 143). A run still there grace_s later, or at a second signal, is
    killed with its group. Leaving the `with` block, however it is left, kills what is left of the runs' groups and
    restores the previous handlers. The handlers are installed even where a signal was inherited as ignored (a job a
    script puts in the background ignores SIGINT)."""

    SIGNALS = {signal.SIGINT: "SIGINT", signal.SIGTERM: "SIGTERM"}

    def __init__(self, grace_s=10.0):
        self.grace_s = grace_s
        self.signum = 0
        self._procs = set()   # the runs started and not yet finished (other threads may start them)
        self._closed = False
        self._previous = {}
        self._timer = None

    def __enter__(self):
        self._previous = {s: signal.signal(s, self._on_signal) for s in self.SIGNALS}
        return self

    def __exit__(self, *exc):
        self.close()
        for s, handler in self._previous.items():
            signal.signal(s, handler)
        return False

    def close(self):
        """No run starts from now on, and those under way are killed with their groups."""
        self._closed = True
        if self._timer:
            self._timer.cancel()
        self._signal_all(signal.SIGKILL)
        self._procs.clear()

    @property
    def received(self):
        return self.signum != 0

    @property
    def signal_name(self):
        return self.SIGNALS.get(self.signum, "")

    @property
    def exit_code(self):
        return 128 + self.signum if self.signum else 0

    def start(self, cmd, **popen_args):
        """Popen(cmd) in a process group of its own; Stopped after a signal (or outside the `with` block)."""
        if self.received or self._closed:
            raise Stopped(cmd[0])
        proc = subprocess.Popen(cmd, start_new_session=True, **popen_args)
        self._procs.add(proc)
        if self.received or self._closed:  # the signal came while it started: it missed the run
            _signal_group(proc, signal.SIGKILL)
        return proc

    def sleep(self, seconds):
        """time.sleep that a stop signal cuts short."""
        end = time.monotonic() + seconds
        while not self.received and time.monotonic() < end:
            time.sleep(min(0.1, max(0.0, end - time.monotonic())))

    def finished(self, proc):
        """After proc ended: kills what is left of its group (a child it left behind) and forgets it."""
        _signal_group(proc, signal.SIGKILL)
        self._procs.discard(proc)

    def _on_signal(self, signum, _frame):
        if self.received:
            self._signal_all(signal.SIGKILL)
            return
        self.signum = signum
        self._signal_all(signum)
        self._timer = threading.Timer(self.grace_s, self._signal_all, (signal.SIGKILL,))
        self._timer.daemon = True
        self._timer.start()

    def _signal_all(self, sig):
        for proc in list(self._procs):
            _signal_group(proc, sig)


def _signal_group(proc, sig):
    try:
        os.killpg(proc.pid, sig)
    except (ProcessLookupError, PermissionError):
        pass


@dataclass
class Trial:
    """One pushflow run: what it ran and what it left."""
    label: str                 # for progress lines, e.g. "it=25 goal=5,0 seed=10000"
    graph: str                 # path relative to the repository root
    seed: int
    goal: str = ""             # "x,y" or "" for the graph's own
    sets: list = field(default_factory=list)   # extra --set assignments
    extra_args: list = field(default_factory=list)
    profile_path: str = ""
    tags: dict = field(default_factory=dict)   # the experiment's own keys (source, iterations, ...)
    # Filled by run():
    end_reason: str = ""
    end: str = ""              # success / stopped short / contact lost / timeout / unfinished
    metrics: dict = field(default_factory=dict)
    nodes: dict = field(default_factory=dict)  # name -> {"invocations", "compute": {...}}
    latency: list = field(default_factory=list)
    wall_s: float = 0.0
    stdout: str = ""

    def goal_sets(self):
        if not self.goal:
            return []
        return [f"world.goal={self.goal}"]

    def command(self, pushflow="build/release/bin/pushflow", with_profile=True):
        args = [pushflow, "run", self.graph, "--set", f"executor.seed={self.seed}"]
        for s in self.goal_sets() + list(self.sets):
            args += ["--set", s]
        args += list(self.extra_args)
        if with_profile and self.profile_path:
            args += ["--profile", self.profile_path]
        return args

    def replay_command(self, extra_sets=(), own_sets=True):
        """The command a person types (from the repository root) to run this trial again; own_sets=False leaves out
        the trial's own --set list (e.g. output folders of the experiment's) for extra_sets to replace."""
        args = ["build/release/bin/pushflow", "run", self.graph, "--set", f"executor.seed={self.seed}"]
        for s in self.goal_sets() + (list(self.sets) if own_sets else []) + list(extra_sets):
            args += ["--set", s]
        return shlex.join(args)

    def metric(self, name, default=float("nan")):
        return self.metrics.get(name, default)

    def compute_mean_ms(self, node):
        n = self.nodes.get(node)
        if not n or not n["compute"].get("count"):
            return float("nan")
        return n["compute"]["mean_ns"] * 1e-6

    def compute_count(self, node):
        n = self.nodes.get(node)
        return n["compute"].get("count", 0) if n else 0

    def as_json(self):
        return {
            "label": self.label, "graph": self.graph, "seed": self.seed, "goal": self.goal, "sets": self.sets,
            "extra_args": self.extra_args, "tags": self.tags, "end_reason": self.end_reason, "end": self.end,
            "metrics": self.metrics, "wall_s": round(self.wall_s, 3),
            "compute_ms": {k: {"count": v["compute"].get("count", 0),
                               "mean": v["compute"].get("mean_ns", 0) * 1e-6,
                               "p50": v["compute"].get("p50_ns", 0) * 1e-6,
                               "p99": v["compute"].get("p99_ns", 0) * 1e-6} for k, v in self.nodes.items()},
            "command": self.replay_command(),
        }


_END_RE = re.compile(r"trial \d+ (success|stopped|contact lost|timeout) at")
END_NAMES = {"success": "success", "stopped": "stopped short", "contact lost": "contact lost", "timeout": "timeout"}
END_ORDER = ("success", "stopped short", "contact lost", "timeout", "unfinished")


def end_category(end_reason):
    """The world's verdict on a trial, from the run's end reason ("stopped by world: trial 0 success at ...")."""
    m = _END_RE.search(end_reason)
    return END_NAMES[m.group(1)] if m else "unfinished"


class Runner:
    """Runs trials one after another, one progress line each, with the elapsed time and an ETA. After SIGINT or
    SIGTERM (stop, a StopSignals) it stops the run under way and returns the trials that finished."""

    def __init__(self, name, pushflow, out_dir, nice=10, log=sys.stderr, stop=None):
        self.name = name
        self.pushflow = pushflow
        self.out_dir = out_dir
        self.nice = nice
        self.log = log
        self.stop = stop or StopSignals()
        self.runs_planned = self.runs_finished = 0
        self.started = time.monotonic()
        self.builds_at_start = builds_running()
        os.makedirs(os.path.join(out_dir, "runs"), exist_ok=True)

    def _preexec(self):
        if self.nice:
            os.nice(self.nice)

    def run(self, trials):
        t0 = time.monotonic()
        self.runs_planned += len(trials)
        finished = []
        for i, t in enumerate(trials):
            if not t.profile_path:
                t.profile_path = os.path.join(self.out_dir, "runs", f"{i:04d}.profile.json")
            if not self.run_one(t):
                break
            finished.append(t)
            self.runs_finished += 1
            done = i + 1
            elapsed = time.monotonic() - t0
            eta = elapsed / done * (len(trials) - done)
            print(f"[{self.name} {done:>3}/{len(trials)}] {t.label}: {t.end}, {t.wall_s:.1f} s"
                  f"  (elapsed {fmt_duration(elapsed)}, ETA {fmt_duration(eta)})", file=self.log, flush=True)
        return finished

    def run_one(self, t):
        """Runs t and fills it in; None when a stop signal ended (or prevented) the run."""
        cmd = t.command(self.pushflow)
        if "--quiet" not in t.extra_args and "--trace" not in t.extra_args and not t.tags.get("keep_stdout"):
            cmd.append("--quiet")
        for attempt in range(RELINK_RETRIES + 1):
            start = time.monotonic()
            try:
                proc = self.stop.start(cmd, cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                       preexec_fn=self._preexec)
            except Stopped:
                return None
            try:
                stdout, stderr = proc.communicate()
            finally:
                self.stop.finished(proc)
            t.wall_s = time.monotonic() - start
            if proc.returncode != 0 and self.stop.received:
                return None
            half_linked = any(m in stderr for m in RELINK_MARKS)
            if proc.returncode == 0 or not half_linked or attempt == RELINK_RETRIES:
                break
            print(f"[{self.name}] {t.label}: a library was being rebuilt ({stderr.strip().splitlines()[-1]}); "
                  f"trying again in {RELINK_WAIT_S} s", file=self.log, flush=True)
            self.stop.sleep(RELINK_WAIT_S)
        t.stdout = stdout
        if proc.returncode != 0:
            tail = "\n".join((stderr or stdout).strip().splitlines()[-12:])
            raise RunFailed(f"run failed (exit {proc.returncode}): {shlex.join(cmd)}\n{tail}")
        with open(t.profile_path) as f:
            profile = json.load(f)
        t.end_reason = profile.get("end_reason", "")
        t.end = end_category(t.end_reason)
        t.metrics = profile.get("metrics", {})
        t.nodes = {n["name"]: {"plugin": n.get("plugin"), "invocations": n.get("invocations", 0),
                               "compute": n.get("compute", {})} for n in profile.get("nodes", [])}
        t.latency = profile.get("latency", [])
        t.profile = profile
        return t


def fmt_duration(s):
    s = int(round(s))
    return f"{s // 60}:{s % 60:02d}"


def nan_mean(values):
    v = [x for x in values if x is not None and not math.isnan(x)]
    return sum(v) / len(v) if v else float("nan")


def nan_std(values):
    v = [x for x in values if x is not None and not math.isnan(x)]
    if len(v) < 2:
        return float("nan") if not v else 0.0
    m = sum(v) / len(v)
    return math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1))


def weighted_mean(pairs):
    """Mean of per-trial means, each weighted by its count: the pooled mean over the trials' samples."""
    num = den = 0.0
    for value, weight in pairs:
        if weight and not math.isnan(value):
            num += value * weight
            den += weight
    return num / den if den else float("nan")


def pooled_metric(trials, metric, count_metric):
    return weighted_mean((t.metric(metric), t.metric(count_metric, 0)) for t in trials)


def pooled_compute_ms(trials, node):
    """Mean compute per invocation of a node over all trials (each trial's mean weighted by its invocations)."""
    return weighted_mean((t.compute_mean_ms(node), t.compute_count(node)) for t in trials)


def seeds_text(trials):
    """A compact list of the seeds (and goals) trials ran: '10000-10004 at (5,0); 10000-10004 at (4,2)'."""
    by_goal = {}
    for t in trials:
        by_goal.setdefault(t.goal or "graph's goal", []).append(t.seed)
    parts = []
    for goal, seeds in by_goal.items():
        parts.append(f"{ranges(sorted(set(seeds)))} at ({goal})")
    return "; ".join(parts)


def ranges(seeds):
    """Sorted seeds as runs: '10000-10009', '10000-10034 every 2nd' (the goals alternate), '10000,10005'."""
    out, i = [], 0
    while i < len(seeds):
        j = i
        step = seeds[i + 1] - seeds[i] if i + 1 < len(seeds) else 0
        if step in (1, 2):
            while j + 1 < len(seeds) and seeds[j + 1] - seeds[j] == step:
                j += 1
        if j - i >= 2 or (step == 1 and j > i):
            out.append(f"{seeds[i]}-{seeds[j]}" + (" every 2nd" if step == 2 else ""))
        else:
            j = i
            out.append(str(seeds[i]))
        i = j + 1
    return ",".join(out)


def alternating_goal_trials(n, first_seed=REPORT_SEED):
    """n trials on seeds first_seed.., the goal alternating (5,0), (4,2), ...: the thesis' 35 recorded vision
    trials covered both goals, so the perception experiments do too."""
    return [(first_seed + i, GOALS[i % 2]) for i in range(n)]


def fmt(x, digits=1):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    return f"{x:.{digits}f}"


def markdown_table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    for r in rows:
        lines.append("| " + " | ".join(str(c) for c in r) + " |")
    return "\n".join(lines)


def write_outputs(out_dir, title, notes, table, results):
    """table.md (title, the notes, the table, when and how long it ran) and results.json; returns the markdown. A run
    stopped by a signal (results["interrupted"], from header()) says so first."""
    if results.get("interrupted"):
        stopped = stopped_text(results["interrupted"], results["runs_finished"], results["runs_planned"])
        notes = [f"**Partial: {stopped}; the table and figures hold the finished runs only.**"] + notes
    ran = (f"Ran {results.get('started', '?')} at commit {results.get('git_commit', '?')}: "
           f"{fmt_duration(results.get('runtime_s', 0))} (min:s) for {len(results.get('trials', [])) or 1} pushflow "
           f"run(s); `cmake --build` processes running at the start / end: {results.get('builds_running_at_start')} / "
           f"{results.get('builds_running_at_end')}.")
    md = f"# {title}\n\n" + "".join(f"{n}\n\n" for n in notes) + table + "\n\n" + ran + "\n"
    with open(os.path.join(out_dir, "table.md"), "w") as f:
        f.write(md)
    with open(os.path.join(out_dir, "results.json"), "w") as f:
        json.dump(results, f, indent=1, default=_json_default, allow_nan=False)
    return md


def _json_default(o):
    raise TypeError(f"not JSON: {o!r}")


def clean_nan(o):
    """NaN is not JSON: None instead."""
    if isinstance(o, float):
        return None if math.isnan(o) or math.isinf(o) else o
    if isinstance(o, dict):
        return {k: clean_nan(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [clean_nan(v) for v in o]
    return o


def header(size, runner, extra=None):
    """The common part of results.json."""
    info = {
        "experiment": runner.name, "size": size,
        "pushflow": os.path.relpath(runner.pushflow, REPO) if runner.pushflow.startswith(REPO) else runner.pushflow,
        "git_commit": _git_commit(), "host_cpus": os.cpu_count(),
        "started": time.strftime("%Y-%m-%d %H:%M:%S", time.localtime(time.time() - (time.monotonic() - runner.started))),
        "runtime_s": round(time.monotonic() - runner.started, 1),
        "builds_running_at_start": runner.builds_at_start, "builds_running_at_end": builds_running(),
    }
    if runner.stop.received:
        info.update(interrupted=runner.stop.signal_name, runs_planned=runner.runs_planned,
                    runs_finished=runner.runs_finished)
    if extra:
        info.update(extra)
    return info


def stopped_text(signal_name, finished, planned):
    return f"stopped by {signal_name} after {finished} of {planned} runs"


def builds_running():
    """How many `cmake --build` processes run now: timing figures measured beside a build are noisier."""
    try:
        r = subprocess.run(["pgrep", "-f", "cmake --build"], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                           text=True)
        return len(r.stdout.split())
    except OSError:
        return 0


def _git_commit():
    try:
        return subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=REPO, stdout=subprocess.PIPE,
                              stderr=subprocess.DEVNULL, text=True).stdout.strip()
    except OSError:
        return ""


def matplotlib_pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt
