"""ONNX export that OpenCV 4.6 DNN loads: fixed input shape, no dynamic axes, opset 11, and without the Identity
nodes torch 1.13 puts on initializers (OpenCV's importer rejects a graph whose constant inputs come through them)."""
import hashlib

import onnx
import onnx.numpy_helper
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


def load_into(model, path, images=None):
    """Sets `model`'s weights from an ONNX file that `export` wrote from a model of the same shape: the start of a
    fine-tuning. The export folds each BatchNorm into the convolution before it, so the convolutions are matched in
    the order they run (shapes must agree) and each folded BatchNorm becomes the identity plus the folded bias. With
    `images` (a batch of the training inputs) each such BatchNorm then takes the mean and spread of its convolution's
    output over them as its running statistics and, as its scale and shift, what undoes them: the network computes
    the same in eval mode, and in training mode its batch statistics start where the data puts them. Returns the
    number of convolutions; raises ValueError naming the first mismatch."""
    convs = []
    hooks = [m.register_forward_hook(lambda m, i, o: convs.append(m))
             for m in model.modules() if isinstance(m, torch.nn.Conv2d)]
    proto = onnx.load(path)
    shape = next(i for i in proto.graph.input if i.name == "image").type.tensor_type.shape.dim
    was_training = model.training
    model.eval()
    with torch.no_grad():
        model(torch.zeros(1, 3, shape[2].dim_value, shape[3].dim_value))
    for h in hooks:
        h.remove()
    folded = {}  # conv -> the BatchNorm right after it
    for seq in model.modules():
        children = list(seq.children())
        for a, b in zip(children, children[1:]):
            if isinstance(a, torch.nn.Conv2d) and isinstance(b, torch.nn.BatchNorm2d):
                folded[a] = b
    weights = {i.name: onnx.numpy_helper.to_array(i) for i in proto.graph.initializer}
    nodes = [n for n in proto.graph.node if n.op_type == "Conv"]
    if len(nodes) != len(convs):
        raise ValueError(f"'{path}' has {len(nodes)} convolutions, the network {len(convs)}: not the same shape")
    with torch.no_grad():
        for k, (node, conv) in enumerate(zip(nodes, convs)):
            w = torch.from_numpy(weights[node.input[1]].copy())
            if tuple(w.shape) != tuple(conv.weight.shape):
                raise ValueError(f"'{path}': convolution {k} is {tuple(w.shape)}, the network's "
                                 f"{tuple(conv.weight.shape)}: not the same shape (--widths?)")
            b = torch.from_numpy(weights[node.input[2]].copy()) if len(node.input) > 2 else torch.zeros(w.shape[0])
            conv.weight.copy_(w)
            bn = folded.get(conv)
            if bn is not None:
                bn.weight.fill_(1.0)
                bn.bias.copy_(b)
                bn.running_mean.zero_()
                bn.running_var.fill_(1.0 - bn.eps)  # (x - 0) / sqrt(var + eps) = x
            elif conv.bias is not None:
                conv.bias.copy_(b)
        if images is not None:
            calibrate_folded_batchnorms(model, folded, images)
    model.train(was_training)
    return len(convs)


def calibrate_folded_batchnorms(model, folded, images):
    """Each folded BatchNorm (identity plus bias b after load_into) becomes (z - mean) / std * std + mean + b, with
    the mean and variance of its convolution's output z over `images`: the same function in eval mode."""
    stats = {}
    hooks = [conv.register_forward_hook(
        lambda m, i, z: stats.__setitem__(m, (z.mean(dim=(0, 2, 3)), z.var(dim=(0, 2, 3), unbiased=False))))
        for conv in folded]
    model.eval()
    model(images)
    for h in hooks:
        h.remove()
    for conv, bn in folded.items():
        mean, var = stats[conv]
        bn.running_mean.copy_(mean)
        bn.running_var.copy_(var)
        bn.bias.add_(mean)
        bn.weight.copy_(torch.sqrt(var + bn.eps))
