"""The trial model: one run is `pushflow run GRAPH --set executor.seed=S [--set K=V ...] [ARGS]`, and a Trial holds
what it ran and what it left: the exit, the world's end, the metrics nodes recorded, per-node compute, the wall
time, where it ran and the command that runs it again.

The seeds and settings are those `pushflow run GRAPH --trials N --set executor.seed=S0` gives its trials; a Trial is
one process, so that each leaves its own profile (and pictures).

execute() is the part that runs on an executor's worker (this machine's threads or a Dask worker): it needs the
standard library only, so a Dask worker needs pushflow installed and nothing of this package.
"""

import hashlib
import json
import math
import os
import re
import shlex
import signal
import socket
import subprocess
import tempfile
import time
from dataclasses import dataclass, field

# The world's verdict on a trial, from the run's end reason ("stopped by world: trial 0 success at ...").
_END_RE = re.compile(r"trial \d+ (success|stopped|contact lost|timeout) at")
END_NAMES = {"success": "success", "stopped": "stopped short", "contact lost": "contact lost", "timeout": "timeout"}
END_ORDER = ("success", "stopped short", "contact lost", "timeout", "unfinished")


def end_category(end_reason):
    m = _END_RE.search(end_reason)
    return END_NAMES[m.group(1)] if m else "unfinished"


@dataclass
class Trial:
    """One pushflow run: what it runs (graph, seed, goal, sets, extra_args) and, once run, what it left."""
    label: str                 # for progress lines, e.g. "it=25 goal=5,0 seed=10000"
    graph: str                 # relative to the root (graphs/...)
    seed: int
    goal: str = ""             # "x,y" or "" for the graph's own
    sets: list = field(default_factory=list)        # extra --set assignments
    extra_args: list = field(default_factory=list)  # e.g. ["--duration", "6"]
    tags: dict = field(default_factory=dict)        # the experiment's own keys (source, iterations, ...)
    timeout_s: float = 0.0     # wall-time bound of the run (0: none); past it the run is killed as a hang
    keep_stdout: bool = False
    # Filled in when it has run:
    exit: int = None
    hang: bool = False
    left_running: bool = False  # something of its process group outlived it
    end_reason: str = ""
    end: str = ""               # success / stopped short / contact lost / timeout / unfinished
    metrics: dict = field(default_factory=dict)
    profile: dict = field(default_factory=dict)      # the profiler's JSON (`pushflow run --profile`)
    wall_s: float = 0.0
    stdout: str = ""
    log_tail: str = ""          # the last lines of stderr (stdout when stderr is empty)
    worker: str = ""            # where it ran: host (and the Dask worker's address)
    attempts: int = 0           # how often it started: more than 1 when a worker was lost under it

    # What identifies a run: the same key is the same run, in this sweep or when it is run again.
    def key(self):
        spec = json.dumps([self.graph, self.seed, self.goal_sets() + list(self.sets), list(self.extra_args)])
        return hashlib.sha1(spec.encode()).hexdigest()[:16]

    def goal_sets(self):
        return [f"world.goal={self.goal}"] if self.goal else []

    def args(self):
        args = ["run", self.graph, "--set", f"executor.seed={self.seed}"]
        for s in self.goal_sets() + list(self.sets):
            args += ["--set", s]
        args += list(self.extra_args)
        if not self.keep_stdout and "--trace" not in self.extra_args and "--quiet" not in self.extra_args:
            args.append("--quiet")
        return args

    def replay_command(self, extra_sets=(), own_sets=True):
        """The command a person types (from the root) to run this trial again; own_sets=False leaves out the trial's
        own --set list (e.g. the experiment's output folders) for extra_sets to replace."""
        args = ["build/release/bin/pushflow", "run", self.graph, "--set", f"executor.seed={self.seed}"]
        for s in self.goal_sets() + (list(self.sets) if own_sets else []) + list(extra_sets):
            args += ["--set", s]
        return shlex.join(args + list(self.extra_args))

    @property
    def done(self):
        return self.exit is not None

    @property
    def failed(self):
        """It did not end by itself with exit 0 (a crash, an error exit, a hang)."""
        return self.hang or self.exit != 0

    # Shorthands of the profile.
    @property
    def nodes(self):
        return {n["name"]: n for n in self.profile.get("nodes", [])}

    @property
    def latency(self):
        return self.profile.get("latency", [])

    def metric(self, name, default=float("nan")):
        return self.metrics.get(name, default)

    def compute_mean_ms(self, node):
        n = self.nodes.get(node)
        if not n or not n.get("compute", {}).get("count"):
            return float("nan")
        return n["compute"]["mean_ns"] * 1e-6

    def compute_count(self, node):
        n = self.nodes.get(node)
        return n.get("compute", {}).get("count", 0) if n else 0

    def result_json(self):
        """What the run table keeps of it (runs/KEY.json; the profile goes beside it)."""
        return {"key": self.key(), "label": self.label, "graph": self.graph, "seed": self.seed, "goal": self.goal,
                "sets": self.sets, "extra_args": self.extra_args, "exit": self.exit, "hang": self.hang,
                "left_running": self.left_running, "wall_s": round(self.wall_s, 3), "worker": self.worker,
                "attempts": self.attempts, "log_tail": self.log_tail, "stdout": self.stdout,
                "command": self.replay_command()}

    def take(self, result, profile):
        """Fills in a result: what execute() returned (with its profile), or a result file and its profile."""
        for k in ("exit", "hang", "left_running", "wall_s", "stdout", "log_tail", "worker", "attempts"):
            setattr(self, k, result.get(k, getattr(self, k)))
        self.profile = profile or {}
        self.end_reason = self.profile.get("end_reason", "")
        self.end = end_category(self.end_reason)
        self.metrics = self.profile.get("metrics", {})
        return self

    def as_json(self):
        """The trial in an experiment's results.json."""
        return {
            "label": self.label, "graph": self.graph, "seed": self.seed, "goal": self.goal, "sets": self.sets,
            "extra_args": self.extra_args, "tags": self.tags, "exit": self.exit, "end_reason": self.end_reason,
            "end": self.end, "metrics": self.metrics, "wall_s": round(self.wall_s, 3), "worker": self.worker,
            "attempts": self.attempts,
            "compute_ms": {k: {"count": v.get("compute", {}).get("count", 0),
                               "mean": v.get("compute", {}).get("mean_ns", 0) * 1e-6,
                               "p50": v.get("compute", {}).get("p50_ns", 0) * 1e-6,
                               "p99": v.get("compute", {}).get("p99_ns", 0) * 1e-6}
                           for k, v in self.nodes.items()},
            "command": self.replay_command(),
        }


def spec_of(trial, pushflow, root, nice=0, env=None):
    """What a worker needs to run a trial: plain data, no class of this package."""
    return {"command": [pushflow] + trial.args(), "cwd": root, "env": dict(env or {}), "nice": nice,
            "timeout_s": trial.timeout_s, "keep_stdout": trial.keep_stdout}


def execute(spec, stop=lambda: 0, grace_s=10.0, poll_s=0.2):
    """Runs one spec (spec_of) to its end in a process group of its own and returns what it left: exit, hang,
    left_running, wall_s, stdout (when kept), log_tail, profile, worker.

    The run dies with the process that started it (PR_SET_PDEATHSIG), so a lost worker leaves no run behind. stop()
    is asked every poll_s: a signal number there sends it to the run's group, and SIGKILL grace_s later (or at once
    when stop() says SIGKILL); the result then has "stopped" set and is not a result."""
    if stop():
        return {"stopped": stop()}
    fd, profile_path = tempfile.mkstemp(prefix="pushflow-run-", suffix=".profile.json")
    os.close(fd)
    env = {k: v for k, v in os.environ.items() if k not in spec.get("unset_env", ())}
    env.update(spec.get("env", {}))

    def preexec():
        _die_with_parent()
        if spec.get("nice"):
            os.nice(spec["nice"])

    start = time.monotonic()
    proc = subprocess.Popen(spec["command"] + ["--profile", profile_path], cwd=spec["cwd"], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
                            preexec_fn=preexec)
    hang, stopped_by, killed_at = False, 0, None
    timeout_s = spec.get("timeout_s") or math.inf
    while True:
        try:
            stdout, stderr = proc.communicate(timeout=poll_s)
            break
        except subprocess.TimeoutExpired:
            pass
        now, asked = time.monotonic(), stop()
        if not stopped_by and asked:
            stopped_by, killed_at = asked, now + grace_s
            _signal_group(proc.pid, stopped_by)
        elif stopped_by and (now > killed_at or asked == signal.SIGKILL):
            _signal_group(proc.pid, signal.SIGKILL)
        if not hang and now - start > timeout_s:
            hang = True
            _signal_group(proc.pid, signal.SIGKILL)
    wall_s = time.monotonic() - start
    try:  # the process group must be gone: no thread or child of the run outlives it
        os.killpg(proc.pid, 0)
        left_running = True
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        left_running = False
    profile = None
    try:
        if os.path.getsize(profile_path):
            with open(profile_path) as f:
                profile = json.load(f)
    except (OSError, ValueError):
        profile = None
    finally:
        os.unlink(profile_path)
    tail = "\n".join((stderr.strip() or stdout.strip()).splitlines()[-12:])
    return {"exit": proc.returncode, "hang": hang, "left_running": left_running, "wall_s": wall_s,
            "stdout": stdout if spec.get("keep_stdout") else "", "log_tail": tail, "profile": profile,
            "worker": socket.gethostname(), "stopped": stopped_by}


def _die_with_parent():
    try:
        import ctypes
        PR_SET_PDEATHSIG = 1
        ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
    except (OSError, AttributeError):
        pass


def _signal_group(pid, sig):
    try:
        os.killpg(pid, sig)
    except (ProcessLookupError, PermissionError):
        pass


DASK_START_TOPIC = "pushflow-run-start"  # a Dask worker's event at every start of a run


def execute_on_dask_worker(spec):
    """execute() as a Dask task. A run a cancelled sweep leaves on a worker runs to its end (or dies with the worker);
    its result is dropped."""
    import dask
    from distributed import get_worker
    worker = get_worker()
    worker.log_event(DASK_START_TOPIC, {"key": worker.get_current_task()})
    # Not the tuning Dask's nanny gives its worker processes (MALLOC_TRIM_THRESHOLD_=65536 slows a pushflow run by
    # a tenth, OMP_NUM_THREADS=1 ...): a run gets the machine's environment, as on the local executor.
    nanny = {**dask.config.get("distributed.nanny.pre-spawn-environ", {}),
             **dask.config.get("distributed.nanny.environ", {})}
    spec = dict(spec, unset_env=[k for k, v in nanny.items() if os.environ.get(k) == str(v)])
    result = execute(spec)
    result["worker"] = f"{result['worker']} {worker.address}"
    return result
