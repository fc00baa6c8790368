"""summarize_trials.py on good and bad --trials-json files: the table's figures, a goal without trials (an
interrupted run), and files that are not trial files, which must give exit 1 and a message naming the file and the
trial, never a traceback or a silent miscount; and tools/eval's scripts on --help and an unknown option."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

SCRIPT = os.path.join(os.path.dirname(__file__), "..", "summarize_trials.py")
RECORDING_FORMATS = os.path.join(os.path.dirname(__file__), "..", "recording_formats.py")


def trial(seed, success, distance=0.2, end="stopped by world: trial 0 success at t = 9 s"):
    return {"seed": seed, "end": end, "world.success": success, "world.final_goal_distance_m": distance}


def run_file(content):
    """summarize_trials.py on one file holding `content` (JSON-encoded unless a str): (exit code, stdout, stderr)."""
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        f.write(content if isinstance(content, str) else json.dumps(content))
    try:
        p = subprocess.run([sys.executable, SCRIPT, f.name, "--failures"], capture_output=True, text=True, timeout=60)
        return p.returncode, p.stdout, p.stderr.replace(f.name, "FILE")
    finally:
        os.unlink(f.name)


def trials_file(*combinations):
    return {"graph": "graphs/push_vision.pbtxt",
            "combinations": [{"sweep": sweep, "trials": trials} for sweep, trials in combinations]}


class SummarizeTrials(unittest.TestCase):
    def test_tables_success_rate_interval_and_failures(self):
        rc, out, err = run_file(trials_file(("world.goal=5,0", [trial(1, 1), trial(2, 1), trial(3, 0, 1.5)])))
        self.assertEqual(rc, 0, err)
        self.assertIn("| `push_vision.pbtxt` | (5, 0) | 1..3 | 3 | 66.7% |", out)
        self.assertIn("(5, 0) seed 3: 1.500 m", out)

    def test_pool_makes_one_row_of_the_halves_of_a_run(self):
        paths = []
        for combos in ([("world.goal=5,0", [trial(1, 1), trial(2, 0, 1.4)])],
                       [("world.goal=5,0", [trial(3, 1), trial(4, 1)])]):
            with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
                json.dump(trials_file(*combos), f)
            paths.append(f.name)
        try:
            p = subprocess.run([sys.executable, SCRIPT, *paths, "--pool"], capture_output=True, text=True, timeout=60)
            self.assertEqual(p.returncode, 0, p.stderr)
            self.assertIn("| `push_vision.pbtxt` | (5, 0) | 1..4 | 4 | 75.0% |", p.stdout)
            self.assertEqual(p.stdout.count("| (5, 0) |"), 1)
            unpooled = subprocess.run([sys.executable, SCRIPT, *paths], capture_output=True, text=True, timeout=60)
            self.assertEqual(unpooled.stdout.count("| (5, 0) |"), 2)
        finally:
            for path in paths:
                os.unlink(path)

    def test_a_goal_without_trials_is_a_row_of_dashes(self):
        rc, out, err = run_file(trials_file(("world.goal=5,0", [trial(1, 1)]), ("world.goal=4,2", [])))
        self.assertEqual(rc, 0, err)
        self.assertIn("| (4, 2) | - | 0 | - |", out)
        self.assertIn("| (5, 0) | 1..1 | 1 | 100.0% |", out)

    def test_a_success_that_is_not_a_number_is_refused_naming_the_trial(self):
        rc, out, err = run_file(trials_file(("world.goal=5,0", [trial(1, 1), trial(7, "yes")])))
        self.assertEqual(rc, 1)
        self.assertIn('FILE: combination 1 (world.goal=5,0), trial 2 (seed 7): world.success is "yes", not a number',
                      err)
        self.assertNotIn("Traceback", err)
        self.assertEqual(out, "")  # nothing tabled from a bad file
        rc, _, err = run_file(trials_file(("", [trial(1, True)])))
        self.assertEqual(rc, 1)
        self.assertIn("world.success is true, not a number", err)

    def test_files_that_are_not_trial_files_are_refused(self):
        for content, message in [({}, "no 'combinations' list"), ([], "no 'combinations' list"),
                                 ("{", "Expecting property name"),
                                 ({"combinations": [{"sweep": ""}]}, "combination 1: no 'trials' list"),
                                 (trials_file(("", [{"end": "x"}])), "trial 1: no integer seed"),
                                 (trials_file(("", [trial(1, 1, "far")])),
                                  'world.final_goal_distance_m is "far", not a number')]:
            rc, _, err = run_file(content)
            self.assertEqual(rc, 1, content)
            self.assertIn(message, err, content)
            self.assertNotIn("Traceback", err, content)


class EntryScripts(unittest.TestCase):
    """tools/eval's scripts run their pushflow_tools.eval modules: --help exits 0, an unknown option 1."""

    def test_help_exits_0_and_an_unknown_option_1(self):
        for script, words in ((SCRIPT, "Tables the pushing trials"), (RECORDING_FORMATS, "The recorders")):
            with self.subTest(script=os.path.basename(script)):
                p = subprocess.run([sys.executable, script, "--help"], capture_output=True, text=True, timeout=60)
                self.assertEqual(p.returncode, 0, p.stderr)
                self.assertIn(words, p.stdout)
                p = subprocess.run([sys.executable, script, "--no-such-option"], capture_output=True, text=True,
                                   timeout=60)
                self.assertEqual(p.returncode, 1, p.stderr)
                self.assertIn("error:", p.stderr)
                self.assertNotIn("Traceback", p.stderr)


if __name__ == "__main__":
    unittest.main()
