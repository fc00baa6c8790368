#!/usr/bin/env python3
"""Writes the zebrapose unit test's fixture: a tiny random-weights code network with the plugin's I/O contract.

    /usr/bin/python3 plugins/zebrapose/test_assets/make_fixture.py

Deterministic (seed 1): the same torch version writes the same files.

  tiny.onnx         1 x 3 x 256 x 256 float32 (RGB / 255) -> 1 x 5 x 64 x 64 float32 logits (mask + 4 code bits);
                    opset 11, fixed shapes, no Identity nodes
  input_rgb8.bin    a 256 x 256 RGB8 image, row-major H x W x 3 uint8
  output_f32.bin    the torch output for it, 1 x 5 x 64 x 64 float32 little-endian, C order
  tiny.model.pbtxt  the model card (codes: the shipped 16-level obj_000001.pfcodes, truncated to 4 bits)

The network has the op kinds a ZebraPose-style encoder-decoder uses: strided convolutions with batch norm and ReLU,
a bilinear 2x upsampling, a skip concatenation, and a 1 x 1 output convolution. Its weights are random; each output
channel is centred on its median for the fixture image and scaled to unit spread, so about half its logits are
positive.
"""
import hashlib
import os

import numpy as np
import onnx
import torch
from torch import nn

HERE = os.path.dirname(os.path.abspath(__file__))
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


def remove_identity_nodes(model):
    """Drops every Identity node, wiring its consumers (and a graph output) to its input."""
    graph = model.graph
    rename = {}
    for node in list(graph.node):
        if node.op_type == "Identity":
            rename[node.output[0]] = node.input[0]
            graph.node.remove(node)

    def resolve(name):
        while name in rename:
            name = rename[name]
        return name

    for node in graph.node:
        for i, name in enumerate(node.input):
            node.input[i] = resolve(name)
    for out in graph.output:
        if out.name in rename:  # keep the output's name: give the producing node's output that name
            src = resolve(out.name)
            for node in graph.node:
                for i, name in enumerate(node.output):
                    if name == src:
                        node.output[i] = out.name
                for i, name in enumerate(node.input):
                    if name == src:
                        node.input[i] = out.name
    return len(rename)


def main():
    torch.manual_seed(1)
    net = TinyCodeNet()
    with torch.no_grad():  # random running statistics, so batch norm is not an identity
        for m in net.modules():
            if isinstance(m, nn.BatchNorm2d):
                m.running_mean.uniform_(-0.2, 0.2)
                m.running_var.uniform_(0.5, 1.5)
                m.weight.uniform_(0.5, 1.5)
                m.bias.uniform_(-0.1, 0.1)
    net.eval()

    rng = np.random.default_rng(1)
    # A smooth gradient plus noise, so neighbouring pixels correlate as in a photo.
    yy, xx = np.mgrid[0:INPUT_SIZE, 0:INPUT_SIZE]
    base = np.stack([xx, yy, (xx + yy) // 2], axis=-1).astype(np.float64)
    image = np.clip(base + rng.normal(0, 40, base.shape), 0, 255).astype(np.uint8)  # H x W x 3, RGB
    x = torch.from_numpy(image.astype(np.float32) / 255.0).permute(2, 0, 1).unsqueeze(0).contiguous()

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
    torch.onnx.export(net, x, onnx_path, opset_version=11, input_names=["rgb"], output_names=["codes"],
                      do_constant_folding=True)
    model = onnx.load(onnx_path)
    removed = remove_identity_nodes(model)
    onnx.checker.check_model(model)
    onnx.save(model, onnx_path)
    assert not any(n.op_type == "Identity" for n in model.graph.node)

    with torch.no_grad():
        y = net(x).numpy().astype("<f4")
    assert y.shape == (1, 1 + CODE_BITS, OUTPUT_SIZE, OUTPUT_SIZE), y.shape
    image.tofile(os.path.join(HERE, "input_rgb8.bin"))
    y.tofile(os.path.join(HERE, "output_f32.bin"))

    digest = hashlib.sha256(open(onnx_path, "rb").read()).hexdigest()
    with open(os.path.join(HERE, "tiny.model.pbtxt"), "w") as f:
        f.write(f"""# zebrapose test fixture, written by make_fixture.py: random weights, not a trained model.
name: "tiny_random"
onnx_file: "tiny.onnx"
onnx_sha256: "{digest}"
input_size: {INPUT_SIZE}
output_size: {OUTPUT_SIZE}
code_bits: {CODE_BITS}
codes_file: "plugins/zebrapose/assets/obj_000001.pfcodes"
training_config: "none: random weights (torch.manual_seed(1)), plugins/zebrapose/test_assets/make_fixture.py"
train_minutes: 0
metric {{ key: "mask_positive_fraction" value: {float((y[0, 0] > 0).mean()):.4f} note: "on input_rgb8.bin" }}
""")
    ops = sorted({n.op_type for n in model.graph.node})
    print(f"tiny.onnx: {os.path.getsize(onnx_path)} bytes, {len(model.graph.node)} nodes ({', '.join(ops)}), "
          f"{removed} Identity nodes removed, sha256 {digest}")
    print(f"output logits: range {y.min():.3f}..{y.max():.3f}, mask positive {(y[0, 0] > 0).mean():.3f}")


if __name__ == "__main__":
    main()
