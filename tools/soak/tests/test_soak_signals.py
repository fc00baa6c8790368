"""soak.py stopped by SIGINT or SIGTERM, or by an error, with pushflow_test_double.py as pushflow (run by ctest:
soak_signals_unit): it writes table.md, results.json and summary.json of the finished trials, marked as stopped,
exits 130 / 143, and leaves no trial's process group behind; and a soak into the folder of a soak whose binary still
runs replaces the copy instead of failing with "Text file busy"."""

import filecmp
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest
from unittest import mock

HERE = os.path.dirname(os.path.abspath(__file__))
SOAK = os.path.join(os.path.dirname(HERE), "soak.py")
DOUBLE = os.path.join(HERE, "pushflow_test_double.py")
sys.path.insert(0, os.path.dirname(HERE))
import soak  # noqa: E402
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(HERE)), "experiments", "tests"))
from process_testing import alive, ignore_sigint, read, signal_when, wait_for  # noqa: E402


class SoakStopTest(unittest.TestCase):
    """4 trials, 2 at a time, on seeds 10000..10003; the trials of seeds 10002 and 10003 hang."""

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.state = os.path.join(self.tmp.name, "state")
        self.out = os.path.join(self.tmp.name, "out")
        os.makedirs(self.state)
        self.env = dict(os.environ, PUSHFLOW_TEST_DOUBLE_DIR=self.state,
                        PUSHFLOW_TEST_DOUBLE_HANG_SEEDS="10002,10003")
        self.args = ["--trials", "4", "--jobs", "2", "--nice", "0", "--no-snapshot", "--pushflow", DOUBLE,
                     "--out", self.out]

    def tearDown(self):
        for pid in self.pids():
            if alive(pid):
                os.kill(pid, signal.SIGKILL)
        self.tmp.cleanup()

    def pids(self):
        return [int(p) for name in os.listdir(self.state) for p in read(os.path.join(self.state, name)).split()]

    def both_hang(self):
        return len([n for n in os.listdir(self.state) if n.startswith("hanging.")]) == 2

    def stop(self, sig, preexec_fn=None):
        rc, stderr = signal_when([sys.executable, SOAK] + self.args, self.env, self.both_hang, sig, preexec_fn)
        self.assertIsNotNone(rc, "the hanging trials never started")
        return rc, stderr

    def check_stopped(self, rc, stderr, name, code):
        self.assertEqual(rc, code, stderr)
        self.assertNotIn("Traceback", stderr)
        self.assertIn(f"stopped by {name} after 2 of 4 trials", stderr)
        self.assertEqual(wait_for(lambda: [p for p in self.pids() if alive(p)] == [], 5), True,
                         f"left running: {[p for p in self.pids() if alive(p)]}")
        for name_json in ("results.json", "summary.json"):
            results = json.loads(read(os.path.join(self.out, name_json)))
            self.assertEqual(results["interrupted"], name, name_json)
            self.assertEqual((results["trials_finished"], results["trials_total"]), (2, 4), name_json)
            self.assertEqual(sorted(t["seed"] for t in results["trials"]), [10000, 10001], name_json)
            self.assertEqual([t["problems"] for t in results["trials"]], [[], []], name_json)
        table = read(os.path.join(self.out, "table.md"))
        self.assertIn(f"stopped by {name} after 2 of 4 trials", table)
        self.assertIn("2 of 2 finished trials passed every check", table)

    def test_sigterm_writes_the_finished_trials_and_exits_143(self):
        rc, stderr = self.stop(signal.SIGTERM)
        self.check_stopped(rc, stderr, "SIGTERM", 143)

    def test_sigint_stops_it_where_it_was_inherited_as_ignored(self):
        rc, stderr = self.stop(signal.SIGINT, preexec_fn=ignore_sigint)
        self.check_stopped(rc, stderr, "SIGINT", 130)

    def test_an_error_stops_the_running_trials(self):
        """A check that fails with an exception (here: a stand-in for a bug) ends the soak at once, trials and all."""
        def a_bug(profile, metrics):
            time.sleep(0.5)  # while the trial of seed 10002 hangs
            raise RuntimeError("a bug in a check")
        started = time.monotonic()
        with mock.patch.dict(os.environ, self.env), mock.patch.object(soak, "accounting_problems", a_bug):
            self.args[1] = "3"  # seeds 10000..10002: two finish, the third hangs
            with self.assertRaisesRegex(RuntimeError, "a bug in a check"):
                soak.main(self.args)
        self.assertLess(time.monotonic() - started, 20)  # not the hanging trial's 60 s
        self.assertTrue(wait_for(lambda: [p for p in self.pids() if alive(p)] == [], 5),
                        f"left running: {[p for p in self.pids() if alive(p)]}")
        self.assertEqual(signal.getsignal(signal.SIGTERM), signal.SIG_DFL)

    def test_a_finished_soak_writes_no_stop_mark(self):
        env = dict(self.env)
        del env["PUSHFLOW_TEST_DOUBLE_HANG_SEEDS"]
        r = subprocess.run([sys.executable, SOAK] + self.args, env=env, stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True, timeout=60)
        self.assertEqual(r.returncode, 0, r.stderr)
        results = json.loads(read(os.path.join(self.out, "results.json")))
        self.assertNotIn("interrupted", results)
        self.assertEqual(len(results["trials"]), 4)
        self.assertNotIn("stopped by", read(os.path.join(self.out, "table.md")))


class SnapshotTest(unittest.TestCase):
    def test_the_copy_of_a_running_binary_is_replaced(self):
        """A soak into a folder whose copied pushflow still runs (another soak's trial): the new copy replaces it."""
        with tempfile.TemporaryDirectory() as tmp:
            build = os.path.join(tmp, "build")
            for sub in ("bin", "lib", "plugins"):
                os.makedirs(os.path.join(build, sub))
            shutil.copy2(shutil.which("sleep"), os.path.join(build, "bin", "pushflow"))
            shutil.copy2(shutil.which("sleep"), os.path.join(build, "lib", "libstand_in.so"))
            args = mock.Mock(pushflow=os.path.join(build, "bin", "pushflow"), plugin_path=[],
                             out=os.path.join(tmp, "out"))
            soak.snapshot_build(args)
            running = subprocess.Popen([args.pushflow, "30"])
            try:
                args.pushflow, args.plugin_path = os.path.join(build, "bin", "pushflow"), []
                soak.snapshot_build(args)  # a copy over it: OSError: [Errno 26] Text file busy
                self.assertTrue(filecmp.cmp(args.pushflow, os.path.join(build, "bin", "pushflow"), shallow=False))
            finally:
                running.kill()
                running.wait()


if __name__ == "__main__":
    unittest.main()
