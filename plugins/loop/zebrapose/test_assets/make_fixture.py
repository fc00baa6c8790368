#!/usr/bin/env python3
"""Writes the zebrapose unit test's fixture: a tiny random-weights code network with the plugin's I/O contract.

    PYTHONPATH=tools /usr/bin/python3 plugins/loop/zebrapose/test_assets/make_fixture.py

Deterministic (seed 1): the same torch version writes the same files.

  tiny.onnx         1 x 3 x 256 x 256 float32 (RGB / 255) -> 1 x 5 x 64 x 64 float32 logits (mask + 4 code bits);
                    opset 11, fixed shapes, no Identity nodes (pushflow_tools.perception.onnx_export, the trainer's
                    export: input "image", output "output")
  input_rgb8.bin    a 256 x 256 RGB8 image, row-major H x W x 3 uint8
  output_f32.bin    the torch output for it, 1 x 5 x 64 x 64 float32 little-endian, C order
  tiny.model.pbtxt  the model card (codes: the shipped 16-level obj_000001.pfcodes, truncated to 4 bits)

The network has the op kinds a ZebraPose-style encoder-decoder uses: strided convolutions with batch norm and ReLU,
a bilinear 2x upsampling, a skip concatenation, and a 1 x 1 output convolution. Its weights are random; each output
channel is centred on its median for the fixture image and scaled to unit spread, so about half its logits are
positive.
"""
import os
import sys

import numpy as np
import torch
from torch import nn

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "..", "lib", "model_card", "testing"))

import onnx_fixture  # noqa: E402  (plugins/lib/model_card/testing: the trainer's ONNX export and the .bin files)

INPUT_SIZE, OUTPUT_SIZE, CODE_BITS = 256, 64, 4


def block(c_in, c_out, stride):
    return nn.Sequential(nn.Conv2d(c_in, c_out, 3, stride, 1, bias=False), nn.BatchNorm2d(c_out), nn.ReLU())


class TinyCodeNet(nn.Module):
    def __init__(self):
        super().__init__()
        self.down1 = block(3, 8, 2)   # 128
        self.down2 = block(8, 8, 2)   # 64
        self.down3 = block(8, 8, 2)   # 32
        self.fuse = block(16, 8, 1)   # 64, after the skip
        self.head = nn.Conv2d(8, 1 + CODE_BITS, 1)

    def forward(self, x):
        x64 = self.down2(self.down1(x))
        up = nn.functional.interpolate(self.down3(x64), scale_factor=2.0, mode="bilinear", align_corners=False)
        return self.head(self.fuse(torch.cat([x64, up], dim=1)))


def main():
    torch.manual_seed(1)
    net = TinyCodeNet()
    onnx_fixture.randomize_batch_norm(net)
    net.eval()

    rng = np.random.default_rng(1)
    # A smooth gradient plus noise, so neighbouring pixels correlate as in a photo.
    yy, xx = np.mgrid[0:INPUT_SIZE, 0:INPUT_SIZE]
    base = np.stack([xx, yy, (xx + yy) // 2], axis=-1).astype(np.float64)
    image = np.clip(base + rng.normal(0, 40, base.shape), 0, 255).astype(np.uint8)  # H x W x 3, RGB
    x = onnx_fixture.input_blob(image)

    # Output logits of order 1 with about half of every channel positive: each output channel is centred on its
    # median for this input and scaled to unit standard deviation.
    with torch.no_grad():
        net.head.bias.zero_()
        y = net(x)[0].flatten(1)
        net.head.bias.copy_(-y.median(dim=1).values)
        scale = 1.0 / (y.std(dim=1) + 1e-6)
        net.head.weight.mul_(scale.view(-1, 1, 1, 1))
        net.head.bias.mul_(scale)

    onnx_path = os.path.join(HERE, "tiny.onnx")
    model, digest = onnx_fixture.export(net, onnx_path, INPUT_SIZE, INPUT_SIZE)

    with torch.no_grad():
        y = net(x).numpy()
    assert y.shape == (1, 1 + CODE_BITS, OUTPUT_SIZE, OUTPUT_SIZE), y.shape
    image.tofile(os.path.join(HERE, "input_rgb8.bin"))
    onnx_fixture.write_f32(y, os.path.join(HERE, "output_f32.bin"))

    with open(os.path.join(HERE, "tiny.model.pbtxt"), "w") as f:
        f.write(f"""# zebrapose test fixture, written by make_fixture.py: random weights, not a trained model.
name: "tiny_random"
onnx_file: "tiny.onnx"
onnx_sha256: "{digest}"
input_size: {INPUT_SIZE}
output_size: {OUTPUT_SIZE}
code_bits: {CODE_BITS}
codes_file: "obj_000001.pfcodes"
training_config: "none: random weights (torch.manual_seed(1)), plugins/loop/zebrapose/test_assets/make_fixture.py"
train_minutes: 0
metric {{ key: "mask_positive_fraction" value: {float((y[0, 0] > 0).mean()):.4f} note: "on input_rgb8.bin" }}
""")
    print(onnx_fixture.describe(model, onnx_path, digest))
    print(f"output logits: range {y.min():.3f}..{y.max():.3f}, mask positive {(y[0, 0] > 0).mean():.3f}")


if __name__ == "__main__":
    main()
