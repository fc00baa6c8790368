"""The trial model (runs.Trial: its key and command line) and runs.execute(), which runs one trial's process in a
group of its own: a stop is passed on to the group (SIGKILL after the grace time), a run past its wall-time bound is
killed as a hang, a child that outlives the run is found and killed, and a stop before the start starts nothing."""

import os
import signal
import sys
import tempfile
import time
import unittest

from pushflow_tools import runs
from pushflow_tools.runs import Trial
from pushflow_tools.tests.process_testing import DOUBLE, alive, read, wait_for


def python_spec(code, timeout_s=0.0):
    """A spec whose process is `python3 -c code` (execute() appends --profile P, which the code may ignore)."""
    return {"command": [sys.executable, "-c", code], "cwd": os.getcwd(), "env": {}, "nice": 0,
            "timeout_s": timeout_s, "keep_stdout": True}


class TrialTest(unittest.TestCase):
    def test_the_key_names_the_run_and_nothing_else(self):
        """The same graph, seed, goal, sets and arguments are the same key; the label, tags and bound are not part
        of it; another seed, goal, set or argument is another key."""
        t = Trial(label="a", graph="graphs/g.pbtxt", seed=1, goal="5,0", sets=["x.y=1"], extra_args=["--duration", "6"])
        same = Trial(label="b", graph="graphs/g.pbtxt", seed=1, goal="5,0", sets=["x.y=1"],
                     extra_args=["--duration", "6"], tags={"k": 1}, timeout_s=5)
        self.assertEqual(t.key(), same.key())
        for other in (dict(seed=2), dict(goal="4,2"), dict(sets=["x.y=2"]), dict(extra_args=[]),
                      dict(graph="graphs/h.pbtxt")):
            with self.subTest(**other):
                self.assertNotEqual(t.key(), Trial(**{**dict(label="a", graph="graphs/g.pbtxt", seed=1, goal="5,0",
                                                             sets=["x.y=1"], extra_args=["--duration", "6"]),
                                                      **other}).key())

    def test_the_command_line(self):
        """seed, goal and sets as --set, the extra arguments, --quiet unless stdout is kept."""
        t = Trial(label="a", graph="graphs/g.pbtxt", seed=7, goal="4,2", sets=["x.y=1"], extra_args=["--duration", "6"])
        self.assertEqual(t.args(), ["run", "graphs/g.pbtxt", "--set", "executor.seed=7", "--set", "world.goal=4,2",
                                    "--set", "x.y=1", "--duration", "6", "--quiet"])
        t.keep_stdout = True
        self.assertNotIn("--quiet", t.args())
        self.assertEqual(t.replay_command(), "build/release/bin/pushflow run graphs/g.pbtxt --set executor.seed=7 "
                                             "--set world.goal=4,2 --set x.y=1 --duration 6")


class ExecuteTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)
        self.ready = os.path.join(self.tmp.name, "ready")

    def sleeper(self, ignore_term=False):
        """A run that writes its pid to `ready` once its handlers are set, and sleeps."""
        return ("import os, signal, time\n" + ("signal.signal(signal.SIGTERM, signal.SIG_IGN)\n" if ignore_term else "")
                + f"open({self.ready!r}, 'w').write(str(os.getpid()))\ntime.sleep(60)\n")

    def stop_once_ready(self, sig):
        return lambda: sig if os.path.exists(self.ready) else 0

    def test_a_run_with_its_profile(self):
        """The test double as the run: exit 0, its profile read back (and its file removed), the metrics there."""
        spec = runs.spec_of(Trial(label="a", graph="graphs/g.pbtxt", seed=10003), DOUBLE, os.getcwd())
        result = runs.execute(spec)
        self.assertEqual((result["exit"], result["hang"], result["left_running"], result["stopped"]),
                         (0, False, False, 0))
        self.assertEqual(result["profile"]["metrics"]["accuracy.add_mm"], 1 + 10003 % 7)
        t = Trial(label="a", graph="graphs/g.pbtxt", seed=10003).take(result, result["profile"])
        self.assertEqual((t.end, t.failed), ("success", False))

    def test_a_stop_is_passed_on_to_the_run(self):
        """stop() saying SIGTERM: the run gets SIGTERM and ends by it; the result says it was stopped."""
        started = time.monotonic()
        result = runs.execute(python_spec(self.sleeper()), stop=self.stop_once_ready(signal.SIGTERM), poll_s=0.05)
        self.assertEqual((result["exit"], result["stopped"]), (-signal.SIGTERM, signal.SIGTERM))
        self.assertLess(time.monotonic() - started, 10)

    def test_a_run_that_ignores_the_stop_is_killed_after_the_grace_time(self):
        """A run that ignores SIGTERM gets SIGKILL grace_s later."""
        started = time.monotonic()
        result = runs.execute(python_spec(self.sleeper(ignore_term=True)), stop=self.stop_once_ready(signal.SIGTERM),
                              grace_s=0.5, poll_s=0.05)
        self.assertEqual((result["exit"], result["stopped"]), (-signal.SIGKILL, signal.SIGTERM))
        self.assertLess(time.monotonic() - started, 10)

    def test_a_stop_before_the_start_starts_nothing(self):
        """stop() already set: no process, and a result that is no result."""
        result = runs.execute(python_spec(self.sleeper()), stop=lambda: signal.SIGINT)
        self.assertEqual(result, {"stopped": signal.SIGINT})
        self.assertFalse(os.path.exists(self.ready))

    def test_a_run_past_its_bound_is_killed_as_a_hang(self):
        """timeout_s 0.5 on a run that sleeps 60 s: killed, hang set."""
        started = time.monotonic()
        result = runs.execute(python_spec(self.sleeper(), timeout_s=0.5), poll_s=0.05)
        self.assertTrue(result["hang"])
        self.assertEqual(result["exit"], -signal.SIGKILL)
        self.assertLess(time.monotonic() - started, 10)

    def test_a_child_that_outlives_the_run_is_found_and_killed(self):
        """The run exits 0 and leaves a child (holding none of its pipes) in its group: left_running, child killed."""
        code = ("import subprocess\n"
                "p = subprocess.Popen(['sleep', '60'], stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, "
                "stderr=subprocess.DEVNULL)\n"
                f"open({self.ready!r}, 'w').write(str(p.pid))\n")
        result = runs.execute(python_spec(code), poll_s=0.05)
        self.assertEqual((result["exit"], result["left_running"]), (0, True))
        child = int(read(self.ready))
        self.assertTrue(wait_for(lambda: not alive(child), 5), "the child is left running")


if __name__ == "__main__":
    unittest.main()
