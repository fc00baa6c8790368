"""The RANSAC/PnP iteration sweep that experiments 2 (ransac) and 3 (init_guess) share."""

from .. import report as c
from ..runs import Trial
from . import alternating_goal_trials

ITERATIONS = (3, 5, 10, 15, 25, 50, 100, 150, 250)   # the thesis' Figure 8 points
TINY_ITERATIONS = (5, 25)


def iterations_for(size):
    return TINY_ITERATIONS if size == "tiny" else ITERATIONS


def trials(graph, size, n_trials, tags, sets=(), tiny=False):
    out = []
    for it in iterations_for(size):
        for seed, goal in alternating_goal_trials(n_trials):
            label = " ".join(f"{k}={v}" for k, v in tags.items()) + f" it={it} goal={goal} seed={seed}"
            out.append(Trial(label=label.strip(), graph=graph, seed=seed, goal=goal,
                             sets=[f"pnp.iterations={it}"] + list(sets),
                             extra_args=["--duration", "6"] if tiny else [],
                             tags={**tags, "iterations": it}))
    return out


def summarise(ts):
    """One sweep point over its trials."""
    # Estimator time: the RoI, CNN and PnP compute of all frames over the frames that reached PnP. Frames whose RoI
    # left the image (a lost track) cost the CNN almost nothing; a mean per call would count them as fast frames.
    total_ms = sum(t.compute_mean_ms(n) * t.compute_count(n) for t in ts for n in ("roi", "codes", "pnp")
                   if t.compute_count(n))
    pnp_frames = sum(t.compute_count("pnp") for t in ts)
    est_ms = total_ms / pnp_frames if pnp_frames else float("nan")
    frames = sum(t.compute_count("roi") for t in ts)
    estimates = sum(t.metric("accuracy.estimates", 0) for t in ts)
    successes = [t.metric("world.success") for t in ts]
    return {
        "estimate_add_mm": c.pooled_metric(ts, "accuracy.add_mm", "accuracy.estimates"),
        "prediction_add_mm": c.pooled_metric(ts, "pred_accuracy.add_mm", "pred_accuracy.estimates"),
        "estimate_auc_add_thesis": c.pooled_metric(ts, "accuracy.auc_add_thesis", "accuracy.estimates"),
        "prediction_translation_error_mm": 1000 * c.nan_mean([t.metric("prediction_error.translation_error_m")
                                                               for t in ts]),
        "estimator_ms": est_ms,
        "pnp_ms": c.pooled_compute_ms(ts, "pnp"),
        "estimates": estimates,
        "frames": frames,
        "success_rate": c.nan_mean(successes),
        "trials": len(ts),
        "seeds": c.seeds_text(ts),
    }


def row(it, s):
    return [str(it), c.fmt(s["estimate_add_mm"], 2), c.fmt(s["prediction_add_mm"], 2),
            c.fmt(s["prediction_translation_error_mm"], 2), c.fmt(s["estimator_ms"], 2), c.fmt(s["pnp_ms"], 3),
            f"{int(s['estimates'])} / {s['frames']}",
            "-" if s["success_rate"] != s["success_rate"] else f"{100 * s['success_rate']:.0f}%",
            s["seeds"]]


HEADER = ["PnP iterations", "estimate mean ADD (mm)", "prediction mean ADD (mm)",
          "prediction t+1 error (mm, planar)", "estimator time per frame (ms): RoI + CNN + PnP", "PnP time (ms)",
          "poses / frames", "pushes succeeded", "seeds (goal)"]
