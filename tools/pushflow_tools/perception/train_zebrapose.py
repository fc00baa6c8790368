"""pushflow-train-zebrapose: trains the zebrapose correspondence network on a BOP dataset with code labels, on the
CPU, and exports what the plugin loads: <out-dir>/<name>.onnx, <name>.model.pbtxt (the model card) and
<name>.sha256.

    pushflow run graphs/make_dataset.pbtxt --set bop.output_dir=data/zp --set bop.num_images=6000
    pushflow-code-labels --dataset data/zp
    /usr/bin/python3 tools/train_perception/train_zebrapose.py --dataset data/zp

Training samples are RoIs of the ground-truth box (the model's bounding box projected with the true pose), jittered
by +-25% in scale and shift, squared and padded 1.5 as pose_to_bbox does, with the thesis' augmentations. The loss is
ZebraPose's: 3 x per-bit BCE inside the visible mask, hierarchically weighted, plus an L1 mask loss.

Checkpoints (--checkpoint, default <out-dir>/../checkpoints/<name>.pt, outside the shipped assets) are written every
--checkpoint-every iterations, on Ctrl-C and when --minutes runs out; the same command with --resume continues.
Exit codes: 0 model exported, 1 bad arguments or data, 3 stopped by --minutes (resumable), 130 interrupted.
"""
import os
import sys

import numpy as np
import torch

from pushflow_tools.perception import augment, training
from pushflow_tools.perception.bop_data import BopViews, training_views
from pushflow_tools.perception.cli import ROOT
from pushflow_tools.perception.roi_sampling import code_targets, crop, square_roi
from pushflow_tools.perception.unet import UNet, count_macs

INPUT_SIZE = 256
OUTPUT_SIZE = 64
PAD_RATIO = 1.5  # pose_to_bbox's pad_ratio
JITTER = 0.25    # scale and shift jitter of the training RoIs


def parse_args(argv):
    p = training.make_parser("pushflow-train-zebrapose", __doc__, "zebrapose", "16,24,48,96", 3000, 16)
    p.add_argument("--out-dir", default="plugins/loop/zebrapose/assets", help="where the model files go")
    p.add_argument("--codes", default="plugins/assets/obj_000001.pfcodes",
                   help="the 16-level code book the label images were made with; the card names a shared asset "
                   "(plugins/assets/) by its name, another file relative to --out-dir")
    p.add_argument("--code-bits", type=int, default=12, help="bit channels, most significant first")
    args = p.parse_args(argv)
    if not 1 <= args.code_bits <= 16:
        p.error("--code-bits must be in 1..16 (the label images hold 16-level codes)")
    training.check_args(p, args, argv)
    try:
        with open(args.codes, "rb") as f:
            header = f.read(12)
    except OSError as e:
        p.error(f"--codes: {e}")
    if header[:8] != b"PFCODES1" or int.from_bytes(header[8:12], "little") != 16:
        p.error(f"--codes '{args.codes}' is not a 16-level .pfcodes code book")
    return args


class BitWeights:
    """ZebraPose's hierarchical weighting: bit k weighs exp(3 min(h_k, 0.51 - h_k)), h_k a running average of its
    error rate inside the mask, normalised to mean 1. A bit still at chance (h = 0.5) and a learned one (h = 0) weigh
    little, the bit being learned most; the coarse bits are learned first and hand the weight on to the finer ones."""

    def __init__(self, state, bits, momentum=0.99):
        self.state = state  # the trainer's checkpointed dict
        self.state.setdefault("bit_error", np.full(bits, 0.5))
        self.momentum = momentum

    @property
    def error(self):
        return self.state["bit_error"]

    def update(self, batch_error):
        self.state["bit_error"] = self.momentum * self.error + (1 - self.momentum) * batch_error

    def weights(self):
        w = np.exp(3.0 * np.minimum(self.error, 0.51 - self.error))
        return torch.tensor(w / w.mean(), dtype=torch.float32)


def make_batch(views, indices, rng, code_bits, augment_images):
    """Inputs and targets of views[indices]: RoIs jittered (and augmented) when `rng` is given, else plain."""
    images, masks, bits = [], [], []
    for i in indices:
        x0, y0, scale = square_roi(views.boxes[i], PAD_RATIO, INPUT_SIZE, JITTER, JITTER, rng)
        roi = crop(views.rgb[i], x0, y0, scale, INPUT_SIZE)
        if augment_images:
            roi = augment.augment(roi, rng)
        m, b = code_targets(views.labels[i], x0, y0, scale, INPUT_SIZE, OUTPUT_SIZE, code_bits)
        images.append(roi)
        masks.append(m)
        bits.append(b)
    return training.to_input_tensor(images), torch.from_numpy(np.stack(masks)), torch.from_numpy(np.stack(bits))


def zebrapose_loss(logits, mask, bits, bit_weights):
    """3 x code loss + mask loss: L1 between the mask probability and the visible mask, and per-bit BCE over the
    cells of the ground-truth mask, weighted per bit. Returns (loss, per-bit error rate inside the mask)."""
    mask_loss = (torch.sigmoid(logits[:, 0]) - mask).abs().mean()
    bit_logits = logits[:, 1:]
    bce = torch.nn.functional.binary_cross_entropy_with_logits(bit_logits, bits, reduction="none")
    inside = mask.unsqueeze(1)
    cells = inside.sum().clamp(min=1.0)
    per_bit = (bce * inside).sum(dim=(0, 2, 3)) / cells
    code_loss = (per_bit * bit_weights).mean()
    with torch.no_grad():
        wrong = ((bit_logits > 0).float() != bits).float() * inside
        error = (wrong.sum(dim=(0, 2, 3)) / cells).cpu().numpy()
    return 3.0 * code_loss + mask_loss, error


def evaluate(args, model, views, code_bits):
    """(mask IoU, per-bit error rate inside the true mask) on the plain ground-truth RoIs of `views`."""
    inter = union = cells = 0.0
    errors = np.zeros(code_bits)
    for start in range(0, len(views), 32):
        x, m, b = training.on_device(args, make_batch(views, range(start, min(start + 32, len(views))), None,
                                                      code_bits, False))
        out = model(x)
        pred, gt = out[:, 0] > 0, m > 0.5
        inter += (pred & gt).sum().item()
        union += (pred | gt).sum().item()
        errors += (((out[:, 1:] > 0).float() != b).float() * m.unsqueeze(1)).sum(dim=(0, 2, 3)).cpu().numpy()
        cells += m.sum().item()
    return inter / max(union, 1.0), errors / max(cells, 1.0)


def card_codes_file(codes, out_dir):
    """How the card names the code book: a shared asset by its name (pushflow::resolve_path finds it), another file
    relative to the card's folder."""
    shared = os.path.join(ROOT, "plugins", "assets")
    if os.path.dirname(os.path.abspath(codes)) == os.path.abspath(shared):
        return os.path.basename(codes)
    return os.path.relpath(os.path.abspath(codes), os.path.abspath(out_dir))


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    args = parse_args(argv)
    train = training_views(args.datasets, args.max_views)
    val = BopViews(args.dataset, "test", args.val_views)
    model = UNet(args.widths, 1 + args.code_bits)
    training.init_model(args, model, make_batch(train, range(min(len(train), 64)), None, args.code_bits, False)[0])
    macs = count_macs(model, INPUT_SIZE, INPUT_SIZE)
    trainer = training.Trainer(args, model)
    bit_weights = BitWeights(trainer.extra_state, args.code_bits)
    if args.resume:
        trainer.resume()
    print(f"{args.name}: widths {args.widths}, {args.code_bits} bits, {macs / 1e6:.0f} MMAC, {len(train)} training "
          f"views, {args.iterations} iterations of {args.batch}", file=sys.stderr)

    def step(rng):
        x, m, b = training.on_device(args, make_batch(train, train.sample(rng, args.batch), rng, args.code_bits,
                                                      not args.no_augment))
        loss, error = zebrapose_loss(model(x), m, b, bit_weights.weights().to(args.device))
        bit_weights.update(error)
        e = bit_weights.error
        return loss, f"bit error MSB {e[0]:.3f} mid {e[len(e) // 2]:.3f} LSB {e[-1]:.3f}"

    def validate():
        iou, error = evaluate(args, model, val, args.code_bits)
        return f"mask IoU {iou:.3f}, bit error {np.array2string(error, precision=3)}"

    code = trainer.run(step, validate)
    if code != training.EXIT_OK:
        return code
    with torch.no_grad():
        iou, error = evaluate(args, model, val, args.code_bits)
    print(f"validation on {len(val)} test views: mask IoU {iou:.3f}, bit error {np.array2string(error, precision=3)}")
    training.export_model(
        args, model, INPUT_SIZE, INPUT_SIZE,
        [("input_size", INPUT_SIZE), ("output_size", OUTPUT_SIZE), ("code_bits", args.code_bits),
         ("codes_file", card_codes_file(args.codes, args.out_dir))],
        [("mmac", macs / 1e6, "multiply-accumulates per RoI, millions"),
         ("val_mask_iou", iou, f"ground-truth RoIs of {len(val)} test-split views"),
         ("val_bit_error_msb", error[0], "first bit, inside the true mask"),
         ("val_bit_error_lsb", error[-1], f"bit {args.code_bits}, inside the true mask")],
        len(train), trainer.seconds / 60)
    return training.EXIT_OK

