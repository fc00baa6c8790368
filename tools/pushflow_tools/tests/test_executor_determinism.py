"""The results do not depend on where the runs executed, with the real pushflow (PUSHFLOW_BIN names the binary; the
test is skipped without it): 4 runs of graphs/push_vision.pbtxt (seeds 10000..10003, goals (5,0) and (4,2) in turn,
4 s each) through the runner on the local executor one at a time, two at a time, and on a Dask LocalCluster of 2
workers end the same way with bit-identical metrics, run by run."""

import io
import json
import os
import shutil
import tempfile
import unittest
import warnings

from pushflow_tools import executors, paths
from pushflow_tools.experiments import GOALS
from pushflow_tools.runner import Runner
from pushflow_tools.runs import Trial

PUSHFLOW = os.environ.get("PUSHFLOW_BIN", "")


def trials():
    return [Trial(label=f"goal={GOALS[i % 2]} seed={10000 + i}", graph="graphs/push_vision.pbtxt", seed=10000 + i,
                  goal=GOALS[i % 2], extra_args=["--duration", "4"], timeout_s=300) for i in range(4)]


@unittest.skipUnless(PUSHFLOW, "PUSHFLOW_BIN is not set: it names the pushflow binary this test runs (ctest: "
                               "tools_executor_determinism sets it)")
class ExecutorDeterminismTest(unittest.TestCase):
    def run_on(self, name, make_executor):
        """The 4 trials through a Runner on the executor make_executor(log) into a folder of their own."""
        log = io.StringIO()
        out = tempfile.mkdtemp(prefix=f"determinism_{name}_")
        self.addCleanup(shutil.rmtree, out, True)
        executor = make_executor(log)
        try:
            ran = Runner(name, out, executor, lambda: 0, os.path.abspath(PUSHFLOW), paths.ROOT, log=log) \
                .run(trials(), keep_failed=True)
        finally:
            executor.close()
        self.assertEqual(len(ran), 4, log.getvalue())
        for t in ran:
            self.assertEqual((t.exit, t.hang, t.left_running), (0, False, False), f"{name} {t.label}: {t.log_tail}")
            self.assertTrue(t.metrics, f"{name} {t.label}: no metrics")
        return ran

    def test_local_one_and_two_at_a_time_and_dask_give_the_same_runs(self):
        """end_reason and the metrics (as JSON text, so floats compare bit for bit and NaN equals NaN) per run."""
        if not (os.path.isfile(PUSHFLOW) and os.access(PUSHFLOW, os.X_OK)):
            self.fail(f"PUSHFLOW_BIN={PUSHFLOW} is not an executable file")
        results = {
            "local 1": self.run_on("local1", lambda log: executors.LocalExecutor(1, log)),
            "local 2": self.run_on("local2", lambda log: executors.LocalExecutor(2, log)),
        }
        try:
            import distributed  # noqa: F401
        except ImportError:
            print("\ndistributed is not installed: compared the local executors only")
        else:
            with warnings.catch_warnings():  # tornado's, from inside Dask's LocalCluster
                warnings.simplefilter("ignore", DeprecationWarning)
                results["dask 2"] = self.run_on("dask2", lambda log: executors.DaskExecutor(2, None, None, log))

        def outcome(t):
            return t.seed, t.goal, t.end_reason, json.dumps(t.metrics, sort_keys=True)
        reference = [outcome(t) for t in results["local 1"]]
        for name, ran in results.items():
            for ref, got in zip(reference, (outcome(t) for t in ran)):
                with self.subTest(executor=name, seed=ref[0]):
                    self.assertEqual(ref, got)


if __name__ == "__main__":
    unittest.main()
