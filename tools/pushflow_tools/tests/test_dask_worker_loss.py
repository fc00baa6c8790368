"""A Dask worker killed under a run, with pushflow_test_double.py as pushflow: soak.py on a LocalCluster of 2 workers,
the run of seed 10001 slow; the test kills (SIGKILL) the worker process that started it. The run dies with its
worker, the scheduler runs it again on a worker, the sweep ends with exit 0, and the run table and results.json say
the run started twice and one run was retried after a lost worker. Nothing of the sweep is left running."""

import json
import os
import signal
import subprocess
import tempfile
import time
import unittest

from pushflow_tools.tests.process_testing import (DOUBLE, SOAK, alive, parent_pid, processes_with_env, read,
                                                  wait_for)

try:
    import distributed  # noqa: F401
except ImportError:
    distributed = None


@unittest.skipIf(distributed is None, "needs Dask distributed (apt-get install python3-distributed)")
class DaskWorkerLossTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)
        self.state = os.path.join(self.tmp.name, "state")
        self.out = os.path.join(self.tmp.name, "out")
        os.makedirs(self.state)
        self.marker = f"PUSHFLOW_TEST_DOUBLE_DIR={self.state}"

    def tearDown(self):
        for pid in processes_with_env(self.marker):
            os.kill(pid, signal.SIGKILL)

    def slow_runs(self):
        return sorted((os.stat(os.path.join(self.state, n)).st_mtime, int(n.split(".")[1]))
                      for n in os.listdir(self.state) if n.startswith("slow."))

    def test_a_run_whose_worker_is_killed_runs_again_and_the_sweep_completes(self):
        """SIGKILL to the worker process under the slow run: exit 0, the run started 2 times, 1 run retried."""
        env = dict(os.environ, PUSHFLOW_TEST_DOUBLE_DIR=self.state, PUSHFLOW_TEST_DOUBLE_SLOW_SEEDS="10001",
                   PUSHFLOW_TEST_DOUBLE_SLOW_S="3")
        proc = subprocess.Popen([SOAK, "--trials", "2", "--executor", "dask", "--workers", "2", "--pushflow", DOUBLE,
                                 "--out", self.out], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                text=True)
        try:
            self.assertTrue(wait_for(lambda: self.slow_runs() or proc.poll() is not None, 90),
                            "the slow run never started")
            self.assertIsNone(proc.poll(), "the soak ended before the slow run did")
            run = self.slow_runs()[0][1]
            worker = parent_pid(run)
            self.assertNotEqual(worker, proc.pid, "the run's parent is the soak itself")
            self.assertIn("multiprocessing", read(f"/proc/{worker}/cmdline"), "the run's parent is no Dask worker")
            killed_at = time.monotonic()
            os.kill(worker, signal.SIGKILL)
            self.assertTrue(wait_for(lambda: not alive(run), 10), "the run outlived its worker")
            stdout, stderr = proc.communicate(timeout=120)
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.communicate()
        self.assertEqual(proc.returncode, 0, stderr)
        self.assertNotIn("Traceback", stderr)
        self.assertIn("seed=10001: success", stderr)
        self.assertIn("started 2 times (a worker was lost under it)", stderr)
        self.assertGreater(time.monotonic() - killed_at, 2.5, "the second start slept its 3 s too")
        self.assertEqual(len(self.slow_runs()), 2, "the slow run started twice")

        table = [[c.strip() for c in line.strip("|").split("|")]
                 for line in read(os.path.join(self.out, "runs.md")).splitlines() if "seed=" in line]
        self.assertEqual({row[1].rsplit("seed=", 1)[1]: (row[2], row[3]) for row in table},
                         {"10000": ("success", "1"), "10001": ("success", "2")}, "runs.md: state and starts")
        runs_dir = os.path.join(self.out, "runs")
        attempts = {}
        for name in os.listdir(runs_dir):
            if not name.endswith(".profile.json"):
                with open(os.path.join(runs_dir, name)) as f:
                    result = json.load(f)
                attempts[result["seed"]] = result["attempts"]
        self.assertEqual(attempts, {10000: 1, 10001: 2}, "the result files")
        with open(os.path.join(self.out, "results.json")) as f:
            results = json.load(f)
        self.assertEqual(results["sweep"]["executor"], "dask")
        self.assertEqual(results["sweep"]["runs_retried_after_a_lost_worker"], 1)
        self.assertEqual((results["sweep"]["runs_ran"], results["sweep"]["runs_failed"]), (2, 0))
        self.assertEqual([t["problems"] for t in results["trials"]], [[], []])
        self.assertTrue(wait_for(lambda: not processes_with_env(self.marker), 10),
                        f"left running: {processes_with_env(self.marker)}")


if __name__ == "__main__":
    unittest.main()
