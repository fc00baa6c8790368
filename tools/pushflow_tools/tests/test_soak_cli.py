"""soak.py's command line, with pushflow_test_double.py as pushflow: numbers out of range, a pushflow that is not
there, a missing graph and executor options that mean nothing together are refused naming the option, before
anything runs; --jobs above the CPU count is cut to it with a warning; progress comes at once and for each trial as
it ends."""

import json
import os
import signal
import subprocess
import tempfile
import unittest

from pushflow_tools.tests.process_testing import DOUBLE, SOAK


class SoakCommandLineTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)
        self.state = os.path.join(self.tmp.name, "state")
        self.out = os.path.join(self.tmp.name, "out")
        os.makedirs(self.state)
        self.env = dict(os.environ, PUSHFLOW_TEST_DOUBLE_DIR=self.state)

    def soak(self, *args, env=None):
        return subprocess.run([SOAK, "--pushflow", DOUBLE, "--out", self.out, *args], env=env or self.env,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=60)

    def test_numbers_out_of_range_are_refused_naming_the_option(self):
        """Exit 1 naming the option and the value; no trial runs, --out is not made."""
        cases = [("--duration", "-1"), ("--duration", "nan"), ("--duration", "inf"), ("--duration", "x"),
                 ("--timeout-s", "0"), ("--timeout-s", "-5"), ("--timeout-s", "nan"), ("--timeout-s", "inf"),
                 ("--trials", "0"), ("--trials", "-3"), ("--trials", "2.5"), ("--jobs", "0"), ("--jobs", "-1"),
                 ("--workers", "0"), ("--nice", "-1"), ("--nice", "20"), ("--seed", "-1"),
                 ("--pushflow", "/no/pushflow"), ("--graphs", "graphs/no_graph.pbtxt"), ("--executor", "ssh")]
        for option, value in cases:
            with self.subTest(option=option, value=value):
                r = self.soak("--trials", "2", option, value)
                self.assertEqual(r.returncode, 1, r.stderr)
                self.assertIn(f"argument {option}", r.stderr)
                self.assertIn(value, r.stderr)
                self.assertNotIn("Traceback", r.stderr)
                self.assertEqual(os.listdir(self.state), [], "a trial ran")
                self.assertFalse(os.path.exists(self.out), "--out was made")

    def test_executor_options_that_mean_nothing_together_are_refused(self):
        """--workers or a scheduler with the local executor, --jobs with dask, both ways to name a cluster, a
        scheduler file that is not there: exit 1 naming the option; nothing runs."""
        scheduler_file = os.path.join(self.tmp.name, "scheduler.json")
        with open(scheduler_file, "w") as f:
            f.write("{}")
        cases = [(["--workers", "2"], "--workers"), (["--scheduler", "tcp://127.0.0.1:1"], "--scheduler"),
                 (["--scheduler-file", scheduler_file], "--scheduler-file"),
                 (["--executor", "dask", "--jobs", "2"], "--jobs"),
                 (["--executor", "dask", "--scheduler-file", scheduler_file, "--scheduler", "tcp://127.0.0.1:1"],
                  "--scheduler"),
                 (["--executor", "dask", "--scheduler", "tcp://127.0.0.1:1", "--workers", "2"], "--workers"),
                 (["--executor", "dask", "--scheduler-file", os.path.join(self.tmp.name, "none.json")],
                  "--scheduler-file")]
        for args, option in cases:
            with self.subTest(args=args):
                r = self.soak("--trials", "2", *args)
                self.assertEqual(r.returncode, 1, r.stderr)
                self.assertIn(f"argument {option}", r.stderr)
                self.assertNotIn("Traceback", r.stderr)
                self.assertEqual(os.listdir(self.state), [], "a trial ran")

    def test_jobs_above_the_cpu_count_are_cut_to_it_with_a_warning(self):
        """--jobs 1000 with more trials than CPUs: a warning, and the CPU count in results.json."""
        cpus = len(os.sched_getaffinity(0))
        r = self.soak("--trials", str(cpus + 1), "--jobs", "1000")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn(f"--jobs 1000 is more than the {cpus} CPU", r.stderr)
        with open(os.path.join(self.out, "results.json")) as f:
            results = json.load(f)
        self.assertEqual((results["sweep"]["executor"], results["sweep"]["jobs"]), ("local", cpus))
        self.assertEqual(results["sweep"]["runs_ran"], cpus + 1)

    def test_progress_comes_before_the_first_trial_ends_and_for_each_trial_as_it_ends(self):
        """Trial 0 hangs: the start lines and trial 1's progress line (with an ETA) come while it does."""
        if len(os.sched_getaffinity(0)) < 2:
            self.skipTest("needs 2 CPUs for 2 trials at a time")
        env = dict(self.env, PUSHFLOW_TEST_DOUBLE_HANG_SEEDS="10000")
        proc = subprocess.Popen([SOAK, "--pushflow", DOUBLE, "--out", self.out, "--trials", "2", "--jobs", "2"],
                                env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        try:
            first = proc.stderr.readline()
            self.assertIn("2 trials", first)
            lines = [proc.stderr.readline() for _ in range(2)]
            self.assertIn("2 runs: 0 done before", lines[0])
            self.assertIn("local, 2 processes at a time", lines[0])
            self.assertIn("[soak    1/2]", lines[1])
            self.assertIn("seed=10001", lines[1])
            self.assertIn("ETA", lines[1])
            self.assertIsNone(proc.poll())
        finally:
            proc.send_signal(signal.SIGTERM)
            proc.communicate(timeout=30)
            proc.stderr.close()
        self.assertEqual(proc.returncode, 143)


if __name__ == "__main__":
    unittest.main()
