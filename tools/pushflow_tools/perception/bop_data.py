"""A BOP dataset (as bop_writer writes it) with its code label images (pushflow-code-labels), held in memory.

Per view: the RGB image, the label image (class id high byte, low byte, visible-object mask), the ground-truth pose
T_C_O and the 2D box of the model's bounding-box corners projected with it: the same box pose_to_bbox projects.
"""
import json
import os
import sys

import cv2
import numpy as np


def _load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        raise SystemExit(f"cannot read '{path}': {e}")


def model_corners_mm(models_info, obj_id=1):
    info = models_info[str(obj_id)]
    lo = np.array([info["min_x"], info["min_y"], info["min_z"]])
    size = np.array([info["size_x"], info["size_y"], info["size_z"]])
    # Corner k takes the max in axis a where bit a of k is set (surface_codes' order).
    return np.array([lo + size * np.array([(k >> a) & 1 for a in range(3)]) for k in range(8)])


def projected_box(K, R, t_mm, corners_mm):
    """[x_min, y_min, x_max, y_max] of the corners in the image (pixel-centre convention)."""
    p = (R @ corners_mm.T).T + t_mm
    uv = (K @ (p / p[:, 2:3]).T).T[:, :2]
    return np.array([uv[:, 0].min(), uv[:, 1].min(), uv[:, 0].max(), uv[:, 1].max()])


class BopViews:
    """All views of one split; `max_views` > 0 keeps that many, spread evenly over the split."""

    def __init__(self, dataset_dir, split, max_views=0, need_labels=True, quiet=False):
        self.dataset_dir = dataset_dir
        cam = _load_json(os.path.join(dataset_dir, "camera.json"))
        self.K = np.array([[cam["fx"], 0, cam["cx"]], [0, cam["fy"], cam["cy"]], [0, 0, 1]], dtype=np.float64)
        self.size = (int(cam["width"]), int(cam["height"]))
        self.models_info = _load_json(os.path.join(dataset_dir, "models", "models_info.json"))
        self.corners_mm = model_corners_mm(self.models_info)
        split_dir = os.path.join(dataset_dir, split)
        if not os.path.isdir(split_dir):
            raise SystemExit(f"no split folder '{split_dir}'")
        entries = []
        for scene in sorted(os.listdir(split_dir)):
            scene_dir = os.path.join(split_dir, scene)
            if not os.path.isdir(scene_dir):
                continue
            gt = _load_json(os.path.join(scene_dir, "scene_gt.json"))
            for im_id in sorted(gt, key=int):
                g = gt[im_id][0]
                R = np.array(g["cam_R_m2c"], dtype=np.float64).reshape(3, 3)
                t = np.array(g["cam_t_m2c"], dtype=np.float64)
                entries.append((int(scene), int(im_id), scene_dir, R, t))
        if max_views and len(entries) > max_views:
            keep = np.linspace(0, len(entries) - 1, max_views).round().astype(int)
            entries = [entries[i] for i in keep]
        if not entries:
            raise SystemExit(f"'{split_dir}' holds no annotated views")
        self.scene_ids, self.im_ids, self.rgb, self.labels, self.boxes, self.poses = [], [], [], [], [], []
        for n, (scene_id, im_id, scene_dir, R, t) in enumerate(entries):
            name = f"{im_id:06d}"
            rgb = cv2.imread(os.path.join(scene_dir, "rgb", name + ".png"), cv2.IMREAD_COLOR)
            if rgb is None:
                raise SystemExit(f"cannot read '{os.path.join(scene_dir, 'rgb', name + '.png')}'")
            self.rgb.append(cv2.cvtColor(rgb, cv2.COLOR_BGR2RGB))
            if need_labels:
                path = os.path.join(scene_dir, "code", name + "_000000.png")
                label = cv2.imread(path, cv2.IMREAD_COLOR)
                if label is None:
                    raise SystemExit(f"cannot read '{path}': run pushflow-code-labels --dataset {dataset_dir}")
                self.labels.append(label[:, :, ::-1].copy())  # R = class high byte, G = low byte, B = mask
            self.scene_ids.append(scene_id)
            self.im_ids.append(im_id)
            self.poses.append((R, t))
            self.boxes.append(projected_box(self.K, R, t, self.corners_mm))
            if not quiet and (n % 200 == 0 or n == len(entries) - 1):
                print(f"\rloading {split}: {n + 1}/{len(entries)} views", end="", file=sys.stderr, flush=True)
        if not quiet:
            print(file=sys.stderr)

    def __len__(self):
        return len(self.rgb)

    def sample(self, rng, n):
        """n view indices, uniformly."""
        return rng.integers(0, len(self), n)


class MixedViews:
    """The views of several datasets as one; `sample` draws a dataset by its weight, then a view of it uniformly.
    The datasets must share the image size (the networks' input is made from it)."""

    def __init__(self, parts):
        """parts: [(BopViews, weight)]."""
        sizes = {views.size for views, _ in parts}
        if len(sizes) > 1:
            raise SystemExit("datasets of different image sizes cannot be mixed: " +
                             ", ".join(f"'{v.dataset_dir}' {v.size[0]}x{v.size[1]}" for v, _ in parts))
        self.size = parts[0][0].size
        self.rgb, self.labels, self.boxes, self.poses, p = [], [], [], [], []
        for views, weight in parts:
            self.rgb += views.rgb
            self.labels += views.labels
            self.boxes += views.boxes
            self.poses += views.poses
            p += [weight / len(views)] * len(views)
        self.p = np.array(p) / sum(p)

    def __len__(self):
        return len(self.rgb)

    def sample(self, rng, n):
        return rng.choice(len(self), size=n, p=self.p)


def training_views(datasets, max_views=0, need_labels=True):
    """The train splits of [(folder, weight)]: one dataset's BopViews, or a MixedViews of several (max_views each)."""
    parts = [(BopViews(folder, "train", max_views, need_labels), weight) for folder, weight in datasets]
    return parts[0][0] if len(parts) == 1 else MixedViews(parts)
