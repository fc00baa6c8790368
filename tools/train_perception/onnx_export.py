"""ONNX export that OpenCV 4.6 DNN loads: fixed input shape, no dynamic axes, opset 11, and without the Identity
nodes torch 1.13 puts on initializers (OpenCV's importer rejects a graph whose constant inputs come through them)."""
import hashlib

import onnx
import torch


def remove_identity_nodes(model):
    """Rewires every consumer of an Identity node's output to the node's input and drops the node. Returns how many
    were removed. An Identity feeding a graph output is kept by renaming its input instead."""
    graph = model.graph
    outputs = {o.name for o in graph.output}
    removed = 0
    for node in list(graph.node):
        if node.op_type != "Identity":
            continue
        source, target = node.input[0], node.output[0]
        if target in outputs:
            # Rename the producer's output (or the initializer) to the graph output's name.
            for other in graph.node:
                other.output[:] = [target if o == source else o for o in other.output]
                other.input[:] = [target if i == source else i for i in other.input]
            for init in graph.initializer:
                if init.name == source:
                    init.name = target
        else:
            for other in graph.node:
                other.input[:] = [source if i == target else i for i in other.input]
        graph.node.remove(node)
        removed += 1
    return removed


def export(model, path, input_height, input_width, opset=11):
    """Writes `model` (eval mode) to `path`; returns the file's SHA-256 hex digest."""
    model = model.eval()
    dummy = torch.zeros(1, 3, input_height, input_width)
    torch.onnx.export(model, dummy, path, opset_version=opset, input_names=["image"], output_names=["output"],
                      do_constant_folding=True, dynamic_axes=None)
    proto = onnx.load(path)
    remove_identity_nodes(proto)
    onnx.checker.check_model(proto)
    onnx.save(proto, path)
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def identity_count(path):
    return sum(1 for n in onnx.load(path).graph.node if n.op_type == "Identity")
