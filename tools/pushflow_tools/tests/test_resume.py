"""An interrupted sweep goes on where it stopped, with pushflow_test_double.py as pushflow: SIGINT once some runs
finished and one hangs (exit 130), then the same command again (exit 0) runs only the runs without a result, and
what it writes equals what an uninterrupted sweep into another folder writes: the same table and the same trials
(seeds, ends, metrics). The commands are not compared: some experiments put their output folder into a run's
overrides."""

import json
import os
import signal
import subprocess
import tempfile
import unittest

from pushflow_tools.tests.process_testing import (DOUBLE, EXPERIMENT, SOAK, processes_with_env, read, signal_when,
                                                  wait_for)


def without_ran_line(table_md):
    """table.md less its last line ("Ran <date> at commit ...: <time> on <executor>.")."""
    head, last = table_md.rstrip("\n").rsplit("\n", 1)
    assert last.startswith("Ran "), last
    return head


def markdown_rows(md, drop_column=None):
    """The rows of the markdown tables in md (header rows included), a column of the given header left out."""
    rows, drop = [], None
    for line in md.splitlines():
        if not line.startswith("|"):
            drop = None
            continue
        cells = [c.strip() for c in line.strip("|").split("|")]
        if drop is None and drop_column in cells:
            drop = cells.index(drop_column)
        rows.append([c for i, c in enumerate(cells) if i != drop])
    return rows


class ResumeTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)
        self.states = []

    def tearDown(self):
        for state in self.states:
            for pid in processes_with_env(f"PUSHFLOW_TEST_DOUBLE_DIR={state}"):
                os.kill(pid, signal.SIGKILL)

    def state(self, name):
        """A folder for the test double's records of one command; returns (folder, environment)."""
        d = os.path.join(self.tmp.name, name)
        os.makedirs(d)
        self.states.append(d)
        return d, dict(os.environ, PUSHFLOW_TEST_DOUBLE_DIR=d)

    def run_to_the_end(self, command, env):
        r = subprocess.run(command, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=120)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertNotIn("Traceback", r.stderr)
        return r

    def interrupt(self, command, env, hanging):
        """command with the given seeds hanging; SIGINT once `hanging` runs hang. Checks exit 130 and that nothing
        of it is left."""
        state = env["PUSHFLOW_TEST_DOUBLE_DIR"]
        rc, stderr = signal_when(command, env, lambda: len([n for n in os.listdir(state) if n.startswith("hanging.")])
                                 == hanging, signal.SIGINT)
        self.assertIsNotNone(rc, "the hanging runs never started")
        self.assertEqual(rc, 130, stderr)
        self.assertTrue(wait_for(lambda: not processes_with_env(f"PUSHFLOW_TEST_DOUBLE_DIR={state}"), 5),
                        "a run of the interrupted sweep is left")
        return stderr

    def runs_of(self, state):
        return len(read(os.path.join(state, "runs.txt")).split())

    def test_an_interrupted_experiment_goes_on_where_it_stopped(self):
        """roi at its default size (18 runs: 6 seeds x 3 sources), one at a time; the first run of seed 10003 hangs,
        SIGINT after the three before it. The same command again runs the other 15 and leaves table.md and
        results.json's trials as an uninterrupted sweep does."""
        whole, resumed = os.path.join(self.tmp.name, "whole"), os.path.join(self.tmp.name, "resumed")
        state, env = self.state("state_whole")
        self.run_to_the_end([EXPERIMENT, "roi", "--pushflow", DOUBLE, "--out", whole], env)
        self.assertEqual(self.runs_of(state), 18)

        command = [EXPERIMENT, "roi", "--pushflow", DOUBLE, "--out", resumed]
        state, env = self.state("state_interrupted")
        stderr = self.interrupt(command, dict(env, PUSHFLOW_TEST_DOUBLE_HANG_SEEDS="10003"), hanging=1)
        self.assertIn("stopped by SIGINT after 3 of 18 runs", stderr)
        self.assertEqual(self.runs_of(state), 4, "3 finished, 1 stopped")
        interrupted = json.loads(read(os.path.join(resumed, "results.json")))
        self.assertEqual([t["seed"] for t in interrupted["trials"]], [10000, 10001, 10002])

        state, env = self.state("state_resumed")
        r = self.run_to_the_end(command, env)
        self.assertIn("18 runs: 3 done before", r.stderr)
        self.assertEqual(self.runs_of(state), 15, "the finished runs ran again")
        a, b = (json.loads(read(os.path.join(d, "results.json"))) for d in (whole, resumed))
        self.assertNotIn("interrupted", b)
        self.assertEqual((b["sweep"]["runs_resumed"], b["sweep"]["runs_ran"]), (3, 15))
        self.assertEqual(without_ran_line(read(os.path.join(whole, "table.md"))),
                         without_ran_line(read(os.path.join(resumed, "table.md"))))

        def trials(results):
            return [{k: t[k] for k in ("label", "seed", "goal", "tags", "exit", "end_reason", "end", "metrics",
                                       "compute_ms")} for t in results["trials"]]
        self.assertEqual(len(trials(b)), 18)
        self.assertEqual(trials(a), trials(b))
        self.assertEqual(a["summary"], b["summary"])
        self.assertEqual(len({t["metrics"]["accuracy.add_mm"] for t in b["trials"]}), 6, "the seeds' metrics differ")
        self.assertEqual(read(os.path.join(resumed, "runs.md")).count("| success |"), 18)

    def test_an_interrupted_soak_goes_on_where_it_stopped_on_another_executor(self):
        """4 trials, 2 at a time; seeds 10002 and 10003 hang, SIGINT while they do. The same soak again, on a Dask
        LocalCluster this time, runs those two and leaves the table and the trials of an uninterrupted soak."""
        whole, resumed = os.path.join(self.tmp.name, "whole"), os.path.join(self.tmp.name, "resumed")
        args = ["--trials", "4", "--pushflow", DOUBLE]
        state, env = self.state("state_whole")
        self.run_to_the_end([SOAK, *args, "--jobs", "2", "--out", whole], env)
        self.assertEqual(self.runs_of(state), 4)

        state, env = self.state("state_interrupted")
        stderr = self.interrupt([SOAK, *args, "--jobs", "2", "--out", resumed],
                                dict(env, PUSHFLOW_TEST_DOUBLE_HANG_SEEDS="10002,10003"), hanging=2)
        self.assertIn("stopped by SIGINT after 2 of 4 trials", stderr)

        state, env = self.state("state_resumed")
        r = self.run_to_the_end([SOAK, *args, "--executor", "dask", "--workers", "2", "--out", resumed], env)
        self.assertIn("4 runs: 2 done before", r.stderr)
        self.assertEqual(self.runs_of(state), 2)
        a, b = (json.loads(read(os.path.join(d, "results.json"))) for d in (whole, resumed))
        self.assertNotIn("interrupted", b)
        self.assertEqual((b["sweep"]["executor"], b["sweep"]["runs_resumed"], b["sweep"]["runs_ran"]), ("dask", 2, 2))

        def trials(results):
            return [{k: t[k] for k in ("index", "seed", "graph", "fault", "goal", "exit", "end", "end_reason",
                                       "metrics", "problems")} for t in results["trials"]]
        self.assertEqual(trials(a), trials(b))
        self.assertEqual(a["summary"], b["summary"])
        self.assertEqual(*(markdown_rows(read(os.path.join(d, "table.md")), drop_column="max wall (s)")
                           for d in (whole, resumed)))
        self.assertEqual(read(os.path.join(resumed, "runs.md")).count("| success |"), 4)


if __name__ == "__main__":
    unittest.main()
