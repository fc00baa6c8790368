"""experiment.py stopped by SIGINT or SIGTERM, with pushflow_test_double.py as pushflow: it writes the finished runs'
table.md, results.json and run table, marked as stopped, exits 130 / 143 and leaves no run (or a run's child) behind.
Failed runs do not stop the sweep: they are listed, and the sweep exits 3. Also StopSignals on its own."""

import json
import os
import signal
import subprocess
import tempfile
import unittest

from pushflow_tools.signals import StopSignals
from pushflow_tools.tests.process_testing import (DOUBLE, EXPERIMENT, alive, ignore_sigint, processes_with_env, read,
                                                  signal_when, wait_for)


def run_table_states(out):
    """The state column of OUT/runs.md, row by row."""
    rows = [line.split("|") for line in read(os.path.join(out, "runs.md")).splitlines()
            if line.startswith("| ") and not line.startswith("| #")]
    return [r[3].strip() for r in rows]


class ExperimentSignalsTest(unittest.TestCase):
    """roi --tiny: 3 runs, one at a time."""

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.state = os.path.join(self.tmp.name, "state")
        self.out = os.path.join(self.tmp.name, "out")
        os.makedirs(self.state)
        self.env = dict(os.environ, PUSHFLOW_TEST_DOUBLE_DIR=self.state)
        self.command = [EXPERIMENT, "roi", "--tiny", "--pushflow", DOUBLE, "--out", self.out]

    def tearDown(self):
        for pid in self.left_running():
            os.kill(pid, signal.SIGKILL)
        self.tmp.cleanup()

    def left_running(self):
        return processes_with_env(f"PUSHFLOW_TEST_DOUBLE_DIR={self.state}")

    def hanging(self):
        return [n for n in os.listdir(self.state) if n.startswith("hanging.")]

    def interrupt(self, sig, preexec_fn=None):
        """The third run hangs; sig once it does. Returns (exit code, stderr)."""
        env = dict(self.env, PUSHFLOW_TEST_DOUBLE_HANG_FROM="3")
        rc, stderr = signal_when(self.command, env, self.hanging, sig, preexec_fn)
        self.assertIsNotNone(rc, "the third run never started")
        return rc, stderr

    def check_partial(self, rc, stderr, name, code):
        self.assertEqual(rc, code, stderr)
        self.assertNotIn("Traceback", stderr)
        self.assertIn(f"stopped by {name} after 2 of 3 runs", stderr)
        results = json.loads(read(os.path.join(self.out, "results.json")))
        self.assertEqual(results["interrupted"], name)
        self.assertEqual((results["runs_finished"], results["runs_planned"]), (2, 3))
        self.assertEqual([t["tags"]["source"] for t in results["trials"]], ["detector", "optitrack"])
        table = read(os.path.join(self.out, "table.md"))
        self.assertIn(f"stopped by {name} after 2 of 3 runs", table)
        self.assertEqual(run_table_states(self.out), ["success", "success", "not run"])
        self.assertEqual(len(os.listdir(os.path.join(self.out, "runs"))), 4, "2 results and their profiles")
        hung_pid, child_pid = (int(p) for p in read(os.path.join(self.state, self.hanging()[0])).split())
        self.assertTrue(wait_for(lambda: not alive(hung_pid) and not alive(child_pid), 5),
                        "the stopped run or its child is left")
        self.assertTrue(wait_for(lambda: not self.left_running(), 5), f"left running: {self.left_running()}")

    def test_sigint_writes_the_finished_runs_and_exits_130(self):
        """SIGINT while the third run hangs: the two finished runs are written, marked as stopped; exit 130."""
        rc, stderr = self.interrupt(signal.SIGINT)
        self.check_partial(rc, stderr, "SIGINT", 130)

    def test_sigterm_writes_the_finished_runs_and_exits_143(self):
        """The same with SIGTERM: exit 143."""
        rc, stderr = self.interrupt(signal.SIGTERM)
        self.check_partial(rc, stderr, "SIGTERM", 143)

    def test_sigint_stops_it_where_it_was_inherited_as_ignored(self):
        """A sweep a script starts in the background (SIGINT ignored) still stops on SIGINT."""
        rc, stderr = self.interrupt(signal.SIGINT, preexec_fn=ignore_sigint)
        self.check_partial(rc, stderr, "SIGINT", 130)

    def test_a_run_that_finishes_writes_no_stop_mark(self):
        """An uninterrupted sweep: exit 0, every run in results.json and runs.md, no "stopped by"."""
        r = subprocess.run(self.command, env=self.env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                           timeout=60)
        self.assertEqual(r.returncode, 0, r.stderr)
        results = json.loads(read(os.path.join(self.out, "results.json")))
        self.assertNotIn("interrupted", results)
        self.assertEqual(len(results["trials"]), 3)
        self.assertEqual(results["sweep"]["runs_ran"], 3)
        self.assertNotIn("stopped by", read(os.path.join(self.out, "table.md")))
        self.assertEqual(run_table_states(self.out), ["success"] * 3)
        self.assertEqual(r.stderr.count("[roi "), 3, "one progress line per run")

    def test_failed_runs_are_listed_the_sweep_goes_on_and_exits_3(self):
        """A pushflow that fails every run: all three run, each is listed in table.md with its command and log, and
        the sweep exits 3. The same command again runs nothing (their results are kept); --retry-failed runs them
        again."""
        failing = os.path.join(self.tmp.name, "failing_pushflow.sh")
        with open(failing, "w") as f:
            f.write("#!/bin/sh\necho 'graph error: for the test' >&2\nexit 2\n")
        os.chmod(failing, 0o755)
        command = [EXPERIMENT, "roi", "--tiny", "--pushflow", failing, "--out", self.out]
        r = subprocess.run(command, env=self.env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                           timeout=60)
        self.assertEqual(r.returncode, 3, r.stderr)
        self.assertNotIn("Traceback", r.stderr)
        self.assertIn("3 run(s) failed", r.stderr)
        table = read(os.path.join(self.out, "table.md"))
        self.assertIn("## Failed runs (3)", table)
        self.assertEqual(table.count("graph error: for the test"), 3)
        self.assertEqual(table.count("`build/release/bin/pushflow run graphs/experiment_roi"), 3)
        self.assertEqual(run_table_states(self.out), ["failed, exit 2"] * 3)

        again = subprocess.run(command, env=self.env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               timeout=60)
        self.assertEqual(again.returncode, 3, again.stderr)
        self.assertIn("3 done before", again.stderr)
        self.assertEqual(json.loads(read(os.path.join(self.out, "results.json")))["sweep"]["runs_ran"], 0)

        retried = subprocess.run([EXPERIMENT, "roi", "--tiny", "--pushflow", DOUBLE, "--out", self.out,
                                  "--retry-failed"], env=self.env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                 text=True, timeout=60)
        self.assertEqual(retried.returncode, 0, retried.stderr)
        self.assertEqual(len(read(os.path.join(self.state, "runs.txt")).split()), 3)
        self.assertNotIn("Failed runs", read(os.path.join(self.out, "table.md")))
        self.assertEqual(run_table_states(self.out), ["success"] * 3)


class StopSignalsTest(unittest.TestCase):
    """StopSignals in this process: what it tells the runs under way, its exit code, the handlers it restores."""

    def test_a_signal_is_told_and_a_second_one_means_sigkill(self):
        """The first signal is what the runs get (and names the exit code); a second one asks for SIGKILL."""
        with StopSignals() as stop:
            self.assertEqual((stop(), stop.received, stop.exit_code), (0, False, 0))
            os.kill(os.getpid(), signal.SIGTERM)
            self.assertTrue(wait_for(lambda: stop.received, 5))
            self.assertEqual((stop(), stop.signal_name, stop.exit_code), (signal.SIGTERM, "SIGTERM", 143))
            os.kill(os.getpid(), signal.SIGINT)
            self.assertTrue(wait_for(lambda: stop() == signal.SIGKILL, 5))
            self.assertEqual((stop.signal_name, stop.exit_code), ("SIGTERM", 143))
        self.assertEqual(signal.getsignal(signal.SIGTERM), signal.SIG_DFL)
        self.assertIs(signal.getsignal(signal.SIGINT), signal.default_int_handler)

    def test_a_signal_inherited_as_ignored_is_caught_and_ignored_again_after(self):
        """SIGINT ignored before the block is caught in it (exit code 130) and ignored again after it."""
        previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
        try:
            with StopSignals() as stop:
                os.kill(os.getpid(), signal.SIGINT)
                self.assertTrue(wait_for(lambda: stop.received, 5))
                self.assertEqual((stop.signal_name, stop.exit_code), ("SIGINT", 130))
            self.assertEqual(signal.getsignal(signal.SIGINT), signal.SIG_IGN)
        finally:
            signal.signal(signal.SIGINT, previous)


if __name__ == "__main__":
    unittest.main()
