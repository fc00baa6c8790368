"""The one runner every tool's sweep goes through: trials (runs.Trial) in, the same trials filled in out.

Every run that ends leaves its result in OUT/runs/KEY.json and its profile in OUT/runs/KEY.profile.json (KEY: a hash
of the graph, seed and overrides, so the same run has the same file whichever command planned it). OUT/runs.md is
the run table: each run, its state, where it ran, how often it started and its result file. Running the same
sweep again runs only the runs without a result file: after SIGINT, a crash of this process or a lost worker, the
sweep goes on where it stopped. Runs that failed (an error exit, a hang) are run again only with retry_failed.

A failed run is listed with its command and its log, and the sweep goes on.
"""

import json
import os
import sys
import time

from . import runs
from .paths import relative_to_root
from .report import fmt_duration, git_commit, markdown_table

TABLE_EVERY_S = 30  # the run table is rewritten this often while a sweep runs (and at its start and end)


class Runner:
    def __init__(self, name, out_dir, executor, stop, pushflow, root, log=None, retry_failed=False, env=None,
                 nice=0):
        self.name = name
        self.out_dir = out_dir
        self.executor = executor
        self.stop = stop
        self.pushflow = pushflow
        self.root = root
        self.log = log or sys.stderr  # this process' stderr when the runner starts, not when it was imported
        self.retry_failed = retry_failed
        self.env = env or {}
        self.nice = nice
        self.started = time.monotonic()
        self.started_wall = time.time()
        self.commit = git_commit()  # what ran is the tree at the start
        self.planned = []      # every trial of every run() call
        self.failed = []       # the failed trials (an error exit, a hang, a run that could not be run)
        self.resumed = 0       # runs whose result an earlier sweep left
        self.ran = 0           # runs this sweep ran to their end
        self.retried = 0       # runs that started again after their worker was lost
        os.makedirs(os.path.join(out_dir, "runs"), exist_ok=True)

    @property
    def runs_planned(self):
        return len(self.planned)

    @property
    def runs_finished(self):
        return sum(t.done for t in self.planned)

    def result_path(self, trial, profile=False):
        return os.path.join(self.out_dir, "runs", trial.key() + (".profile.json" if profile else ".json"))

    def run(self, trials, keep_failed=False):
        """Runs what has no result yet; returns the trials that ended (in plan order), the failed ones only with
        keep_failed. After a stop signal: those that ended before it."""
        self.planned += trials
        by_key = {}
        for t in trials:
            by_key.setdefault(t.key(), []).append(t)
        todo = []
        for key, same in by_key.items():
            if self._load(same[0]) and not (self.retry_failed and same[0].failed):
                for t in same[1:]:
                    t.take(same[0].result_json(), same[0].profile)
                self.resumed += 1
            else:
                todo.append(key)
        print(f"[{self.name}] {len(by_key)} runs: {len(by_key) - len(todo)} done before (their results are in "
              f"{relative_to_root(self.out_dir)}/runs), {len(todo)} to run on {self.executor.description}",
              file=self.log, flush=True)
        self.write_table()
        t0 = written = time.monotonic()
        specs = [(key, runs.spec_of(by_key[key][0], self.pushflow, self.root, self.nice, self.env)) for key in todo]
        done = 0
        results = self.executor.run(specs, self.stop)
        try:
            for key, result, attempts in results:
                if isinstance(result, dict) and result.get("stopped"):
                    continue
                same = by_key[key]
                if isinstance(result, Exception):  # never ran to an end: no result file, a later sweep tries again
                    for t in same:
                        t.exit, t.log_tail, t.attempts = -1, f"{type(result).__name__}: {result}", attempts
                else:
                    result["attempts"] = attempts
                    for t in same:
                        t.take(result, result["profile"])
                    self._save(same[0])
                    self.ran += 1
                if attempts > 1:
                    self.retried += 1
                done += 1
                self._progress(same[0], done, len(todo), t0, attempts)
                if time.monotonic() - written > TABLE_EVERY_S:
                    self.write_table()
                    written = time.monotonic()
        finally:
            results.close()  # after an error here: the executor ends the runs under way
            self.write_table()
        self.failed += [t for t in trials if t.done and t.failed]
        return [t for t in trials if t.done and (keep_failed or not t.failed)]

    def _load(self, t):
        try:
            with open(self.result_path(t)) as f:
                result = json.load(f)
            with open(self.result_path(t, profile=True)) as f:
                profile = json.load(f)
        except (OSError, ValueError):
            return False
        t.take(result, profile)
        return True

    def _save(self, t):
        """The profile first, then the result: a result file is there only with its profile."""
        for path, data in ((self.result_path(t, profile=True), t.profile),
                           (self.result_path(t), t.result_json())):
            with open(path + ".tmp", "w") as f:
                json.dump(data, f)
            os.replace(path + ".tmp", path)

    def _progress(self, t, done, total, t0, attempts):
        elapsed = time.monotonic() - t0
        eta = elapsed / done * (total - done)
        if t.exit == -1:
            state = f"FAILED to run: {t.log_tail}"
        elif t.failed:
            state = f"FAILED ({'hang, killed' if t.hang else f'exit {t.exit}'})"
        else:
            state = t.end
        again = f", started {attempts} times (a worker was lost under it)" if attempts > 1 else ""
        print(f"[{self.name} {done:>4}/{total}] {t.label}: {state}, {t.wall_s:.1f} s{again}  (elapsed "
              f"{fmt_duration(elapsed)}, ETA {fmt_duration(eta)})", file=self.log, flush=True)

    def write_table(self):
        """OUT/runs.md: every planned run, its state and its result file."""
        rows = []
        for i, t in enumerate(self.planned):
            if not t.done:
                state = "not run"
            elif t.exit == -1:
                state = "could not run: " + t.log_tail.replace("|", "/").replace("\n", " ")
            elif t.failed:
                state = "hang" if t.hang else f"failed, exit {t.exit}"
            else:
                state = t.end
            result = f"runs/{t.key()}.json" if t.done and t.exit != -1 else "-"
            rows.append([i, t.label, state, t.attempts or "-", t.worker or "-", f"{t.wall_s:.1f}" if t.done else "-",
                         result])
        md = (f"# Run table: {self.name}\n\nEvery run of the sweep and its result file (the profile is beside it, "
              "KEY.profile.json). Running the same command again runs only the runs without a result.\n\n"
              + markdown_table(["#", "run", "state", "starts", "where", "wall (s)", "result"], rows) + "\n")
        with open(os.path.join(self.out_dir, "runs.md.tmp"), "w") as f:
            f.write(md)
        os.replace(os.path.join(self.out_dir, "runs.md.tmp"), os.path.join(self.out_dir, "runs.md"))

    def record(self):
        """What results.json says of how the sweep ran."""
        return {**self.executor.record, "runs_planned": self.runs_planned, "runs_resumed": self.resumed,
                "runs_ran": self.ran, "runs_retried_after_a_lost_worker": self.retried,
                "runs_failed": len(self.failed)}

    def failed_md(self):
        """The failed runs with their commands and logs, for a table.md."""
        if not self.failed:
            return ""
        parts = [f"## Failed runs ({len(self.failed)})\n"]
        for t in self.failed:
            what = "hang, killed" if t.hang else "could not run" if t.exit == -1 else f"exit {t.exit}"
            parts.append(f"- {t.label}: {what}\n  `{t.replay_command()}`\n\n  ```\n"
                         + "\n".join("  " + line for line in t.log_tail.splitlines()) + "\n  ```\n")
        return "\n".join(parts)
