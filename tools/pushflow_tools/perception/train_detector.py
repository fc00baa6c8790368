"""pushflow-train-detector: trains the cnn_detector network, the full-frame baseline the thesis assumed (a 2D
detector on every whole frame), on a BOP dataset, on the CPU, and exports what the plugin loads:
<out-dir>/<name>.onnx, <name>.model.pbtxt and <name>.sha256.

    /usr/bin/python3 tools/train_perception/train_detector.py --dataset data/zp

The network is a CenterNet-style single-object detector on the letterboxed frame (W x H input, top-left aligned, the
rest black): a centre heatmap, the centre's sub-cell offset and the log box size, at a quarter of the input
resolution. The box it learns is the one pose_to_bbox projects (the model's bounding-box corners under the true
pose), so its RoI is made exactly as pose_to_bbox's. Training frames are randomly scaled (0.75..1.25) and shifted
(+-15% of the frame) and augmented. Loss: CenterNet's focal loss on the heatmap plus L1 on offset and log size at
the centre cell. Checkpoints, --resume, --minutes and exit codes as pushflow-train-zebrapose.
"""
import sys

import cv2
import numpy as np
import torch

from pushflow_tools.perception import augment, training
from pushflow_tools.perception.bop_data import BopViews, training_views
from pushflow_tools.perception.unet import UNet, count_macs

STRIDE = 4


def parse_args(argv):
    p = training.make_parser("pushflow-train-detector", __doc__, "cnn_detector", "16,24,48,96", 2000, 16)
    p.add_argument("--out-dir", default="plugins/loop/cnn_detector/assets", help="where the model files go")
    p.add_argument("--input-width", type=int, default=320)
    p.add_argument("--input-height", type=int, default=192)
    args = p.parse_args(argv)
    if args.input_width % 32 or args.input_height % 32 or args.input_width <= 0 or args.input_height <= 0:
        p.error("--input-width and --input-height must be positive multiples of 32")
    training.check_args(p, args, argv)
    return args


def letterbox_map(frame_size, input_size, zoom=1.0, shift=(0.0, 0.0)):
    """The affine frame pixel -> input pixel map (2 x 3) of the letterbox, pixel-centre convention:
    p_in = (p_frame + 0.5) * s - 0.5 (+ shift, in input pixels, for augmentation), s = min(W / w, H / h) * zoom.
    Without zoom and shift, the plugin's cv::resize to (round(w s), round(h s)) uses the same map up to rounding."""
    (w, h), (W, H) = frame_size, input_size
    s = min(W / w, H / h)
    sx = sy = s * zoom
    if zoom == 1.0 and shift == (0.0, 0.0):
        sx, sy = round(w * s) / w, round(h * s) / h
    return np.array([[sx, 0, 0.5 * sx - 0.5 + shift[0]], [0, sy, 0.5 * sy - 0.5 + shift[1]]])


def letterbox(rgb, M, input_size):
    """The network's input: the frame warped by M (bilinear), black outside."""
    return cv2.warpAffine(rgb, M, input_size, flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT, borderValue=0)


def targets(box, M, input_size):
    """(heatmap [h, w], regression [4], cell (row, col) or None) of a frame box [x0, y0, x1, y1] under M."""
    W, H = input_size
    w, h = W // STRIDE, H // STRIDE
    x0, y0 = M @ np.array([box[0], box[1], 1.0])
    x1, y1 = M @ np.array([box[2], box[3], 1.0])
    cx, cy, bw, bh = 0.5 * (x0 + x1), 0.5 * (y0 + y1), x1 - x0, y1 - y0
    heat = np.zeros((h, w), np.float32)
    # Cell (col j) covers input pixels [4 j, 4 j + 4), centre 4 j + 1.5.
    col, row = int(np.floor((cx + 0.5) / STRIDE)), int(np.floor((cy + 0.5) / STRIDE))
    if not (0 <= col < w and 0 <= row < h) or bw < 2 or bh < 2:
        return heat, np.zeros(4, np.float32), None
    sigma = max(0.8, min(bw, bh) / STRIDE / 6.0)  # about CenterNet's radius rule, in cells
    jj, ii = np.meshgrid(np.arange(w), np.arange(h))
    heat = np.exp(-((jj - col) ** 2 + (ii - row) ** 2) / (2 * sigma ** 2)).astype(np.float32)
    regression = np.array([(cx - (STRIDE * col + 1.5)) / STRIDE, (cy - (STRIDE * row + 1.5)) / STRIDE,
                           np.log(bw), np.log(bh)], np.float32)
    return heat, regression, (row, col)


def decode(output, M):
    """Best box in frame pixels [x0, y0, x1, y1] and its score, from one output [5, h, w] and the letterbox map."""
    heat = output[0]
    row, col = np.unravel_index(np.argmax(heat), heat.shape)
    score = 1.0 / (1.0 + np.exp(-heat[row, col]))
    cx = STRIDE * (col + output[1, row, col]) + 1.5
    cy = STRIDE * (row + output[2, row, col]) + 1.5
    bw, bh = np.exp(output[3, row, col]), np.exp(output[4, row, col])
    inverse = cv2.invertAffineTransform(M)
    (fx0, fy0), (fx1, fy1) = (inverse @ np.array([[cx - bw / 2, cy - bh / 2, 1], [cx + bw / 2, cy + bh / 2, 1]]).T).T
    return np.array([fx0, fy0, fx1, fy1]), score


def iou(a, b):
    ix = max(0.0, min(a[2], b[2]) - max(a[0], b[0]))
    iy = max(0.0, min(a[3], b[3]) - max(a[1], b[1]))
    inter = ix * iy
    union = (a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter
    return inter / union if union > 0 else 0.0


def make_batch(views, indices, rng, input_size, augment_images):
    images, heats, regressions, cells = [], [], [], []
    for i in indices:
        if rng is not None:
            W, H = input_size
            M = letterbox_map(views.size, input_size, rng.uniform(0.75, 1.25),
                              (rng.uniform(-0.15, 0.15) * W, rng.uniform(-0.15, 0.15) * H))
        else:
            M = letterbox_map(views.size, input_size)
        image = letterbox(views.rgb[i], M, input_size)
        if augment_images:
            image = augment.augment(image, rng)
        heat, regression, cell = targets(views.boxes[i], M, input_size)
        images.append(image)
        heats.append(heat)
        regressions.append(regression)
        cells.append(cell)
    return training.to_input_tensor(images), torch.from_numpy(np.stack(heats)), regressions, cells


def detector_loss(output, heat, regressions, cells):
    """CenterNet: focal loss (alpha 2, beta 4) on the heatmap, normalised by the number of objects, plus L1 on the
    offset and log size at each object's centre cell."""
    p = torch.sigmoid(output[:, 0]).clamp(1e-4, 1 - 1e-4)
    positive = (heat > 0.999).float()
    pos_loss = -(torch.log(p) * (1 - p) ** 2 * positive).sum()
    neg_loss = -(torch.log(1 - p) * p ** 2 * (1 - heat) ** 4 * (1 - positive)).sum()
    objects = max(1.0, positive.sum().item())
    reg_loss = output.new_zeros(())
    n = 0
    for k, cell in enumerate(cells):
        if cell is None:
            continue
        target = torch.from_numpy(regressions[k]).to(output.device)
        reg_loss = reg_loss + (output[k, 1:, cell[0], cell[1]] - target).abs().sum()
        n += 1
    return (pos_loss + neg_loss) / objects + reg_loss / max(n, 1)


def evaluate(args, model, views, input_size):
    """Mean IoU of the detected box against the true one, and the share of frames with IoU >= 0.5."""
    ious = []
    for start in range(0, len(views), 32):
        idx = range(start, min(start + 32, len(views)))
        x, _, _, _ = make_batch(views, idx, None, input_size, False)
        out = model(x.to(args.device)).cpu().numpy()
        M = letterbox_map(views.size, input_size)
        for k, i in enumerate(idx):
            box, _ = decode(out[k], M)
            ious.append(iou(box, views.boxes[i]))
    ious = np.array(ious)
    return ious.mean(), (ious >= 0.5).mean()


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    args = parse_args(argv)
    input_size = (args.input_width, args.input_height)
    train = training_views(args.datasets, args.max_views, need_labels=False)
    val = BopViews(args.dataset, "test", args.val_views, need_labels=False)
    model = UNet(args.widths, 5)
    training.init_model(args, model, make_batch(train, range(min(len(train), 32)), None, input_size, False)[0])
    macs = count_macs(model, args.input_height, args.input_width)
    trainer = training.Trainer(args, model)
    if args.resume:
        trainer.resume()
    print(f"{args.name}: widths {args.widths}, {args.input_width}x{args.input_height} in, {macs / 1e6:.0f} MMAC, "
          f"{len(train)} training views, {args.iterations} iterations of {args.batch}", file=sys.stderr)

    def step(rng):
        x, heat, regressions, cells = training.on_device(
            args, make_batch(train, train.sample(rng, args.batch), rng, input_size, not args.no_augment))
        return detector_loss(model(x), heat, regressions, cells), ""

    def validate():
        miou, hit = evaluate(args, model, val, input_size)
        return f"box mIoU {miou:.3f}, IoU >= 0.5 on {100 * hit:.1f}%"

    code = trainer.run(step, validate)
    if code != training.EXIT_OK:
        return code
    with torch.no_grad():
        miou, hit = evaluate(args, model, val, input_size)
    print(f"validation on {len(val)} test views: box mIoU {miou:.3f}, IoU >= 0.5 on {100 * hit:.1f}%")
    training.export_model(
        args, model, args.input_height, args.input_width,
        [("input_width", args.input_width), ("input_height", args.input_height),
         ("output_size", 0), ("code_bits", 0)],
        [("mmac", macs / 1e6, "multiply-accumulates per frame, millions"),
         ("val_box_miou", miou, f"{len(val)} test-split views, against the projected model box"),
         ("val_box_iou50", hit, "share of those views with IoU >= 0.5")],
        len(train), trainer.seconds / 60)
    return training.EXIT_OK

