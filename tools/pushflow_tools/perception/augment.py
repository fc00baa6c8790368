"""The thesis' image augmentations (its Table 7, after ZebraPose), on uint8 RGB RoI crops with OpenCV and numpy:
salt and pepper, motion blur, coarse dropout, Gaussian blur, add and multiply per channel, invert, linear contrast.
The whole chain runs on `chain_probability` of the crops; each step then has its own probability."""
import cv2
import numpy as np


def salt_and_pepper(img, rng, amount=(0.0, 0.03)):
    p = rng.uniform(*amount)
    noise = rng.random(img.shape[:2])
    out = img.copy()
    out[noise < p / 2] = 0
    out[noise > 1 - p / 2] = 255
    return out


def motion_blur(img, rng, max_kernel=7):
    k = int(rng.integers(3, max_kernel + 1))
    kernel = np.zeros((k, k), np.float32)
    kernel[k // 2, :] = 1.0 / k
    rotation = cv2.getRotationMatrix2D(((k - 1) / 2, (k - 1) / 2), rng.uniform(0, 180), 1.0)
    kernel = cv2.warpAffine(kernel, rotation, (k, k))
    kernel /= max(kernel.sum(), 1e-6)
    return cv2.filter2D(img, -1, kernel)


def coarse_dropout(img, rng, fraction=(0.0, 0.2), cell_fraction=0.05):
    """Drops `fraction` of the cells of a coarse grid (cell side `cell_fraction` of the image) to black."""
    h, w = img.shape[:2]
    gh, gw = max(1, int(round(1 / cell_fraction))), max(1, int(round(1 / cell_fraction)))
    keep = (rng.random((gh, gw)) >= rng.uniform(*fraction)).astype(np.uint8)
    keep = cv2.resize(keep, (w, h), interpolation=cv2.INTER_NEAREST)
    return img * keep[:, :, None]


def gaussian_blur(img, rng, max_sigma=1.2):
    sigma = rng.uniform(0.0, max_sigma)
    return img if sigma < 0.1 else cv2.GaussianBlur(img, (0, 0), sigma)


def add(img, rng, limit=25, per_channel_probability=0.3):
    shape = (1, 1, 3) if rng.random() < per_channel_probability else (1, 1, 1)
    return np.clip(img.astype(np.int16) + rng.integers(-limit, limit + 1, shape), 0, 255).astype(np.uint8)


def multiply(img, rng, low=0.6, high=1.4, per_channel_probability=0.5):
    shape = (1, 1, 3) if rng.random() < per_channel_probability else (1, 1, 1)
    return np.clip(img.astype(np.float32) * rng.uniform(low, high, shape), 0, 255).astype(np.uint8)


def invert(img, rng, per_channel_probability=0.5):
    if rng.random() < per_channel_probability:
        channels = rng.random(3) < 0.5
        out = img.copy()
        out[:, :, channels] = 255 - out[:, :, channels]
        return out
    return 255 - img


def linear_contrast(img, rng, low=0.5, high=2.2, per_channel_probability=0.3):
    shape = (1, 1, 3) if rng.random() < per_channel_probability else (1, 1, 1)
    alpha = rng.uniform(low, high, shape)
    return np.clip(128 + alpha * (img.astype(np.float32) - 128), 0, 255).astype(np.uint8)


# (step, probability of the step within the chain)
CHAIN = [
    (salt_and_pepper, 0.3),
    (motion_blur, 0.3),
    (coarse_dropout, 0.5),
    (gaussian_blur, 0.5),
    (add, 0.5),
    (invert, 0.05),
    (multiply, 0.5),
    (linear_contrast, 0.5),
]


def augment(img, rng, chain_probability=0.8):
    if rng.random() >= chain_probability:
        return img
    for step, probability in CHAIN:
        if rng.random() < probability:
            img = step(img, rng)
    return img
