"""pushflow-calibrate's command line and its bad input: exit 1 and the flag named for a bad command line, exit 2 and
the bag and topic named for a bag that lacks what is asked (run by ctest: calibrate.cli, on the bag of
tests/record_calibration.pbtxt in WORK)."""

import os
import subprocess
import unittest

TOOL = os.environ.get("TOOL", "")
WORK = os.environ.get("WORK", "")
MOUNT = "--T-R-C=0.2,0,0.75,-0.353553391,0.612372436,-0.612372436,0.353553391"


def run(*args):
    return subprocess.run([TOOL, *args], capture_output=True, text=True, timeout=120)


@unittest.skipUnless(TOOL and WORK, "run by ctest (calibrate.cli), which sets TOOL and WORK")
class CalibrateCli(unittest.TestCase):
    def topics(self, object_topic="/mocap/object/pose"):
        return ["--image-topic", "/camera/image", "--camera-info-topic", "/camera/camera_info",
                "--robot-pose-topic", "/mocap/robot/pose", "--object-pose-topic", object_topic]

    def test_help(self):
        r = run("--help")
        self.assertEqual(r.returncode, 0)
        self.assertIn("usage: pushflow-calibrate", r.stdout)

    def test_a_missing_topic_names_the_bag_and_the_flag(self):
        out = os.path.join(WORK, "missing_topic.json")
        r = run("--bag", os.path.join(WORK, "calibration.bag"), *self.topics("/optitrack/box"), MOUNT, "--json", out)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("calibration.bag' has no topic '/optitrack/box' (--object-pose-topic); its topics:", r.stderr)
        self.assertFalse(os.path.exists(out))

    def test_a_topic_of_another_type(self):
        r = run("--bag", os.path.join(WORK, "calibration.bag"), *self.topics("/camera/image"), MOUNT,
                "--json", os.path.join(WORK, "wrong_type.json"))
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("topic '/camera/image' (--object-pose-topic) is sensor_msgs/Image", r.stderr)

    def test_not_a_bag(self):
        r = run("--bag", __file__, *self.topics(), MOUNT, "--json", os.path.join(WORK, "not_a_bag.json"))
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("cannot be read, it is not a ROS 1 bag", r.stderr)

    def test_a_bad_command_line(self):
        bag = os.path.join(WORK, "calibration.bag")
        for bad, message in ((["--T-R-C=1,2,3", "--json", "x.json"], "--T-R-C needs seven numbers"),
                             (["--T-R-C=0,0,0,2,0,0,0", "--json", "x.json"], "--T-R-C has a quaternion of norm 2"),
                             ([MOUNT, "--json", WORK], "--json '%s' cannot be written" % WORK),
                             ([MOUNT, "--json", "x.json", "--model", "no_such_model.ply"], "--model"),
                             ([MOUNT, "--json", "x.json", "--refine", "icp"], "--refine"),
                             ([MOUNT], "--json")):
            with self.subTest(bad=bad):
                r = run("--bag", bag, *self.topics(), *bad)
                self.assertEqual(r.returncode, 1, r.stderr)
                self.assertIn(message, r.stderr)

    def test_refine_none_fits_pnps_poses(self):
        work = os.path.join(WORK, "refine_none")
        out = os.path.join(work, "result.json")
        os.makedirs(work, exist_ok=True)
        r = run("--bag", os.path.join(WORK, "calibration.bag"), *self.topics(), MOUNT, "--json", out,
                "--refine", "none", "--work", work)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(work, "perception.pbtxt")) as f:
            graph = f.read()
        self.assertNotIn("region_tracker", graph)
        self.assertIn('from: "pnp.object_pose_camera"', graph)
        self.assertTrue(os.path.exists(out))


if __name__ == "__main__":
    unittest.main()
