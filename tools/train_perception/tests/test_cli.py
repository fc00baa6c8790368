"""The command lines of make_training_data.py and evaluate.py, with pushflow_test_double.py as the tools they run
(run by ctest: train_perception_unit): what they refuse before running anything, their exit codes (1 bad arguments,
2 a step failed, as their help says), and what a failed step leaves."""

import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPTS = os.path.dirname(HERE)
DOUBLE = os.path.join(HERE, "pushflow_test_double.py")


def read(path):
    with open(path) as f:
        return f.read()


class ToolTest(unittest.TestCase):
    def setUp(self):
        tmp = tempfile.TemporaryDirectory()
        self.addCleanup(tmp.cleanup)
        self.tmp = tmp.name
        self.build = os.path.join(self.tmp, "build")
        os.makedirs(os.path.join(self.build, "bin"))
        for tool in ("pushflow", "pushflow-code-labels", "pushflow-pose-metrics"):
            os.symlink(DOUBLE, os.path.join(self.build, "bin", tool))
        self.log = os.path.join(self.tmp, "calls.log")
        self.env = dict(os.environ, PUSHFLOW_TEST_DOUBLE_LOG=self.log)

    def run_script(self, script, *args, fail=None):
        env = dict(self.env, PUSHFLOW_TEST_DOUBLE_FAIL=fail) if fail else self.env
        return subprocess.run([sys.executable, os.path.join(SCRIPTS, script), "--build-dir", self.build, *args],
                              env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=60)

    def calls(self):
        return read(self.log).splitlines() if os.path.exists(self.log) else []

    def assertRefused(self, r, *words):
        self.assertEqual(r.returncode, 1, r.stderr)
        for w in words:
            self.assertIn(w, r.stderr)
        self.assertNotIn("Traceback", r.stderr)
        self.assertEqual(self.calls(), [], "a tool ran")


class MakeTrainingDataTest(ToolTest):
    def make(self, *args, fail=None):
        return self.run_script("make_training_data.py", *args, fail=fail)

    def test_too_few_images_for_both_splits_are_refused_before_rendering(self):
        # 3 manoeuvres x 4 blocks of --split-block training images can come before the first test image.
        out = os.path.join(self.tmp, "data")
        for images, block, minimum in (("10", "10", 121), ("20", "10", 121), ("120", "10", 121), ("12", "1", 13)):
            with self.subTest(images=images, block=block):
                self.assertRefused(self.make("--out", out, "--images", images, "--split-block", block),
                                   f"--images {images}", f"at least {minimum}")
                self.assertFalse(os.path.exists(out))
        r = self.make("--out", out, "--images", "13", "--split-block", "1")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(any("bop.test_every=5" in c for c in self.calls()), self.calls())

    def test_settings_reach_the_dataset_graph(self):
        out = os.path.join(self.tmp, "data")
        r = self.make("--out", out, "--images", "13", "--split-block", "1", "--set", "world.light_diffuse=0.1,0.3",
                      "--set", "executor.seed=7")
        self.assertEqual(r.returncode, 0, r.stderr)
        graph_runs = [c for c in self.calls() if "make_dataset.pbtxt" in c]
        self.assertEqual(len(graph_runs), 1, self.calls())
        self.assertIn("world.light_diffuse=0.1,0.3", graph_runs[0])
        self.assertIn("executor.seed=7", graph_runs[0])
        self.assertIn("world.clutter=none", graph_runs[0])  # the default: the plain scene

    def test_the_clutter_preset_reaches_the_world(self):
        out = os.path.join(self.tmp, "data")
        self.assertRefused(self.make("--out", out, "--clutter", "lab"), "--clutter")
        r = self.make("--out", out, "--images", "13", "--split-block", "1", "--clutter", "train")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("world.clutter=train", [c for c in self.calls() if "make_dataset.pbtxt" in c][0])

    def test_bad_arguments_exit_1(self):
        out = os.path.join(self.tmp, "data")
        for args in (["--out", out, "--images", "many"], ["--out", out, "--split-block", "0"], ["--images", "200"],
                     ["--out", out, "--no-such-option"]):
            with self.subTest(args=args):
                self.assertRefused(self.make(*args))

    def test_an_out_whose_parent_is_missing_is_refused_naming_it(self):
        parent = os.path.join(self.tmp, "no", "such")
        self.assertRefused(self.make("--out", os.path.join(parent, "data"), "--images", "121"),
                           f"{parent} does not exist")
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "no")))
        self.assertRefused(self.make("--out", "/", "--images", "121"), "--out /")

    def test_an_existing_dataset_is_refused_without_overwrite(self):
        out = os.path.join(self.tmp, "data")
        os.makedirs(os.path.join(out, "train"))
        self.assertRefused(self.make("--out", out, "--images", "121"), "--overwrite")

    def test_a_failed_step_leaves_no_dataset_behind(self):
        parent = os.path.join(self.tmp, "datasets")
        os.makedirs(parent)
        out = os.path.join(parent, "data")
        r = self.make("--out", out, "--images", "121", fail="pushflow-code-labels")
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("pushflow-code-labels", r.stderr)
        self.assertEqual(os.listdir(parent), [])  # neither --out nor a half-made copy of it

    def test_a_failed_step_leaves_the_dataset_it_was_to_replace(self):
        out = os.path.join(self.tmp, "data")
        os.makedirs(os.path.join(out, "train"))
        r = self.make("--out", out, "--images", "121", "--overwrite", fail="pushflow-code-labels")
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertEqual(sorted(os.listdir(self.tmp)), ["build", "calls.log", "data"])
        self.assertEqual(os.listdir(out), ["train"])

    def test_a_made_dataset_is_in_out(self):
        out = os.path.join(self.tmp, "data")
        os.makedirs(out)
        with open(os.path.join(out, "notes.txt"), "w") as f:
            f.write("mine\n")
        r = self.make("--out", out, "--images", "121")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(sorted(os.listdir(out)), ["camera.json", "notes.txt", "step_log.csv", "test", "train"])
        self.assertTrue(os.path.isdir(os.path.join(out, "train", "000000", "code")))
        self.assertEqual(sorted(os.listdir(self.tmp)), ["build", "calls.log", "data"])
        r = self.make("--out", out, "--images", "121", "--overwrite")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(sorted(os.listdir(out)), ["camera.json", "notes.txt", "step_log.csv", "test", "train"])


class EvaluateTest(ToolTest):
    def setUp(self):
        super().setUp()
        self.dataset = os.path.join(self.tmp, "data")
        os.makedirs(os.path.join(self.dataset, "test"))

    def evaluate(self, *args, fail=None):
        return self.run_script("evaluate.py", "--dataset", self.dataset, *args, fail=fail)

    def test_bad_arguments_exit_1(self):
        for args in (["--split", "val"], ["--sweep", "nonsense"], ["--max-images", "x"]):
            with self.subTest(args=args):
                self.assertRefused(self.evaluate(*args))

    def test_a_failed_run_exits_2_with_the_end_of_its_stderr(self):
        r = self.evaluate(fail="pushflow")
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("the run failed", r.stderr)
        self.assertIn("error: the last line", r.stderr)
        self.assertNotIn("Traceback", r.stderr)

    def test_a_json_that_cannot_be_written_is_refused_before_the_runs(self):
        os.makedirs(os.path.join(self.tmp, "a_folder"))
        for path, why in ((os.path.join(self.tmp, "a_folder"), "is a folder"),
                          (os.path.join(self.tmp, "no", "rows.json"), "does not exist")):
            with self.subTest(path=path):
                self.assertRefused(self.evaluate("--json", path), f"--json {path}", why)

    def test_the_rows_are_written_as_json(self):
        path = os.path.join(self.tmp, "rows.json")
        r = self.evaluate("--json", path, "--sweep", "pnp.iterations=25,50")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(read(path).count('"setting"'), 2)


class TrainerArgumentsTest(unittest.TestCase):
    """The trainers and reproduce.py exit 1 on bad arguments too, before anything is read or trained."""

    def test_bad_arguments_exit_1(self):
        for command in (["train_zebrapose.py", "--dataset", "d", "--iterations", "many"],
                        ["train_detector.py", "--no-such-option"],
                        ["reproduce.py", "no_such_model"]):
            with self.subTest(command=command):
                r = subprocess.run([sys.executable, os.path.join(SCRIPTS, command[0]), *command[1:]],
                                   stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=120)
                self.assertEqual(r.returncode, 1, r.stderr)
                self.assertIn("error:", r.stderr)
                self.assertNotIn("Traceback", r.stderr)


class EntryScriptsTest(unittest.TestCase):
    """Each script of tools/train_perception runs its pushflow_tools.perception module: --help shows the module's
    docstring and exits 0, an unknown option exits 1."""

    SCRIPTS = {"make_training_data.py": "pushflow-make-training-data", "evaluate.py": "pushflow-evaluate-perception",
               "train_zebrapose.py": "pushflow-train-zebrapose", "train_detector.py": "pushflow-train-detector",
               "reproduce.py": "pushflow-reproduce-model", "finetune_study.py": "pushflow-finetune-study",
               "clutter_study.py": "pushflow-clutter-study"}

    def test_help_exits_0_and_an_unknown_option_1(self):
        for script, prog in self.SCRIPTS.items():
            with self.subTest(script=script):
                r = subprocess.run([sys.executable, os.path.join(SCRIPTS, script), "--help"], stdout=subprocess.PIPE,
                                   stderr=subprocess.PIPE, text=True, timeout=120)
                self.assertEqual(r.returncode, 0, r.stderr)
                self.assertIn(f"usage: {prog}", r.stdout)
                self.assertIn(f"{prog}: ", r.stdout.split("\n\n")[1])  # the description: the module's docstring
                r = subprocess.run([sys.executable, os.path.join(SCRIPTS, script), "--no-such-option"],
                                   stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=120)
                self.assertEqual(r.returncode, 1, r.stderr)
                self.assertIn(f"{prog}: error:", r.stderr)
                self.assertNotIn("Traceback", r.stderr)


if __name__ == "__main__":
    unittest.main()
