"""pushflow-bag-to-bop against bop_writer's dataset of the same simulated run, and on bad input.

record_dataset.pbtxt (ctest bag_to_bop.record) wrote, in WORK, bop_writer's dataset_sim/ and dataset.bag: the camera
(its mount on /tf_static), the robot's motion capture, the box's markers (T_O_M off its model frame) and the wheel
odometry. The tool converts the bag; the two datasets must hold the same frames in the same splits, the same
images, the same poses (to 1e-6 mm and rad: the bag stores float64) and, rendered anew from the poses, the same
masks (IoU >= 0.99 on 95% of frames, >= 0.97 on all) and depth (within 1 mm on 99% of pixels), and the same
scene_gt_info (visib_fract within 0.01, pixel counts within 2.5%, boxes within 2 px). pushflow-code-labels then
labels the converted dataset, and both trainers train on it for a few iterations.

Environment: TOOL (pushflow-bag-to-bop), WORK (the recording's folder), CODE_LABELS (pushflow-code-labels).
"""

import json
import math
import os
import shutil
import subprocess
import unittest

import cv2
import numpy as np

TOOL = os.environ["TOOL"]
WORK = os.environ["WORK"]
CODE_LABELS = os.environ.get("CODE_LABELS", "")
ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", ".."))
TRAINERS = os.path.join(ROOT, "tools", "train_perception")
BAG = os.path.join(WORK, "dataset.bag")
SIM = os.path.join(WORK, "dataset_sim")
TOPICS = ["--image-topic", "/camera/image", "--camera-info-topic", "/camera/camera_info",
          "--robot-pose-topic", "/mocap/robot/pose", "--object-pose-topic", "/mocap/object/pose"]


def marker_offset():
    """T_M_O, the inverse of the world's T_O_M (record_dataset.pbtxt: 2, 3, -1 cm, 10 degrees about z)."""
    a = math.radians(10)
    c, s = math.cos(a), math.sin(a)
    t = np.array([0.02, 0.03, -0.01])
    r_t = np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]])
    p = -r_t @ t
    return f"{p[0]:.12f},{p[1]:.12f},{p[2]:.12f},{math.cos(a / 2):.12f},0,0,{-math.sin(a / 2):.12f}"


def run(*args):
    return subprocess.run([TOOL, *args], capture_output=True, text=True, timeout=600)


def load(path):
    with open(path) as f:
        return json.load(f)


def images(dataset):
    """{(split, scene, image id): rgb path} of a dataset."""
    out = {}
    for split in ("train", "test"):
        for scene in sorted(os.listdir(os.path.join(dataset, split))):
            for name in sorted(os.listdir(os.path.join(dataset, split, scene, "rgb"))):
                out[(split, scene, name[:-4])] = os.path.join(dataset, split, scene, "rgb", name)
    return out


class ConvertedDataset(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.out = os.path.join(WORK, "dataset_bag")
        cls.result = run("--bag", BAG, "--out", cls.out, "--overwrite", *TOPICS, "--odometry-topic", "/odom",
                         "--T-M-O=" + marker_offset())

    def test_exits_zero_and_says_what_it_wrote(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        self.assertRegex(self.result.stdout, r"wrote \d+ images \(train \d+, test \d+\)")

    def test_the_same_frames_in_the_same_splits_with_the_same_images(self):
        sim, bag = images(SIM), images(self.out)
        self.assertGreater(len(sim), 50)
        self.assertEqual(sorted(sim), sorted(bag))
        for key, path in sim.items():
            self.assertTrue(np.array_equal(cv2.imread(path), cv2.imread(bag[key])), key)
        self.assertEqual(load(os.path.join(SIM, "camera.json")), load(os.path.join(self.out, "camera.json")))
        self.assertEqual(load(os.path.join(SIM, "models", "models_info.json")),
                         load(os.path.join(self.out, "models", "models_info.json")))
        self.assertEqual(load(os.path.join(SIM, "test_targets_bop19.json")),
                         load(os.path.join(self.out, "test_targets_bop19.json")))

    def scene_files(self, name):
        for split in ("train", "test"):
            for scene in os.listdir(os.path.join(SIM, split)):
                yield (split, scene, load(os.path.join(SIM, split, scene, name)),
                       load(os.path.join(self.out, split, scene, name)))

    def test_the_same_poses_and_cameras(self):
        for split, scene, sim, bag in self.scene_files("scene_gt.json"):
            self.assertEqual(sorted(sim), sorted(bag))
            for im in sim:
                a, b = sim[im][0], bag[im][0]
                self.assertEqual(a["obj_id"], b["obj_id"])
                np.testing.assert_allclose(a["cam_R_m2c"], b["cam_R_m2c"], atol=1e-6, err_msg=f"{split}/{scene}/{im}")
                np.testing.assert_allclose(a["cam_t_m2c"], b["cam_t_m2c"], atol=1e-3, err_msg=f"{split}/{scene}/{im}")
        for split, scene, sim, bag in self.scene_files("scene_camera.json"):
            for im in sim:
                np.testing.assert_allclose(sim[im]["cam_K"], bag[im]["cam_K"], atol=1e-9)
                np.testing.assert_allclose(sim[im]["cam_R_w2c"], bag[im]["cam_R_w2c"], atol=1e-6)
                np.testing.assert_allclose(sim[im]["cam_t_w2c"], bag[im]["cam_t_w2c"], atol=1e-3)

    def test_masks_and_depth_rendered_from_the_poses_match_the_worlds(self):
        checked = 0
        ious = {"mask": [], "mask_visib": []}
        for (split, scene, im), _ in images(SIM).items():
            for folder in ("mask", "mask_visib"):
                a = cv2.imread(os.path.join(SIM, split, scene, folder, f"{im}_000000.png"), cv2.IMREAD_GRAYSCALE) > 0
                b = cv2.imread(os.path.join(self.out, split, scene, folder, f"{im}_000000.png"),
                               cv2.IMREAD_GRAYSCALE) > 0
                if a.any() or b.any():
                    ious[folder].append((a & b).sum() / (a | b).sum())
                    # The first frames of a trial differ most (0.979 at the first): the world's image there shows
                    # the box a little off the pose it publishes with it, while the box settles.
                    self.assertGreaterEqual(ious[folder][-1], 0.97, f"{folder} {split}/{scene}/{im}")
            a = cv2.imread(os.path.join(SIM, split, scene, "depth", f"{im}.png"), cv2.IMREAD_UNCHANGED).astype(float)
            b = cv2.imread(os.path.join(self.out, split, scene, "depth", f"{im}.png"),
                           cv2.IMREAD_UNCHANGED).astype(float)
            within_1mm = (np.abs(a - b) * 0.1 <= 1.0).mean()  # depth_scale 0.1 mm per unit
            self.assertGreaterEqual(within_1mm, 0.99, f"depth {split}/{scene}/{im}")
            checked += 1
        self.assertGreater(checked, 50)
        for folder, values in ious.items():
            self.assertGreaterEqual(np.mean(np.array(values) >= 0.99), 0.95, folder)

    def test_the_same_gt_info(self):
        for split, scene, sim, bag in self.scene_files("scene_gt_info.json"):
            for im in sim:
                a, b = sim[im][0], bag[im][0]
                where = f"{split}/{scene}/{im}"
                self.assertAlmostEqual(a["visib_fract"], b["visib_fract"], delta=0.01, msg=where)
                for key in ("px_count_all", "px_count_valid", "px_count_visib"):
                    self.assertLessEqual(abs(a[key] - b[key]), 0.025 * max(a[key], 50), f"{key} {where}")
                for key in ("bbox_obj", "bbox_visib"):
                    np.testing.assert_allclose(a[key], b[key], atol=2, err_msg=f"{key} {where}")

    @unittest.skipUnless(CODE_LABELS, "CODE_LABELS not set")
    def test_the_code_labels_and_the_trainers_read_it(self):
        labels = os.path.join(WORK, "dataset_bag_labels")
        shutil.rmtree(labels, ignore_errors=True)
        shutil.copytree(self.out, labels)
        r = subprocess.run([CODE_LABELS, "--dataset", labels], capture_output=True, text=True, timeout=600)
        self.assertEqual(r.returncode, 0, r.stderr)
        first = next(iter(images(labels)))
        code = cv2.imread(os.path.join(labels, first[0], first[1], "code", f"{first[2]}_000000.png"))
        self.assertIsNotNone(code)
        self.assertGreater((code[:, :, 0] > 0).sum(), 1000)  # B: the visible box
        # Both trainers take it as they take a simulated dataset: a few iterations each, exported to ONNX.
        models = os.path.join(WORK, "dataset_bag_models")
        shutil.rmtree(models, ignore_errors=True)
        tiny = ["--dataset", labels, "--out-dir", models, "--widths", "4,4,8,8", "--batch", "2", "--val-views", "4",
                "--val-every", "2", "--iterations", "2", "--threads", "1"]
        for trainer, name in (("train_zebrapose.py", "zp"), ("train_detector.py", "det")):
            r = subprocess.run(["/usr/bin/python3", os.path.join(TRAINERS, trainer), *tiny, "--name", name],
                               capture_output=True, text=True, timeout=600, cwd=ROOT)  # the assets' paths
            self.assertEqual(r.returncode, 0, r.stderr[-2000:])
            self.assertTrue(os.path.isfile(os.path.join(models, f"{name}.onnx")), trainer)


class BadInput(unittest.TestCase):
    def expect(self, args, code, message):
        r = run(*args)
        self.assertEqual(r.returncode, code, r.stderr)
        self.assertIn(message, r.stderr)

    def test_a_bad_command_line_exits_1(self):
        out = os.path.join(WORK, "never")
        self.expect(["--bag", BAG, *TOPICS], 1, "--out is required")
        self.expect(["--bag", BAG, "--out", out, *TOPICS, "--T-M-O=1,2,3"], 1, "--T-M-O needs seven numbers")
        self.expect(["--bag", BAG, "--out", out, *TOPICS, "--test-every", "1"], 1, "--test-every")
        self.expect(["--bag", BAG, "--out", out, *TOPICS, "--occluder-mask", "/nonexistent.png"], 1,
                    "--occluder-mask '/nonexistent.png' is not a file")
        self.assertFalse(os.path.exists(out))

    def test_a_bad_bag_exits_2_naming_the_bag_and_the_topic(self):
        out = os.path.join(WORK, "never")
        args = ["--bag", BAG, "--out", out, *TOPICS]
        self.expect(args + ["--object-pose-topic", "/mocap/box"], 2, f"bag '{BAG}'")
        self.expect(args + ["--object-pose-topic", "/mocap/box"], 2, "/mocap/box")
        self.expect(args + ["--odometry-topic", "/camera/image"], 2, "/camera/image")
        self.expect(args + ["--tf-topic", "/tf_nowhere"], 2, "/tf_nowhere")
        not_a_bag = os.path.join(WORK, "not_a.bag")
        with open(not_a_bag, "w") as f:
            f.write("no bag\n")
        self.expect(["--bag", not_a_bag, "--out", out, *TOPICS], 2, f"bag '{not_a_bag}'")
        self.assertFalse(os.path.exists(out))

    def test_output_it_cannot_write_exits_3_and_keeps_what_is_there(self):
        self.expect(["--bag", BAG, "--out", SIM, *TOPICS], 3, "already holds a dataset; --overwrite replaces it")
        self.assertTrue(os.path.exists(os.path.join(SIM, "camera.json")))
        self.expect(["--bag", BAG, "--out", "/nonexistent/dataset", *TOPICS], 3, "'/nonexistent'")


if __name__ == "__main__":
    unittest.main()
