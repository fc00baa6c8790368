"""soak.py's command line, with pushflow_test_double.py as pushflow (run by ctest: soak_cli_unit): numbers out of
range, a pushflow that is not there and a missing graph are refused naming the option, before anything runs; --jobs
above the CPU count is cut to it with a warning; progress comes at once and for each trial as it ends."""

import json
import os
import signal
import subprocess
import sys
import tempfile
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SOAK = os.path.join(os.path.dirname(HERE), "soak.py")
DOUBLE = os.path.join(HERE, "pushflow_test_double.py")


class SoakCommandLineTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)
        self.state = os.path.join(self.tmp.name, "state")
        self.out = os.path.join(self.tmp.name, "out")
        os.makedirs(self.state)
        self.env = dict(os.environ, PUSHFLOW_TEST_DOUBLE_DIR=self.state)

    def soak(self, *args, env=None):
        return subprocess.run([sys.executable, SOAK, "--no-snapshot", "--pushflow", DOUBLE, "--out", self.out,
                               "--nice", "0", *args], env=env or self.env, stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True, timeout=60)

    def test_numbers_out_of_range_are_refused_naming_the_option(self):
        cases = [("--duration", "-1"), ("--duration", "nan"), ("--duration", "inf"), ("--duration", "x"),
                 ("--timeout-s", "0"), ("--timeout-s", "-5"), ("--timeout-s", "nan"), ("--timeout-s", "inf"),
                 ("--trials", "0"), ("--trials", "-3"), ("--trials", "2.5"), ("--jobs", "0"), ("--jobs", "-1"),
                 ("--nice", "-1"), ("--nice", "20"), ("--seed", "-1"), ("--pushflow", "/no/pushflow"),
                 ("--graphs", "graphs/no_graph.pbtxt")]
        for option, value in cases:
            with self.subTest(option=option, value=value):
                r = self.soak("--trials", "2", option, value)
                self.assertEqual(r.returncode, 1, r.stderr)
                self.assertIn(f"argument {option}", r.stderr)
                self.assertIn(value, r.stderr)
                self.assertNotIn("Traceback", r.stderr)
                self.assertEqual(os.listdir(self.state), [], "a trial ran")
                self.assertFalse(os.path.exists(self.out), "--out was made")

    def test_jobs_above_the_cpu_count_are_cut_to_it_with_a_warning(self):
        cpus = len(os.sched_getaffinity(0))
        r = self.soak("--trials", str(cpus + 1), "--jobs", "1000")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn(f"--jobs 1000 is more than the {cpus} CPU", r.stderr)
        with open(os.path.join(self.out, "results.json")) as f:
            self.assertEqual(json.load(f)["jobs"], cpus)

    def test_progress_comes_before_the_first_trial_ends_and_for_each_trial_as_it_ends(self):
        """Trial 0 hangs: the start line and trial 1's line come while it does."""
        if len(os.sched_getaffinity(0)) < 2:
            self.skipTest("needs 2 CPUs for 2 trials at a time")
        env = dict(self.env, PUSHFLOW_TEST_DOUBLE_HANG_SEEDS="10000")
        proc = subprocess.Popen([sys.executable, SOAK, "--no-snapshot", "--pushflow", DOUBLE, "--out", self.out,
                                 "--nice", "0", "--trials", "2", "--jobs", "2"], env=env, stdout=subprocess.DEVNULL,
                                stderr=subprocess.PIPE, text=True)
        try:
            first = proc.stderr.readline()
            self.assertIn("2 trials", first)
            second = proc.stderr.readline()
            self.assertIn("seed=10001", second)
            self.assertIsNone(proc.poll())
        finally:
            proc.send_signal(signal.SIGTERM)
            proc.communicate(timeout=30)
            proc.stderr.close()
        self.assertEqual(proc.returncode, 143)


if __name__ == "__main__":
    unittest.main()
