"""RoI crops and their code-map targets, with the geometry of pose_to_bbox and roi/roi_geometry.h:

    image pixel = (x0, y0) + roi pixel * scale,  (x0, y0) the image position of the centre of RoI pixel (0, 0)

Output cell (col, row) of an M x M map over an S x S RoI (stride s = S / M) lies at RoI pixel s * col + (s - 1) / 2.
"""
import cv2
import numpy as np


def square_roi(box, pad_ratio, size, scale_jitter=0.0, shift_jitter=0.0, rng=None):
    """(x0, y0, scale) of the square RoI around a 2D box: side = larger side * pad_ratio, same centre. With jitter
    the box's size is scaled by U(1 - scale_jitter, 1 + scale_jitter) and its centre shifted by
    U(-shift_jitter, shift_jitter) times the box's size in each axis (ZebraPose's dynamic zoom-in)."""
    x_min, y_min, x_max, y_max = box
    cx, cy = 0.5 * (x_min + x_max), 0.5 * (y_min + y_max)
    side = max(x_max - x_min, y_max - y_min)
    if rng is not None:
        cx += rng.uniform(-shift_jitter, shift_jitter) * (x_max - x_min)
        cy += rng.uniform(-shift_jitter, shift_jitter) * (y_max - y_min)
        side *= rng.uniform(1.0 - scale_jitter, 1.0 + scale_jitter)
    side *= pad_ratio
    scale = side / size
    # The square's left edge is cx - side / 2, and pixel centres lie half a RoI pixel inside it.
    return cx - 0.5 * side + 0.5 * scale, cy - 0.5 * side + 0.5 * scale, scale


def crop(image, x0, y0, scale, size, interpolation=cv2.INTER_LINEAR):
    """The RoI image: bilinear samples at the RoI pixel centres, 0 outside the frame (pose_to_bbox's pad_value)."""
    M = np.array([[scale, 0, x0], [0, scale, y0]], dtype=np.float64)
    return cv2.warpAffine(image, M, (size, size), flags=interpolation | cv2.WARP_INVERSE_MAP,
                          borderMode=cv2.BORDER_CONSTANT, borderValue=0)


def code_targets(label, x0, y0, scale, size, map_size, code_bits):
    """(mask [M, M] float32, bits [code_bits, M, M] float32) at the output cells: the label pixel nearest to each
    cell centre. Cells outside the frame are background."""
    stride = size / map_size
    centres = stride * np.arange(map_size) + 0.5 * (stride - 1)
    cols = np.rint(x0 + scale * centres).astype(np.int64)
    rows = np.rint(y0 + scale * centres).astype(np.int64)
    h, w = label.shape[:2]
    col_ok = (cols >= 0) & (cols < w)
    row_ok = (rows >= 0) & (rows < h)
    sampled = label[np.clip(rows, 0, h - 1)[:, None], np.clip(cols, 0, w - 1)[None, :]]
    inside = row_ok[:, None] & col_ok[None, :]
    mask = (sampled[:, :, 2] > 0) & inside
    classes = sampled[:, :, 0].astype(np.int64) * 256 + sampled[:, :, 1]
    shifts = 15 - np.arange(code_bits)
    bits = ((classes[None, :, :] >> shifts[:, None, None]) & 1).astype(np.float32)
    bits *= mask[None]
    return mask.astype(np.float32), bits
