"""A real Dask cluster as the README starts one: `dask-scheduler --scheduler-file F` and `dask-worker --scheduler-file
F --nworkers 2 --nthreads 1`, separate processes on 127.0.0.1, and experiment.py sent to it by --scheduler-file
(then by --scheduler ADDRESS), with pushflow_test_double.py as pushflow. The sweep ends with exit 0, its runs ran on
the cluster's two workers, results.json says which cluster ran it, and the second command, into the same folder,
runs nothing again."""

import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import unittest

from pushflow_tools.tests.process_testing import DOUBLE, EXPERIMENT, processes_with_env, read, wait_for

DASK_SCHEDULER, DASK_WORKER = shutil.which("dask-scheduler"), shutil.which("dask-worker")


@unittest.skipIf(not (DASK_SCHEDULER and DASK_WORKER), "needs Dask distributed (apt-get install python3-distributed)")
class DaskClusterTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)
        self.state = os.path.join(self.tmp.name, "state")
        os.makedirs(self.state)
        self.marker = f"PUSHFLOW_TEST_DOUBLE_DIR={self.state}"
        self.env = dict(os.environ, PUSHFLOW_TEST_DOUBLE_DIR=self.state)
        self.scheduler_file = os.path.join(self.tmp.name, "scheduler.json")
        self.cluster = []
        log = open(os.path.join(self.tmp.name, "cluster.log"), "a")
        self.addCleanup(log.close)
        for cmd in ([DASK_SCHEDULER, "--scheduler-file", self.scheduler_file, "--host", "127.0.0.1", "--port", "0",
                     "--no-dashboard"],
                    [DASK_WORKER, "--scheduler-file", self.scheduler_file, "--nworkers", "2", "--nthreads", "1",
                     "--host", "127.0.0.1", "--no-dashboard"]):
            if cmd[0] == DASK_WORKER:
                self.assertTrue(wait_for(lambda: os.path.exists(self.scheduler_file), 60), "no scheduler file")
            self.cluster.append(subprocess.Popen(cmd, env=self.env, stdout=subprocess.DEVNULL, stderr=log,
                                                 start_new_session=True))

    def tearDown(self):
        for proc in reversed(self.cluster):
            try:
                os.killpg(proc.pid, signal.SIGTERM)
                proc.wait(timeout=20)
            except (ProcessLookupError, subprocess.TimeoutExpired):
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait()
        for pid in processes_with_env(self.marker):
            os.kill(pid, signal.SIGKILL)

    def experiment(self, out, *cluster):
        return subprocess.run([sys.executable, EXPERIMENT, "ransac", "--tiny", "--pushflow", DOUBLE, "--out", out,
                               "--executor", "dask", *cluster], env=self.env, stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True, timeout=120)

    def test_a_sweep_on_a_running_cluster(self):
        self.assertTrue(wait_for(lambda: len(self.workers()) == 2, 60), "the two workers never joined")
        out = os.path.join(self.tmp.name, "out")
        r = self.experiment(out, "--scheduler-file", self.scheduler_file)
        self.assertEqual(r.returncode, 0, r.stderr)
        results = json.loads(read(os.path.join(out, "results.json")))
        self.assertEqual(results["sweep"]["executor"], "dask")
        self.assertFalse(results["sweep"]["local_cluster"])
        self.assertEqual(results["sweep"]["workers"], 2)
        self.assertEqual(len(results["trials"]), 2)
        # Each run ran on one of the cluster's workers, named in the run table.
        workers = {w.split()[-1] for w in (t["worker"] for t in results["trials"])}
        self.assertTrue(workers <= set(self.workers()), (workers, self.workers()))
        self.assertEqual(len(read(os.path.join(self.state, "runs.txt")).split()), 2)
        # The same sweep by the scheduler's address: everything was done, nothing runs again.
        r = self.experiment(out, "--scheduler", self.scheduler_address())
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("2 done before", r.stderr)
        self.assertEqual(len(read(os.path.join(self.state, "runs.txt")).split()), 2)

    def scheduler_address(self):
        return json.loads(read(self.scheduler_file))["address"]

    def workers(self):
        import warnings
        from distributed import Client
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DeprecationWarning)  # tornado's, under Debian's distributed
            with Client(scheduler_file=self.scheduler_file, timeout=30) as client:
                return list(client.scheduler_info()["workers"])
