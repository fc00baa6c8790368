"""Experiment 2 (thesis Figure 8): RANSAC/PnP iterations against the estimate's and the prediction's accuracy.

The vision loop (graphs/experiment_ransac.pbtxt: push_vision with the estimator's compute charged to the SIM clock)
at each iteration count: a slower estimator delays its poses and so the state and the next prediction, as on a
robot. PnP gets no initial guess (the thesis' real-world setting, section 4.1) and runs every iteration it is given.
"""

import math
import os

from .. import report as c
from . import sweep

GRAPH = "graphs/experiment_ransac.pbtxt"
SIZES = {"tiny": 1, "default": 4, "full": 35}


def describe(size):
    n, k = SIZES[size], len(sweep.iterations_for(size))
    return f"{k} iteration counts x {n} trial(s) = {k * n} runs"


def run(runner, size, tiny=False):
    trials = runner.run(sweep.trials(GRAPH, size, SIZES[size], {}, sets=["pnp.use_initial_guess=false"],
                                     tiny=tiny))
    points = {}
    for it in sweep.iterations_for(size):
        points[it] = sweep.summarise([t for t in trials if t.tags["iterations"] == it])
    rows = [sweep.row(it, s) for it, s in points.items()]
    fig = figure8(runner.out_dir, points)
    notes = [
        f"Size: {describe(size)}; every row ran the same seeds. SIM clock with the estimator's compute charged "
        "(charge MEASURED on roi, codes and pnp): each pose leaves when its measured compute is done, so estimator "
        "latency delays the state and the next prediction as on a robot. Charged runs are not bit-reproducible "
        "(measured times vary).",
        "Vision loop of push_vision (running start: MoCap for the first second), zebrapose_small CNN, PnP without "
        "an initial guess, confidence 1 (every iteration runs). Estimate ADD: pnp's poses against the truth at "
        "the frame; prediction ADD: the PNN prediction that made the frame's RoI (pose_to_bbox's predicted T_C_O), "
        "against the truth at the frame; prediction t+1 error: the predictor's pose against the truth at the time "
        "it is valid for (planar). Estimator time: the RoI, CNN and PnP compute of a run over the frames that "
        "reached PnP, on this CPU (a lost track's RoIs outside the image cost almost nothing and are not counted "
        "as fast frames). The prediction at the frame is the latest one valid at or before the frame (sample and "
        "hold, as push_vision wires the RoI): up to one 10 Hz control step old, which dominates its ADD.",
        "Thesis (Figure 8, real robot, GPU CNN): estimate ADD falls with iterations up to 25 and is flat past 100; "
        "150 iterations took 34 ms of RANSAC/PnP; the prediction is worst below 25 iterations and degrades again "
        "as the estimator slows.",
    ]
    title = "Experiment 2: RANSAC/PnP iterations (thesis Figure 8); SIM clock, estimator compute charged (MEASURED)"
    return c.write_outputs(runner, title, notes,
                           c.markdown_table(sweep.HEADER, rows),
                           c.clean_nan({**c.header(size, runner, {"graph": GRAPH}),
                                        "points": {str(k): v for k, v in points.items()},
                                        "figures": [fig], "trials": [t.as_json() for t in trials]}))


def figure8(out_dir, points):
    plt = c.matplotlib_pyplot()
    its = list(points)
    x = [points[i]["estimator_ms"] for i in its]
    est = [points[i]["estimate_add_mm"] for i in its]
    pred = [points[i]["prediction_add_mm"] for i in its]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    ax = axes[0]
    ax.plot(x, est, "o-", color="#2a6", label="pose estimate")
    ax.plot(x, pred, "s--", color="#c52", label="PNN prediction that made the frame's RoI, at the frame")
    for xi, yi, it in zip(x, est, its):
        if not (math.isnan(xi) or math.isnan(yi)):
            ax.annotate(str(it), (xi, yi), textcoords="offset points", xytext=(3, 5), fontsize=8)
    ax.set_xlabel("estimator time per frame (ms): RoI + CNN + RANSAC/PnP, this CPU")
    ax.set_ylabel("mean ADD (mm), log scale")
    ax.set_yscale("log")
    ax.set_title("Figure 8: accuracy against estimator time", fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    ax = axes[1]
    ax.semilogx(its, est, "o-", color="#2a6", label="pose estimate")
    ax.semilogx(its, pred, "s--", color="#c52", label="PNN prediction")
    ax.semilogx(its, [points[i]["prediction_translation_error_mm"] for i in its], "d:", color="#96c",
                label="PNN prediction t+1, planar translation error at its valid time")
    ax.minorticks_off()
    ax.set_xticks(its)
    ax.set_xticklabels([str(i) for i in its], fontsize=8)
    ax.set_xlabel("RANSAC/PnP iterations")
    ax.set_ylabel("mean ADD (mm), log scale")
    ax.set_yscale("log")
    ax.set_title("the same against the iteration count", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    path = os.path.join(out_dir, "figure8_ransac.png")
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return os.path.basename(path)
