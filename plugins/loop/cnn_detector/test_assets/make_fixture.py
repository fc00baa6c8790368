#!/usr/bin/env python3
"""Writes the cnn_detector unit test's fixture: a tiny random-weights detector with the plugin's I/O contract.

    PYTHONPATH=tools /usr/bin/python3 plugins/loop/cnn_detector/test_assets/make_fixture.py

Deterministic (seed 1): the same torch version writes the same files.

  tiny_detector.onnx         1 x 3 x 192 x 320 float32 (RGB / 255) -> 1 x 5 x 48 x 80 float32 (heatmap logit, dx, dy,
                             log width, log height); opset 11, fixed shapes, no Identity nodes (the trainer's export,
                             tools/pushflow_tools/perception/onnx_export.py)
  output_f32.bin             the torch output for the fixture input, 1 x 5 x 48 x 80 float32 little-endian, C order
  tiny_detector.model.pbtxt  the model card (input_width 320, input_height 192, no code book)
  stride1.onnx               a 1 x 1 convolution, 1 x 3 x 192 x 320 -> 1 x 5 x 192 x 320: a network whose output
                             breaks the contract (stride 1, not 4), for the test of open's shape check

The fixture input is not stored: it is a formula both sides compute, fixture_image() here and in
cnn_detector_test.cpp (an RGB8 320 x 192 image, value (x, y, c) below).

The network has the op kinds of tools/pushflow_tools/perception/unet.py: strided 3x3 convolutions with batch norm
and ReLU, a residual addition, a nearest 2x upsampling, a skip concatenation and a 1 x 1 head. Its weights are random;
the head is then scaled so that the output looks like a detector's on the fixture input: heatmap logits of unit spread
whose maximum is 1.0 (score 0.73) at one cell, offsets of spread 0.2 cells around 0, log sizes around log 64
(width) and log 40 (height) with spread 0.1.
"""
import math
import os
import sys

import numpy as np
import torch
from torch import nn

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "..", "lib", "model_card", "testing"))

import onnx_fixture  # noqa: E402  (plugins/lib/model_card/testing: the trainer's ONNX export and the .bin files)

WIDTH, HEIGHT, STRIDE = 320, 192, 4


def fixture_image():
    """H x W x 3 uint8, RGB: a gradient plus a deterministic integer texture (cnn_detector_test.cpp has the same)."""
    y, x, c = np.mgrid[0:HEIGHT, 0:WIDTH, 0:3].astype(np.int64)
    return ((x + 2 * y + 85 * c + 4 * ((7 * x * x + 3 * y * y + x * y + 31 * c) % 61)) % 256).astype(np.uint8)


def block(c_in, c_out, stride):
    return nn.Sequential(nn.Conv2d(c_in, c_out, 3, stride, 1, bias=False), nn.BatchNorm2d(c_out), nn.ReLU())


class TinyDetector(nn.Module):
    def __init__(self):
        super().__init__()
        self.stem = block(3, 8, 2)    # 1/2
        self.down = block(8, 8, 2)    # 1/4: the output grid
        self.res = nn.Sequential(nn.Conv2d(8, 8, 3, 1, 1, bias=False), nn.BatchNorm2d(8))
        self.deep = block(8, 8, 2)    # 1/8
        self.fuse = block(16, 8, 1)   # 1/4, after the skip
        self.head = nn.Conv2d(8, 5, 1)

    def forward(self, x):
        s4 = self.down(self.stem(x))
        s4 = torch.relu(s4 + self.res(s4))
        up = nn.functional.interpolate(self.deep(s4), scale_factor=2.0, mode="nearest")
        return self.head(self.fuse(torch.cat([s4, up], dim=1)))


def main():
    torch.manual_seed(1)
    net = TinyDetector()
    onnx_fixture.randomize_batch_norm(net)
    net.eval()

    image = fixture_image()
    x = onnx_fixture.input_blob(image)

    # Per output channel: unit spread, then the scale and centre a detector's output has (see the docstring).
    with torch.no_grad():
        net.head.bias.zero_()
        y = net(x)[0].flatten(1)
        std = y.std(dim=1) + 1e-6
        spread = torch.tensor([1.0, 0.2, 0.2, 0.1, 0.1])
        gain = spread / std
        net.head.weight.mul_(gain.view(-1, 1, 1, 1))
        y = y * gain.view(-1, 1)
        centre = torch.tensor([1.0, 0.0, 0.0, math.log(64.0), math.log(40.0)])
        anchor = torch.stack([y[0].max(), y[1].mean(), y[2].mean(), y[3].mean(), y[4].mean()])
        net.head.bias.copy_(centre - anchor)

    onnx_path = os.path.join(HERE, "tiny_detector.onnx")
    model, digest = onnx_fixture.export(net, onnx_path, HEIGHT, WIDTH)

    with torch.no_grad():
        y = net(x).numpy()
    assert y.shape == (1, 5, HEIGHT // STRIDE, WIDTH // STRIDE), y.shape
    onnx_fixture.write_f32(y, os.path.join(HERE, "output_f32.bin"))
    heat = y[0, 0].ravel()
    best, second = np.sort(heat)[-1], np.sort(heat)[-2]
    row, col = np.unravel_index(np.argmax(y[0, 0]), y[0, 0].shape)

    stride1_path = os.path.join(HERE, "stride1.onnx")
    onnx_fixture.export(nn.Conv2d(3, 5, 1), stride1_path, HEIGHT, WIDTH)

    with open(os.path.join(HERE, "tiny_detector.model.pbtxt"), "w") as f:
        f.write(f"""# cnn_detector test fixture, written by make_fixture.py: random weights, not a trained model.
name: "tiny_detector_random"
onnx_file: "tiny_detector.onnx"
onnx_sha256: "{digest}"
input_width: {WIDTH}
input_height: {HEIGHT}
output_size: 0
code_bits: 0
training_config: "none: random weights (torch.manual_seed(1)), plugins/loop/cnn_detector/test_assets/make_fixture.py"
train_minutes: 0
metric {{ key: "best_score" value: {1 / (1 + math.exp(-best)):.4f} note: "on the fixture image" }}
""")
    print(onnx_fixture.describe(model, onnx_path, digest))
    print(f"best heatmap logit {best:.4f} at row {row} col {col} (next {second:.4f}); "
          f"offsets {y[0, 1:3].min():.3f}..{y[0, 1:3].max():.3f}; "
          f"sizes {np.exp(y[0, 3]).min():.1f}..{np.exp(y[0, 3]).max():.1f} x "
          f"{np.exp(y[0, 4]).min():.1f}..{np.exp(y[0, 4]).max():.1f}")


if __name__ == "__main__":
    main()
