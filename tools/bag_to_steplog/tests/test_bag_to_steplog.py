"""pushflow-bag-to-steplog on a recorded simulated bag, against the step log push_driver wrote in the same run.

Needs the environment of the ctest entry `bag_to_steplog.tool`: TOOL (the executable) and WORK (the folder where
tests/record_pushes.pbtxt wrote driver.csv and pushes.bag).
"""

import csv
import math
import os
import subprocess
import unittest

TOOL = os.environ.get("TOOL", "")
WORK = os.environ.get("WORK", "")
TOPICS = ["--robot-pose-topic", "/mocap/robot/pose", "--object-pose-topic", "/mocap/object/pose",
          "--cmd-vel-topic", "/cmd_vel"]
ANGLES = {"rtheta", "otheta"}


def run(*args):
    return subprocess.run([TOOL, *args], capture_output=True, text=True, timeout=120)


def text(path):
    with open(path) as f:
        return f.read()


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def differences(a, b, key):
    d = [float(x[key]) - float(y[key]) for x, y in zip(a, b)]
    return sorted(abs(math.remainder(v, 2 * math.pi)) if key in ANGLES else abs(v) for v in d)


@unittest.skipUnless(TOOL and WORK, "run by ctest (bag_to_steplog.tool), which sets TOOL and WORK")
class BagToSteplog(unittest.TestCase):
    def setUp(self):
        self.bag = os.path.join(WORK, "pushes.bag")
        self.out = os.path.join(WORK, "from_bag_%s.csv" % self._testMethodName)
        if os.path.exists(self.out):
            os.remove(self.out)

    def convert(self, *extra):
        done = run("--bag", self.bag, "--out", self.out, *TOPICS, *extra)
        self.assertEqual(done.returncode, 0, done.stderr)
        return rows(self.out)

    def test_rows_match_push_drivers_step_log(self):
        driver = rows(os.path.join(WORK, "driver.csv"))
        converted = self.convert()
        # One row per command, at the command's stamp (the recorder writes stamp 0 at bag time 1 ns), in the same
        # episodes: the world's resets between trials are found from the poses alone.
        self.assertEqual(len(converted), len(driver))
        for a, b in zip(driver, converted):
            self.assertAlmostEqual(float(a["t_s"]), float(b["t_s"]), delta=1e-6)
            self.assertEqual(a["episode"], b["episode"])
            self.assertEqual(a["u_v"], b["u_v"])
            self.assertEqual(a["u_w"], b["u_w"])
        # The poses: the world publishes them at the commands' stamps, so they are exact (up to the CSV's digits).
        for key in ("rx", "ry", "rtheta", "ox", "oy", "otheta"):
            self.assertLess(differences(driver, converted, key)[-1], 1e-5, key)
        # The velocities come from +-0.02 s of poses, push_driver's from the simulator's bodies at the instant: the
        # robot's within 1 / 2 cm/s (median / 95th percentile; rad/s for w), the box's within 1 / 4 cm/s and its
        # spin, which changes fastest at contact, within 0.06 / 0.2 rad/s. Measured: see README.md.
        for key, median, p95 in (("rv", 0.01, 0.02), ("rw", 0.01, 0.02), ("ovx", 0.01, 0.04),
                                 ("ovy", 0.01, 0.04), ("oomega", 0.06, 0.2)):
            d = differences(driver, converted, key)
            self.assertLess(d[len(d) // 2], median, key)
            self.assertLess(d[int(0.95 * len(d))], p95, key)

    def test_marker_offset_moves_the_box(self):
        plain = self.convert()
        os.remove(self.out)
        # The model frame 0.1 m ahead of the marker along the marker's x, and turned 90 degrees about z.
        s = math.sqrt(0.5)
        moved = self.convert("--T-M-O", "0.1,0,0,%r,0,0,%r" % (s, s))
        for a, b in zip(plain, moved):
            yaw = float(a["otheta"])
            self.assertAlmostEqual(float(b["ox"]), float(a["ox"]) + 0.1 * math.cos(yaw), delta=1e-5)
            self.assertAlmostEqual(float(b["oy"]), float(a["oy"]) + 0.1 * math.sin(yaw), delta=1e-5)
            self.assertAlmostEqual(math.remainder(float(b["otheta"]) - yaw - math.pi / 2, 2 * math.pi), 0, delta=1e-5)
            self.assertEqual(a["rx"], b["rx"])

    def test_an_existing_out_is_kept_without_overwrite(self):
        self.convert()
        before = text(self.out)
        done = run("--bag", self.bag, "--out", self.out, *TOPICS)
        self.assertEqual(done.returncode, 1)
        self.assertIn("already exists; choose another --out or pass --overwrite", done.stderr)
        self.assertEqual(text(self.out), before)
        self.assertEqual(run("--bag", self.bag, "--out", self.out, *TOPICS, "--overwrite").returncode, 0)

    def test_a_missing_topic_names_the_bag_and_the_flag(self):
        done = run("--bag", self.bag, "--out", self.out, "--robot-pose-topic", "/mocap/robot/pose",
                   "--object-pose-topic", "/no/such/topic", "--cmd-vel-topic", "/cmd_vel")
        self.assertEqual(done.returncode, 2)
        self.assertIn("pushes.bag' has no topic '/no/such/topic' (--object-pose-topic); its topics: /cmd_vel",
                      done.stderr)
        self.assertFalse(os.path.exists(self.out))

    def test_a_topic_of_the_wrong_type_is_named(self):
        done = run("--bag", self.bag, "--out", self.out, "--robot-pose-topic", "/mocap/robot/pose",
                   "--object-pose-topic", "/cmd_vel", "--cmd-vel-topic", "/cmd_vel")
        self.assertEqual(done.returncode, 2)
        self.assertIn("topic '/cmd_vel' (--object-pose-topic) is geometry_msgs/Twist, expected "
                      "geometry_msgs/PoseStamped or nav_msgs/Odometry", done.stderr)

    def test_a_file_that_is_not_a_bag(self):
        done = run("--bag", os.path.join(WORK, "driver.csv"), "--out", self.out, *TOPICS)
        self.assertEqual(done.returncode, 2)
        self.assertIn("driver.csv' cannot be read, it is not a ROS 1 bag", done.stderr)
        done = run("--bag", os.path.join(WORK, "no_such.bag"), "--out", self.out, *TOPICS)
        self.assertEqual(done.returncode, 2)
        self.assertIn("no_such.bag' does not exist", done.stderr)

    def test_a_bad_command_line(self):
        help_text = run("--help")
        self.assertEqual(help_text.returncode, 0)
        self.assertIn("usage: pushflow-bag-to-steplog", help_text.stdout)
        for bad, message in ((["--T-M-O", "1,2,3,2,0,0,0"], "--T-M-O has a quaternion of norm 2"),
                             (["--T-M-O", "1,2,3"], "--T-M-O needs seven numbers x,y,z,qw,qx,qy,qz, got 3"),
                             (["--velocity-window-s", "0"], "--velocity-window-s must be in (0, 10]"),
                             (["--jump-m", "nan"], "--jump-m needs a finite number")):
            done = run("--bag", self.bag, "--out", self.out, *TOPICS, *bad)
            self.assertEqual(done.returncode, 1, bad)
            self.assertIn(message, done.stderr)
        done = run("--bag", self.bag, "--out", self.out)
        self.assertEqual(done.returncode, 1)
        self.assertIn("--robot-pose-topic", done.stderr)


if __name__ == "__main__":
    unittest.main()
