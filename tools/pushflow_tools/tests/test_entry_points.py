"""The package imports cleanly, and every entry script under tools/ that imports it (found by reading tools/*/*.py)
runs by its path with no sys.path of its own: --help exits 0 with a usage, an unknown flag exits 1."""

import glob
import importlib
import os
import subprocess
import unittest
from concurrent.futures import ThreadPoolExecutor

from pushflow_tools.tests.process_testing import TOOLS, read

MODULES = ("pushflow_tools", "pushflow_tools.cli", "pushflow_tools.paths", "pushflow_tools.report",
           "pushflow_tools.runs", "pushflow_tools.signals", "pushflow_tools.executors", "pushflow_tools.runner",
           "pushflow_tools.soak", "pushflow_tools.experiments", "pushflow_tools.experiments.main")


def entry_scripts():
    """tools/*/*.py outside the package that import it."""
    package = os.path.join(TOOLS, "pushflow_tools")
    return sorted(p for p in glob.glob(os.path.join(TOOLS, "*", "*.py"))
                  if not os.path.realpath(p).startswith(os.path.realpath(package) + os.sep)
                  and any(s in read(p) for s in ("from pushflow_tools", "import pushflow_tools")))


def run(command, cwd=None):
    return subprocess.run(command, cwd=cwd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          text=True, timeout=120)


class EntryPointsTest(unittest.TestCase):
    def test_the_package_imports_cleanly(self):
        """Each module imports in a fresh interpreter (from tools/, nothing left from another test) with no output
        and no warning, and in this one."""
        for name in MODULES:
            with self.subTest(module=name):
                r = run(["/usr/bin/python3", "-W", "error", "-c", f"import {name}"], cwd=TOOLS)
                self.assertEqual((r.returncode, r.stdout, r.stderr), (0, "", ""))
                importlib.import_module(name)

    def test_every_entry_script_answers_help_and_refuses_an_unknown_flag(self):
        """`SCRIPT --help`: exit 0 and a usage on stdout; `SCRIPT --no-such-flag`: exit 1 with an error on stderr
        (the flag, or a required argument missing), no traceback. The scripts run by their paths (their shebang
        and their folder's link to the package)."""
        scripts = entry_scripts()
        names = {os.path.relpath(p, TOOLS) for p in scripts}
        self.assertTrue({"experiments/experiment.py", "soak/soak.py"} <= names, names)
        for p in scripts:
            self.assertTrue(os.access(p, os.X_OK), f"{p} is not executable")
        with ThreadPoolExecutor(max_workers=max(1, len(os.sched_getaffinity(0)))) as pool:
            helps = list(pool.map(lambda p: run([p, "--help"]), scripts))
            bads = list(pool.map(lambda p: run([p, "--no-such-flag"]), scripts))
        for p, h, b in zip(scripts, helps, bads):
            with self.subTest(script=os.path.relpath(p, TOOLS)):
                self.assertEqual(h.returncode, 0, h.stderr)
                self.assertIn("usage:", h.stdout)
                self.assertEqual(b.returncode, 1, b.stderr)
                self.assertIn("error:", b.stderr)
                self.assertNotIn("Traceback", b.stderr)


if __name__ == "__main__":
    unittest.main()
