"""experiment.py stopped by SIGINT or SIGTERM, with pushflow_test_double.py as pushflow (run by ctest:
experiment_signals_unit): it writes the finished runs' table.md and results.json, marked as stopped, exits 130 / 143
and leaves no run (or a run's child) behind. Also the runners' StopSignals on its own."""

import json
import os
import signal
import subprocess
import sys
import tempfile
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
sys.path.insert(0, HERE)
import common as c  # noqa: E402
from process_testing import alive, ignore_sigint, read, signal_when, wait_for  # noqa: E402

EXPERIMENT = os.path.join(os.path.dirname(HERE), "experiment.py")
DOUBLE = os.path.join(HERE, "pushflow_test_double.py")


class ExperimentSignalsTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.state = os.path.join(self.tmp.name, "state")
        self.out = os.path.join(self.tmp.name, "out")
        os.makedirs(self.state)

    def tearDown(self):
        for pid in self.recorded_pids():
            if alive(pid):
                os.kill(pid, signal.SIGKILL)
        self.tmp.cleanup()

    def recorded_pids(self):
        pids = []
        if os.path.exists(os.path.join(self.state, "runs.txt")):
            pids += [int(p) for p in read(os.path.join(self.state, "runs.txt")).split()]
        for name in os.listdir(self.state):
            if name.startswith("hanging."):
                pids += [int(p) for p in read(os.path.join(self.state, name)).split()]
        return pids

    def hanging(self):
        return [n for n in os.listdir(self.state) if n.startswith("hanging.")]

    def interrupt(self, sig, preexec_fn=None):
        """roi --tiny (3 runs) whose third run hangs; sig once it does. Returns (exit code, stderr)."""
        env = dict(os.environ, PUSHFLOW_TEST_DOUBLE_DIR=self.state, PUSHFLOW_TEST_DOUBLE_HANG_FROM="3")
        command = [sys.executable, EXPERIMENT, "roi", "--tiny", "--nice", "0", "--pushflow", DOUBLE, "--out", self.out]
        rc, stderr = signal_when(command, env, self.hanging, sig, preexec_fn)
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
        self.assertTrue(wait_for(lambda: not any(alive(p) for p in self.recorded_pids()), 5),
                        f"left running: {[p for p in self.recorded_pids() if alive(p)]}")

    def test_sigint_writes_the_finished_runs_and_exits_130(self):
        rc, stderr = self.interrupt(signal.SIGINT)
        self.check_partial(rc, stderr, "SIGINT", 130)

    def test_sigterm_writes_the_finished_runs_and_exits_143(self):
        rc, stderr = self.interrupt(signal.SIGTERM)
        self.check_partial(rc, stderr, "SIGTERM", 143)

    def test_sigint_stops_it_where_it_was_inherited_as_ignored(self):
        rc, stderr = self.interrupt(signal.SIGINT, preexec_fn=ignore_sigint)
        self.check_partial(rc, stderr, "SIGINT", 130)

    def test_a_run_that_finishes_writes_no_stop_mark(self):
        env = dict(os.environ, PUSHFLOW_TEST_DOUBLE_DIR=self.state)
        r = subprocess.run([sys.executable, EXPERIMENT, "roi", "--tiny", "--nice", "0", "--pushflow", DOUBLE,
                            "--out", self.out], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                           timeout=60)
        self.assertEqual(r.returncode, 0, r.stderr)
        results = json.loads(read(os.path.join(self.out, "results.json")))
        self.assertNotIn("interrupted", results)
        self.assertEqual(len(results["trials"]), 3)
        self.assertNotIn("stopped by", read(os.path.join(self.out, "table.md")))


class StopSignalsTest(unittest.TestCase):
    """The runners' signal handling and child stopping (common.StopSignals), in this process."""

    def sleeper(self, stop, ignore_term=False):
        code = "import signal, time\n" + ("signal.signal(signal.SIGTERM, signal.SIG_IGN)\n" if ignore_term else "") \
            + "print('ready', flush=True)\ntime.sleep(60)\n"
        proc = stop.start([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
        self.addCleanup(proc.stdout.close)
        self.assertEqual(proc.stdout.readline().strip(), "ready")
        return proc

    def test_leaving_the_block_on_an_exception_kills_the_children(self):
        with self.assertRaises(RuntimeError):
            with c.StopSignals() as stop:
                proc = self.sleeper(stop)
                raise RuntimeError("the runner failed")
        self.assertEqual(proc.wait(timeout=5), -signal.SIGKILL)

    def test_a_signal_is_passed_on_and_a_child_that_ignores_it_is_killed_after_the_grace_time(self):
        with c.StopSignals(grace_s=0.5) as stop:
            passed_on = self.sleeper(stop)
            ignoring = self.sleeper(stop, ignore_term=True)
            os.kill(os.getpid(), signal.SIGTERM)
            self.assertTrue(wait_for(lambda: stop.received, 5))
            self.assertEqual((stop.signal_name, stop.exit_code), ("SIGTERM", 143))
            self.assertEqual(passed_on.wait(timeout=5), -signal.SIGTERM)
            self.assertEqual(ignoring.wait(timeout=5), -signal.SIGKILL)
        self.assertEqual(signal.getsignal(signal.SIGTERM), signal.SIG_DFL)

    def test_no_child_starts_after_a_signal(self):
        with c.StopSignals() as stop:
            os.kill(os.getpid(), signal.SIGINT)
            self.assertTrue(wait_for(lambda: stop.received, 5))
            with self.assertRaises(c.Stopped):
                stop.start(["sleep", "60"])


if __name__ == "__main__":
    unittest.main()
