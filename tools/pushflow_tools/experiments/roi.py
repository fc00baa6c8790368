"""Experiment 1 (thesis Table 3, Figure 7): where the RoI comes from, and what it costs.

Three RoI sources, each feeding the same zebrapose CNN and 25-iteration RANSAC/PnP (no initial guess):
  detector   the full-frame cnn_detector on every frame (graphs/experiment_roi_detector.pbtxt), standing in for the
             thesis' FCOS, which it assumed at 55 ms and never ran;
  optitrack  pose_to_bbox projecting the TRUE pose at the frame time (graphs/experiment_roi_mocap.pbtxt);
  ours       pose_to_bbox projecting the PNN prediction (graphs/experiment_roi.pbtxt).
The driving is the MoCap baseline in all three (true poses -> state estimator -> MPPI): the perception branch runs
open loop beside it, so every source sees the same pushes, frame for frame, and is scored against the truth.
"""

import math
import os

from .. import report as c
from ..runs import Trial
from . import alternating_goal_trials

SOURCES = (
    ("detector", "graphs/experiment_roi_detector.pbtxt", "full-frame cnn_detector (thesis: FCOS, 55 ms assumed)"),
    ("optitrack", "graphs/experiment_roi_mocap.pbtxt", "projected from the true pose (thesis: OptiTrack)"),
    ("ours", "graphs/experiment_roi.pbtxt", "projected from the PNN prediction (thesis: ours)"),
)
SIZES = {"tiny": 1, "default": 6, "full": 35}  # trials per source, goals alternating
THESIS = (  # Table 3 of the thesis (real robot, notebook GPU): source, mIoU, ADD mm, AUC of ADD 0.1d, time, detector
    ("thesis: ground-truth box + 55 ms (FCOS assumed)", "1.000", "22.34", "0.805", "159", "55.0"),
    ("thesis: OptiTrack", "0.920", "22.15", "0.806", "106", "0.6"),
    ("thesis: ours (PNN)", "0.825", "21.87", "0.809", "111", "1.2"),
)
OVERLAY_EVERY = 15   # one overlay a second at 15 Hz
OVERLAY_FRAMES = 6


def describe(size):
    n = SIZES[size]
    return f"{n} trial(s) per RoI source x 3 sources = {3 * n} runs"


def trials_for(size, out_dir, tiny):
    trials = []
    for source, graph, _ in SOURCES:
        for i, (seed, goal) in enumerate(alternating_goal_trials(SIZES[size])):
            sets = []
            if i == 0:  # Figure 7: overlays of the first trial of every source, the same frames for each
                sets = [f"overlay.out_dir={os.path.join(out_dir, 'overlays', source)}",
                        f"overlay.save_every_n={OVERLAY_EVERY}", f"overlay.max_frames={OVERLAY_FRAMES}"]
            trials.append(Trial(label=f"{source} goal={goal} seed={seed}", graph=graph, seed=seed, goal=goal,
                                sets=sets, extra_args=["--duration", "6"] if tiny else [],
                                tags={"source": source}))
    return trials


def run(runner, size, tiny=False):
    trials = runner.run(trials_for(size, runner.out_dir, tiny))
    rows, summary = [], {}
    for source, graph, what in SOURCES:
        ts = [t for t in trials if t.tags["source"] == source]
        s = {
            "graph": graph,
            "roi_miou": c.pooled_metric(ts, "accuracy.roi_miou", "accuracy.estimates"),
            "add_mm": c.pooled_metric(ts, "accuracy.add_mm", "accuracy.estimates"),
            "auc_add_thesis": c.pooled_metric(ts, "accuracy.auc_add_thesis", "accuracy.estimates"),
            "bop_add_recall": c.pooled_metric(ts, "accuracy.bop_add_recall", "accuracy.estimates"),
            "estimates": sum(t.metric("accuracy.estimates", 0) for t in ts),
            "frames": sum(t.compute_count("roi") for t in ts),
            "roi_ms": c.pooled_compute_ms(ts, "roi"),
            "codes_ms": c.pooled_compute_ms(ts, "codes"),
            "pnp_ms": c.pooled_compute_ms(ts, "pnp"),
            "seeds": c.seeds_text(ts),
        }
        s["pose_ms"] = s["roi_ms"] + s["codes_ms"] + s["pnp_ms"]
        summary[source] = s
        rows.append([f"{source}: {what}", c.fmt(s["roi_miou"], 3), c.fmt(s["add_mm"], 2),
                     c.fmt(s["auc_add_thesis"], 3), c.fmt(s["bop_add_recall"], 3), c.fmt(s["pose_ms"], 2),
                     c.fmt(s["roi_ms"], 2), f"{int(s['estimates'])} / {s['frames']}", s["seeds"]])
    for th in THESIS:
        rows.append([th[0], th[1], th[2], th[3], "-", th[4], th[5], "35 real trials", "-"])
    # The driving is the same for every source: the pushes must end the same way, trial by trial.
    finals = {}
    for t in trials:
        finals.setdefault((t.seed, t.goal), set()).add(round(t.metric("world.final_goal_distance_m", -1), 6))
    identical = all(len(v) == 1 for v in finals.values())

    figures = [figure7(runner.out_dir), summary_figure(runner.out_dir, summary)]
    header = ["RoI source", "mIoU", "mean ADD (mm)", "AUC of ADD, thesis (0.02-0.10 d)", "BOP: recall at 0.1 d",
              "total pose time (ms)", "detector / RoI time (ms)", "poses / frames",
              "seeds (goal)"]
    notes = [
        f"Size: {describe(size)}. SIM clock, no compute charged (times are the nodes' measured CPU time per frame, "
        "pooled over all frames; they do not delay anything). All three sources: the zebrapose CNN "
        "(zebrapose_small), 25 RANSAC/PnP iterations, no initial guess.",
        "Driving: the MoCap baseline for every source (true poses -> state estimator -> MPPI), the perception "
        "branch open loop beside it and scored against the truth; so every source saw the same pushes and frames"
        + (" (checked: every trial ended at the same distance from the goal for all three sources)." if identical
           else " (WARNING: the trials did not end identically across sources)."),
        "'ours' is the MoCap loop's PNN prediction (the thesis' 'ours' ran in the vision loop; the closed-loop "
        "figure is the pushing experiment's). The 'optitrack' RoI is projected from the true pose, which is also "
        "what mIoU is scored against, so its mIoU is 1 by construction. Total pose time = RoI + CNN + PnP mean "
        "compute per frame on this CPU (one thread per network); the thesis' times are a GPU notebook's.",
    ]
    md = c.write_outputs(runner, "Experiment 1: RoI sources (thesis Table 3)", notes,
                         c.markdown_table(header, rows),
                         c.clean_nan({**c.header(size, runner), "driving_identical_across_sources": identical,
                                      "summary": summary, "figures": [f for f in figures if f],
                                      "trials": [t.as_json() for t in trials]}))
    return md


def figure7(out_dir):
    """Sample frames per source, side by side: the RoI (yellow), the estimated box (green), the true box (red).
    The k-th overlay of each source is its k-th posed frame: a source that poses later (the prediction's RoI waits
    for the first prediction) is a few frames behind, as each caption's time shows."""
    plt = c.matplotlib_pyplot()
    import matplotlib.image as mpimg
    frames = {}
    for source, _, _ in SOURCES:
        d = os.path.join(out_dir, "overlays", source)
        frames[source] = sorted(f for f in os.listdir(d) if f.endswith(".png")) if os.path.isdir(d) else []
    common = sorted(set.intersection(*(set(v) for v in frames.values()))) if frames else []
    # Skip the first overlay (the running start, before the first prediction), keep up to three.
    picks = common[1:4] if len(common) > 1 else common[:3]
    if not picks:
        return None
    fig, axes = plt.subplots(len(SOURCES), len(picks), figsize=(4.2 * len(picks), 2.6 * len(SOURCES)),
                             squeeze=False)
    for r, (source, _, what) in enumerate(SOURCES):
        for k, name in enumerate(picks):
            ax = axes[r][k]
            ax.imshow(mpimg.imread(os.path.join(out_dir, "overlays", source, name)))
            ax.set_xticks([]), ax.set_yticks([])
            if k == 0:
                ax.set_ylabel(source, fontsize=11)
            if r == 0:
                ax.set_title(name.replace(".png", ""), fontsize=9)
    fig.suptitle("RoI sources, first trial, one overlay a second of the frames each source posed (the caption gives "
                 "the frame's time):\nRoI yellow, estimated box green, true box red, RoI crop top right", fontsize=10)
    fig.tight_layout()
    path = os.path.join(out_dir, "figure7_overlays.png")
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return os.path.basename(path)


def summary_figure(out_dir, summary):
    plt = c.matplotlib_pyplot()
    names = [s for s, _, _ in SOURCES]
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.2))
    for ax, key, label in ((axes[0], "roi_miou", "RoI mIoU"), (axes[1], "add_mm", "mean ADD (mm)"),
                           (axes[2], None, "time per frame (ms)")):
        if key:
            vals = [summary[n][key] for n in names]
            ax.bar(names, [0 if math.isnan(v) else v for v in vals], color=["#888", "#4a7", "#c54"])
        else:
            bottom = [0.0] * len(names)
            for part, colour, name in (("roi_ms", "#e9b", "RoI (detector / projection)"), ("codes_ms", "#69c", "CNN"),
                                       ("pnp_ms", "#fc6", "RANSAC/PnP")):
                vals = [0 if math.isnan(summary[n][part]) else summary[n][part] for n in names]
                ax.bar(names, vals, bottom=bottom, color=colour, label=name)
                bottom = [b + v for b, v in zip(bottom, vals)]
            ax.legend(fontsize=8)
        ax.set_title(label, fontsize=10)
    fig.tight_layout()
    path = os.path.join(out_dir, "roi_summary.png")
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return os.path.basename(path)
