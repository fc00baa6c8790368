"""soak.py stopped by SIGINT or SIGTERM, or by an error, with pushflow_test_double.py as pushflow: it writes table.md,
results.json and summary.json of the finished trials, marked as stopped, exits 130 / 143, and leaves no trial's
process group behind; an error in the sweep kills the trials under way instead of waiting for them."""

import contextlib
import io
import json
import os
import signal
import subprocess
import tempfile
import time
import unittest
from unittest import mock

from pushflow_tools import runner, soak
from pushflow_tools.tests.process_testing import (DOUBLE, SOAK, ignore_sigint, processes_with_env, read, signal_when,
                                                  wait_for)


class SoakStopTest(unittest.TestCase):
    """4 trials, 2 at a time, on seeds 10000..10003; the trials of seeds 10002 and 10003 hang."""

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.state = os.path.join(self.tmp.name, "state")
        self.out = os.path.join(self.tmp.name, "out")
        os.makedirs(self.state)
        self.env = dict(os.environ, PUSHFLOW_TEST_DOUBLE_DIR=self.state,
                        PUSHFLOW_TEST_DOUBLE_HANG_SEEDS="10002,10003")
        self.args = ["--trials", "4", "--jobs", "2", "--pushflow", DOUBLE, "--out", self.out]

    def tearDown(self):
        for pid in self.left_running():
            os.kill(pid, signal.SIGKILL)
        self.tmp.cleanup()

    def left_running(self):
        return processes_with_env(f"PUSHFLOW_TEST_DOUBLE_DIR={self.state}")

    def hanging(self):
        return len([n for n in os.listdir(self.state) if n.startswith("hanging.")])

    def stop(self, sig, preexec_fn=None):
        if len(os.sched_getaffinity(0)) < 2:
            self.skipTest("needs 2 CPUs for 2 trials at a time")
        rc, stderr = signal_when([SOAK] + self.args, self.env, lambda: self.hanging() == 2, sig, preexec_fn)
        self.assertIsNotNone(rc, "the hanging trials never started")
        return rc, stderr

    def check_stopped(self, rc, stderr, name, code):
        self.assertEqual(rc, code, stderr)
        self.assertNotIn("Traceback", stderr)
        self.assertIn(f"stopped by {name} after 2 of 4 trials", stderr)
        self.assertTrue(wait_for(lambda: not self.left_running(), 5), f"left running: {self.left_running()}")
        for name_json in ("results.json", "summary.json"):
            results = json.loads(read(os.path.join(self.out, name_json)))
            self.assertEqual(results["interrupted"], name, name_json)
            self.assertEqual((results["trials_finished"], results["trials_total"]), (2, 4), name_json)
            self.assertEqual(sorted(t["seed"] for t in results["trials"]), [10000, 10001], name_json)
            self.assertEqual([t["problems"] for t in results["trials"]], [[], []], name_json)
        table = read(os.path.join(self.out, "table.md"))
        self.assertIn(f"stopped by {name} after 2 of 4 trials", table)
        self.assertIn("2 of 2 finished trials passed every check", table)
        self.assertEqual(read(os.path.join(self.out, "runs.md")).count("| not run |"), 2)

    def test_sigterm_writes_the_finished_trials_and_exits_143(self):
        """SIGTERM while two trials hang: the two finished ones are written, marked as stopped; exit 143."""
        rc, stderr = self.stop(signal.SIGTERM)
        self.check_stopped(rc, stderr, "SIGTERM", 143)

    def test_sigint_stops_it_where_it_was_inherited_as_ignored(self):
        """SIGINT to a soak started with SIGINT ignored (a background job): exit 130."""
        rc, stderr = self.stop(signal.SIGINT, preexec_fn=ignore_sigint)
        self.check_stopped(rc, stderr, "SIGINT", 130)

    def test_an_error_stops_the_running_trials(self):
        """An error in the sweep (here: writing a result fails, as on a full disk) ends the soak at once, with the
        trial that hangs (seed 10002) killed, not waited for; the signal handlers are restored."""
        def a_full_disk(self, trial):
            time.sleep(0.5)  # while the trial of seed 10002 hangs
            raise OSError(28, "No space left on device")
        started = time.monotonic()
        self.args[1] = "3"  # seeds 10000..10002: two finish, the third hangs
        log = io.StringIO()
        with mock.patch.dict(os.environ, self.env), mock.patch.object(runner.Runner, "_save", a_full_disk):
            with self.assertRaisesRegex(OSError, "No space left on device"), contextlib.redirect_stderr(log):
                soak.main(self.args)
        self.assertIn("3 runs: 0 done before", log.getvalue())
        self.assertLess(time.monotonic() - started, 20)  # not the hanging trial's 60 s, nor --timeout-s
        self.assertTrue(wait_for(lambda: not self.left_running(), 5), f"left running: {self.left_running()}")
        self.assertEqual(signal.getsignal(signal.SIGTERM), signal.SIG_DFL)

    def test_a_finished_soak_writes_no_stop_mark(self):
        """No hang: exit 0, all 4 trials written, no "stopped by"."""
        env = dict(self.env)
        del env["PUSHFLOW_TEST_DOUBLE_HANG_SEEDS"]
        r = subprocess.run([SOAK] + self.args, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                           timeout=60)
        self.assertEqual(r.returncode, 0, r.stderr)
        results = json.loads(read(os.path.join(self.out, "results.json")))
        self.assertNotIn("interrupted", results)
        self.assertEqual(len(results["trials"]), 4)
        self.assertEqual([t["problems"] for t in results["trials"]], [[]] * 4)
        self.assertNotIn("stopped by", read(os.path.join(self.out, "table.md")))


if __name__ == "__main__":
    unittest.main()
