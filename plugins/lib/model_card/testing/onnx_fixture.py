"""What the test fixture scripts of the ONNX plugins share (plugins/loop/zebrapose/test_assets/make_fixture.py,
plugins/loop/cnn_detector/test_assets/make_fixture.py): random batch-norm statistics, the image-to-input conversion, the
ONNX export (the trainer's own, pushflow_tools.perception.onnx_export in tools/pushflow_tools: opset 11, fixed shapes,
input "image", output "output", no Identity nodes) and the float32 .bin files the C++ tests read
(model_card/testing/model_card_test_util.h). Test-only.

The scripts run with the repository's tools/ on PYTHONPATH, where the package is:

    PYTHONPATH=tools /usr/bin/python3 plugins/loop/zebrapose/test_assets/make_fixture.py
"""
import os
import sys

import numpy as np
import onnx
import torch
from torch import nn

try:
    from pushflow_tools.perception import onnx_export
except ModuleNotFoundError as e:
    if e.name != "pushflow_tools":
        raise
    sys.exit(f"{os.path.basename(sys.argv[0])}: no module pushflow_tools: run it with PYTHONPATH=tools from the "
             "repository root")


def randomize_batch_norm(net):
    """Random running statistics and affine parameters for every BatchNorm2d, so batch norm is not an identity."""
    with torch.no_grad():
        for m in net.modules():
            if isinstance(m, nn.BatchNorm2d):
                m.running_mean.uniform_(-0.2, 0.2)
                m.running_var.uniform_(0.5, 1.5)
                m.weight.uniform_(0.5, 1.5)
                m.bias.uniform_(-0.1, 0.1)


def input_blob(image):
    """An H x W x 3 uint8 RGB image as the networks' input: 1 x 3 x H x W float32, pixel / 255."""
    return torch.from_numpy(image.astype(np.float32) / 255.0).permute(2, 0, 1).unsqueeze(0).contiguous()


def export(net, path, input_height, input_width):
    """Writes `net` to `path` with the trainer's export; returns (the ONNX model as written, its SHA-256 hex)."""
    digest = onnx_export.export(net, path, input_height, input_width)
    model = onnx.load(path)
    assert not any(n.op_type == "Identity" for n in model.graph.node), path
    return model, digest


def write_f32(array, path):
    """Writes `array` as float32 little-endian, C order (what the C++ tests' read_f32_file reads)."""
    np.ascontiguousarray(array).astype("<f4").tofile(path)


def describe(model, path, digest):
    """A line for the script's output: size, node count and kinds, digest."""
    ops = sorted({n.op_type for n in model.graph.node})
    return (f"{os.path.basename(path)}: {os.path.getsize(path)} bytes, {len(model.graph.node)} nodes "
            f"({', '.join(ops)}), no Identity nodes, sha256 {digest}")
