#!/usr/bin/python3
"""Scores pushflow-calibrate's result on the bag of tests/record_calibration.pbtxt against the truth that graph
built in: the mount (0.2, 0, 0.75) m pitched 30 degrees down, times its camera_mount_error (2 cm, 2 degrees), and
the marker offset T_M_O = T_O_M^-1 (3 cm, 5 degrees). Prints the errors; exit 1 when one is over its bound.

    check_calibration.py RESULT.json [--max-mount-mm 3 --max-mount-deg 0.3 --max-marker-mm 3 --max-marker-deg 0.3]
"""

import argparse
import json
import math
import sys

import numpy as np


def pose(x, y, z, qw, qx, qy, qz):
    w, i, j, k = np.array([qw, qx, qy, qz]) / math.sqrt(qw * qw + qx * qx + qy * qy + qz * qz)
    T = np.eye(4)
    T[:3, :3] = [[1 - 2 * (j * j + k * k), 2 * (i * j - k * w), 2 * (i * k + j * w)],
                 [2 * (i * j + k * w), 1 - 2 * (i * i + k * k), 2 * (j * k - i * w)],
                 [2 * (i * k - j * w), 2 * (j * k + i * w), 1 - 2 * (i * i + j * j)]]
    T[:3, 3] = [x, y, z]
    return T


def nominal_mount():
    s, c = math.sin(math.pi / 6), math.cos(math.pi / 6)
    x, z = np.array([0, -1, 0.0]), np.array([c, 0, -s])
    T = np.eye(4)
    T[:3, :3] = np.column_stack([x, np.cross(z, x), z])
    T[:3, 3] = [0.2, 0, 0.75]
    return T


# As in record_calibration.pbtxt.
MOUNT_ERROR = pose(0.01, -0.012, 0.0125, 0.9998477, 0.01007615, 0.01007615, 0.01007615)
T_O_M = pose(0.02, 0.02, -0.01, 0.99904822, 0.0087462, -0.0131193, 0.0406696)


def errors(truth, estimate):
    d = np.linalg.inv(truth) @ estimate
    angle = math.degrees(math.acos(max(-1.0, min(1.0, (np.trace(d[:3, :3]) - 1) / 2))))
    return 1e3 * np.linalg.norm(estimate[:3, 3] - truth[:3, 3]), angle


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("result")
    p.add_argument("--max-mount-mm", type=float, default=3)
    p.add_argument("--max-mount-deg", type=float, default=0.3)
    p.add_argument("--max-marker-mm", type=float, default=3)
    p.add_argument("--max-marker-deg", type=float, default=0.3)
    a = p.parse_args()
    with open(a.result) as f:
        r = json.load(f)
    ok = True
    for name, truth, bound_mm, bound_deg in (("T_R_C", nominal_mount() @ MOUNT_ERROR, a.max_mount_mm, a.max_mount_deg),
                                             ("T_M_O", np.linalg.inv(T_O_M), a.max_marker_mm, a.max_marker_deg)):
        mm, deg = errors(truth, pose(*r[name]))
        start = r.get(name + "_start")
        before = " (start %.1f mm, %.2f deg)" % errors(truth, pose(*start)) if start else ""
        print("%s: %.1f mm, %.2f deg from the truth%s; bounds %.1f mm, %.2f deg" % (name, mm, deg, before, bound_mm,
                                                                                   bound_deg))
        ok = ok and mm <= bound_mm and deg <= bound_deg
    res = r["residuals"]
    print("per-frame residual, median: %.1f mm, %.2f deg before; %.1f mm, %.2f deg after (%d frames)" % (
        res["before"]["translation_mm"]["median"], res["before"]["rotation_deg"]["median"],
        res["after"]["translation_mm"]["median"], res["after"]["rotation_deg"]["median"], res["frames"]))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
