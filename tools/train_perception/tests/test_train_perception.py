"""Unit tests of the perception trainers' pieces, pushflow_tools.perception (run by ctest: train_perception_unit,
with PYTHONPATH=tools)."""
import contextlib
import io
import os
import sys
import tempfile
import unittest

import cv2
import numpy as np
import onnx
import torch

from pushflow_tools.perception import augment, bop_data, onnx_export, train_detector, train_zebrapose, training
from pushflow_tools.perception.roi_sampling import code_targets, crop, square_roi
from pushflow_tools.perception.unet import UNet, count_macs


class OnnxExportTest(unittest.TestCase):
    def test_export_has_no_identity_nodes_and_opencv_matches_torch(self):
        torch.manual_seed(0)
        model = UNet((4, 4, 8, 8), 3).eval()
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "net.onnx")
            # torch 1.13 puts Identity nodes on initializers of this graph; the export must remove them all.
            torch.onnx.export(model, torch.zeros(1, 3, 64, 96), path, opset_version=11)
            raw_identities = onnx_export.identity_count(path)
            onnx_export.export(model, path, 64, 96)
            self.assertEqual(onnx_export.identity_count(path), 0, f"{raw_identities} before removal")
            self.assertEqual(onnx.load(path).opset_import[0].version, 11)
            x = torch.rand(1, 3, 64, 96)
            with torch.no_grad():
                expected = model(x).numpy()
            net = cv2.dnn.readNetFromONNX(path)
            net.setInput(x.numpy())
            got = net.forward()
            self.assertEqual(got.shape, (1, 3, 16, 24))
            self.assertLess(np.abs(got - expected).max(), 1e-4)

    def test_remove_identity_rewires_consumers(self):
        from onnx import helper, TensorProto
        w = helper.make_tensor("w", TensorProto.FLOAT, [1], [2.0])
        nodes = [helper.make_node("Identity", ["w"], ["w_id"]), helper.make_node("Mul", ["x", "w_id"], ["y"])]
        graph = helper.make_graph(nodes, "g", [helper.make_tensor_value_info("x", TensorProto.FLOAT, [1])],
                                  [helper.make_tensor_value_info("y", TensorProto.FLOAT, [1])], [w])
        model = helper.make_model(graph)
        self.assertEqual(onnx_export.remove_identity_nodes(model), 1)
        self.assertEqual([n.op_type for n in model.graph.node], ["Mul"])
        self.assertEqual(list(model.graph.node[0].input), ["x", "w"])


class InitFromOnnxTest(unittest.TestCase):
    """--init: a model exported to ONNX (BatchNorms folded into the convolutions) loads back into a fresh network."""

    def test_a_fresh_network_started_from_an_export_computes_the_same(self):
        torch.manual_seed(3)
        trained = UNet((4, 4, 8, 8), 13)
        for m in trained.modules():  # statistics and affine parameters a training would have left
            if isinstance(m, torch.nn.BatchNorm2d):
                m.running_mean.uniform_(-0.5, 0.5)
                m.running_var.uniform_(0.5, 2.0)
                m.weight.data.uniform_(0.5, 1.5)
                m.bias.data.uniform_(-0.2, 0.2)
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "trained.onnx")
            onnx_export.export(trained, path, 64, 64)
            x = torch.rand(4, 3, 64, 64)
            with torch.no_grad():
                trained.eval()
                expected = trained(x)
            for images in (None, x):  # BatchNorms as identities, and set from a batch
                fresh = UNet((4, 4, 8, 8), 13)
                self.assertEqual(onnx_export.load_into(fresh, path, images), 18)
                self.assertTrue(fresh.training)  # left as it was
                with torch.no_grad():
                    fresh.eval()
                    self.assertLess((fresh(x) - expected).abs().max().item(), 1e-5)
                    if images is not None:  # in training mode on that batch too
                        fresh.train()
                        self.assertLess((fresh(x) - expected).abs().max().item(), 1e-4)
            with self.assertRaisesRegex(ValueError, r"convolution 7 is \(8, 8, 3, 3\), the network's \(16, 8, 3, 3\)"):
                onnx_export.load_into(UNet((4, 4, 8, 16), 13), path)


class ViewsForTest:
    """A test double of bop_data.BopViews: n views of one image size, each image filled with its dataset's mark."""

    def __init__(self, name, n, size=(64, 48), mark=0):
        self.dataset_dir, self.size = name, size
        self.rgb = [np.full((size[1], size[0], 3), mark, np.uint8) for _ in range(n)]
        self.labels, self.boxes, self.poses = [None] * n, [(0, 0, 1, 1)] * n, [None] * n

    def __len__(self):
        return len(self.rgb)


class DatasetMixTest(unittest.TestCase):
    def test_each_dataset_is_drawn_by_its_weight_whatever_its_size(self):
        mix = bop_data.MixedViews([(ViewsForTest("sim", 300, mark=1), 3.0), (ViewsForTest("robot", 20, mark=2), 1.0)])
        self.assertEqual(len(mix), 320)
        drawn = mix.sample(np.random.default_rng(1), 8000)
        robot_share = np.mean([mix.rgb[i][0, 0, 0] == 2 for i in drawn])
        self.assertAlmostEqual(robot_share, 0.25, delta=0.02)

    def test_the_device_is_a_gpu_when_torch_sees_one_and_cuda_is_refused_without(self):
        parser = training.make_parser("t", "", "m", "4,4,8,8", 10, 2)
        parser.add_argument("--out-dir", default="out")
        with tempfile.TemporaryDirectory() as d:
            argv = ["--dataset", d]
            args = parser.parse_args(argv)
            training.check_args(parser, args, argv)
            self.assertEqual(args.device.type, "cuda" if torch.cuda.is_available() else "cpu")
            argv = ["--dataset", d, "--device", "cpu"]
            args = parser.parse_args(argv)
            training.check_args(parser, args, argv)
            self.assertEqual(args.device.type, "cpu")
            batch = (torch.zeros(2, 3), np.zeros(4), None)
            moved = training.on_device(args, batch)
            self.assertIs(moved[0], batch[0])  # on the CPU the batch is not copied: CPU training is as it was
            self.assertIs(moved[1], batch[1])
            if not torch.cuda.is_available():
                argv = ["--dataset", d, "--device", "cuda"]
                err = io.StringIO()
                with self.assertRaises(SystemExit) as e, contextlib.redirect_stderr(err):
                    training.check_args(parser, parser.parse_args(argv), argv)
                self.assertEqual(e.exception.code, 1)
                self.assertIn("--device cuda: torch sees no CUDA GPU", err.getvalue())

    def test_datasets_of_other_image_sizes_are_refused_by_name(self):
        with self.assertRaisesRegex(SystemExit, "different image sizes.*'robot' 32x32"):
            bop_data.MixedViews([(ViewsForTest("sim", 3), 1.0), (ViewsForTest("robot", 3, size=(32, 32)), 1.0)])

    def test_dataset_weights_and_init_on_the_command_line(self):
        parser = training.make_parser("t", "", "m", "4,4,8,8", 10, 2)
        parser.add_argument("--out-dir", default="out")
        with tempfile.TemporaryDirectory() as d:
            a, b = os.path.join(d, "a"), os.path.join(d, "b")
            os.makedirs(a)
            os.makedirs(b)
            card = os.path.join(d, "m.model.pbtxt")
            with open(card, "w") as f:
                f.write('name: "m"\nonnx_file: "m.onnx"\n')
            argv = ["--dataset", a + ":3", "--dataset", b, "--init", card]
            args = parser.parse_args(argv)
            training.check_args(parser, args, argv)
            self.assertEqual(args.datasets, [(a, 3.0), (b, 1.0)])
            self.assertEqual(args.dataset, a)
            self.assertEqual(args.init, os.path.join(d, "m.onnx"))
            for bad in (["--dataset", a + ":0"], ["--dataset", a + ":x"], ["--dataset", os.path.join(d, "c")],
                        ["--dataset", a, "--init", os.path.join(d, "none.onnx")]):
                with self.subTest(bad=bad), self.assertRaises(SystemExit) as e:
                    with open(os.devnull, "w") as devnull:
                        saved, sys.stderr = sys.stderr, devnull
                        try:
                            args = parser.parse_args(bad)
                            training.check_args(parser, args, bad)
                        finally:
                            sys.stderr = saved
                self.assertEqual(e.exception.code, 1)


class RoiSamplingTest(unittest.TestCase):
    def test_square_roi_pads_the_larger_side_around_the_centre(self):
        x0, y0, scale = square_roi([100, 50, 200, 90], 1.5, 256)
        self.assertAlmostEqual(scale, 150 / 256)
        # Left edge of the square = x0 - scale / 2 = centre - side / 2.
        self.assertAlmostEqual(x0 - scale / 2, 150 - 75)
        self.assertAlmostEqual(y0 - scale / 2, 70 - 75)

    def test_jitter_stays_in_its_range(self):
        rng = np.random.default_rng(3)
        for _ in range(200):
            x0, y0, scale = square_roi([100, 50, 200, 90], 1.5, 256, 0.25, 0.25, rng)
            self.assertTrue(0.75 * 150 / 256 - 1e-9 <= scale <= 1.25 * 150 / 256 + 1e-9)
            centre_x = x0 - scale / 2 + 128 * scale
            self.assertLessEqual(abs(centre_x - 150), 0.25 * 100 + 1e-9)

    def test_crop_samples_the_image_at_roi_pixel_centres(self):
        image = np.tile(np.arange(400, dtype=np.float32), (300, 1))  # value = column
        x0, y0, scale = 37.25, 12.5, 0.75
        roi = crop(image, x0, y0, scale, 64)
        expected = x0 + scale * np.arange(64)
        np.testing.assert_allclose(roi[10], expected, atol=0.05)  # OpenCV quantises positions to 1/32 px

    def test_code_targets_read_the_label_at_cell_centres(self):
        label = np.zeros((100, 100, 3), np.uint8)
        label[40:60, 40:60] = (0xAB, 0xCD, 255)  # class 0xABCD on a 20 px square
        mask, bits = code_targets(label, 30.0, 30.0, 40 / 256, 256, 64, 16)  # the RoI covers [29.9, 70)
        self.assertEqual(mask.shape, (64, 64))
        # Cell c's centre lies at image 30 + (40/256) (4 c + 1.5); the nearest pixel must fall on [40, 60).
        nearest = np.rint(30 + 40 / 256 * (4 * np.arange(64) + 1.5))
        np.testing.assert_array_equal(mask[32], ((nearest >= 40) & (nearest < 60)).astype(np.float32))
        code = sum(int(bits[k, 32, 32]) << (15 - k) for k in range(16))
        self.assertEqual(code, 0xABCD)
        self.assertEqual(bits[:, 0, 0].sum(), 0)

    def test_cells_outside_the_frame_are_background(self):
        label = np.full((50, 50, 3), 255, np.uint8)
        mask, _ = code_targets(label, -100.0, -100.0, 0.5, 256, 64, 4)  # cell 63 at image 26.75
        self.assertEqual(mask[0, 0], 0)
        self.assertEqual(mask[63, 63], 1)


class LossTest(unittest.TestCase):
    def test_bit_weights_favour_the_bits_being_learned(self):
        weights = train_zebrapose.BitWeights({}, 3)
        weights.state["bit_error"] = np.array([0.0, 0.25, 0.5])
        w = weights.weights().numpy()
        self.assertAlmostEqual(w.mean(), 1.0, places=5)
        self.assertGreater(w[1], w[0])
        self.assertGreater(w[1], w[2])

    def test_loss_is_lower_for_the_right_answer(self):
        mask = torch.zeros(1, 8, 8)
        mask[:, 2:6, 2:6] = 1
        bits = torch.zeros(1, 2, 8, 8)
        bits[:, 0, 2:6, 2:6] = 1
        right = torch.cat([mask.unsqueeze(1) * 20 - 10, bits * 20 - 10], dim=1)
        wrong = -right
        w = torch.ones(2)
        loss_right, error_right = train_zebrapose.zebrapose_loss(right, mask, bits, w)
        loss_wrong, error_wrong = train_zebrapose.zebrapose_loss(wrong, mask, bits, w)
        self.assertLess(loss_right.item(), 0.01)
        self.assertGreater(loss_wrong.item(), 10)
        np.testing.assert_allclose(error_right, [0, 0])
        np.testing.assert_allclose(error_wrong, [1, 1])


class DetectorTargetsTest(unittest.TestCase):
    def test_targets_decode_back_to_the_box(self):
        M = train_detector.letterbox_map((640, 360), (320, 192))
        box = np.array([201.3, 120.7, 377.9, 301.2])
        heat, regression, cell = train_detector.targets(box, M, (320, 192))
        output = np.full((5, 48, 80), -10.0, np.float32)
        output[0, cell[0], cell[1]] = 5.0
        output[1:, cell[0], cell[1]] = regression
        decoded, score = train_detector.decode(output, M)
        np.testing.assert_allclose(decoded, box, atol=1e-3)
        self.assertGreater(score, 0.99)
        self.assertAlmostEqual(heat[cell], 1.0)

    def test_letterbox_keeps_the_aspect_ratio(self):
        M = train_detector.letterbox_map((1280, 720), (320, 192))
        self.assertAlmostEqual(M[0, 0], 0.25)
        self.assertAlmostEqual(M[1, 1], 0.25)
        image = train_detector.letterbox(np.full((720, 1280, 3), 200, np.uint8), M, (320, 192))
        self.assertEqual(image.shape, (192, 320, 3))
        self.assertEqual(image[179, 100, 0], 200)
        self.assertEqual(image[185, 100, 0], 0)  # below the frame: black

    def test_box_outside_the_grid_has_no_target(self):
        M = train_detector.letterbox_map((640, 360), (320, 192))
        heat, _, cell = train_detector.targets(np.array([-300, 10, -200, 50]), M, (320, 192))
        self.assertIsNone(cell)
        self.assertEqual(heat.max(), 0)


class NetworkTest(unittest.TestCase):
    def test_output_is_a_quarter_of_the_input(self):
        model = UNet((4, 4, 8, 8), 13).eval()
        with torch.no_grad():
            self.assertEqual(tuple(model(torch.zeros(1, 3, 256, 256)).shape), (1, 13, 64, 64))
        self.assertGreater(count_macs(model, 256, 256), 0)


class AugmentTest(unittest.TestCase):
    def test_every_step_keeps_shape_and_type_and_changes_the_image(self):
        rng = np.random.default_rng(1)
        image = rng.integers(0, 256, (64, 64, 3), dtype=np.uint8)
        for step, _ in augment.CHAIN:
            out = step(image, np.random.default_rng(2))
            self.assertEqual(out.shape, image.shape, step.__name__)
            self.assertEqual(out.dtype, np.uint8, step.__name__)
        self.assertFalse(np.array_equal(augment.invert(image, np.random.default_rng(0)), image))
        self.assertIs(augment.augment(image, rng, chain_probability=0.0), image)


if __name__ == "__main__":
    unittest.main()
