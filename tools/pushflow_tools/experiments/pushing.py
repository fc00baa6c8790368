"""Experiment 4 (thesis Table 4, Figure 5): pushing with MoCap feedback against vision feedback.

Randomised trials per thesis goal on seeds no tuning saw (10000.., the README's tuning seeds are 1..35), the same
seeds for both loops: graphs/experiment_pushing_mocap.pbtxt and graphs/experiment_pushing_vision.pbtxt, which are
push_mocap / push_vision plus trajectory_plot writing each trial's paths as CSV.
"""

import csv
import math
import os

from .. import report as c
from ..runs import END_ORDER, Trial
from . import GOALS, REPORT_SEED

CONFIGS = (
    ("mocap", "graphs/experiment_pushing_mocap.pbtxt", "MoCap feedback (push_mocap)"),
    ("vision", "graphs/experiment_pushing_vision.pbtxt", "vision feedback (push_vision)"),
)
SIZES = {"tiny": 1, "default": 10, "full": 35}   # trials per goal and loop
GOAL_COLOURS = {"5,0": "#d62728", "4,2": "#2ca02c"}   # thesis Figure 5: red straight, green left


def describe(size):
    n = SIZES[size]
    return f"{n} trial(s) per goal x 2 goals x 2 loops = {4 * n} runs"


def trial_dir(out_dir, config, goal, seed):
    return os.path.join(out_dir, "trials", f"{config}_{goal.replace(',', '_')}_{seed}")


def replay_command(t):
    config = t.tags["config"]
    return t.replay_command([f"plot.goal={t.goal}",
                             f"plot.out_dir=experiments_output/pushing/replay_{config}_{t.goal.replace(',', '_')}"
                             f"_{t.seed}"], own_sets=False)


def run(runner, size, tiny=False):
    specs = []
    for config, graph, _ in CONFIGS:
        for goal in GOALS:
            for i in range(SIZES[size]):
                seed = REPORT_SEED + i
                specs.append(Trial(label=f"{config} goal={goal} seed={seed}", graph=graph, seed=seed, goal=goal,
                                   sets=[f"plot.goal={goal}",
                                         f"plot.out_dir={trial_dir(runner.out_dir, config, goal, seed)}"],
                                   tags={"config": config}))
    trials = runner.run(specs)

    rows, summary, failed = [], {}, []
    for config, graph, what in CONFIGS:
        for goal in list(GOALS) + ["both"]:
            ts = [t for t in trials if t.tags["config"] == config and (goal == "both" or t.goal == goal)]
            s = summarise(ts)
            s["graph"] = graph
            summary[f"{config}/{goal}"] = s
            ends = ", ".join(f"{k} {v}" for k, v in s["ends"].items() if v)
            rows.append([what, f"({goal})" if goal != "both" else "both",
                         f"{s['successes']}/{s['n']} ({100 * s['success_rate']:.1f}%)",
                         f"{c.fmt(s['accuracy_mean_m'], 3)} +- {c.fmt(s['accuracy_std_m'], 3)}",
                         f"{c.fmt(s['time_mean_s'], 1)} +- {c.fmt(s['time_std_s'], 1)}",
                         c.fmt(s["pred_translation_mm"], 1), c.fmt(s["pred_rotation_deg"], 2), ends, s["seeds"]])
        failed += [t for t in trials if t.tags["config"] == config and t.end != "success"]
    rows += [
        ["thesis: MoCap (OT), real robot", "both", "31.4%", "0.363", "comparable", "~8 (41 / 5.11)", "-", "-",
         "35 real trials"],
        ["thesis: vision (PE), real robot", "both", "28.6%", "0.510", "comparable", "41", "+239% over OT", "-",
         "35 real trials"],
    ]
    header = ["loop", "goal", "success", "accuracy (m): final distance, mean +- std", "time (s), mean +- std",
              "prediction translational error (mm)", "prediction rotational error (deg)", "end of trial",
              "seeds"]
    fig = figure5(runner.out_dir, trials)
    failed_md = failed_table(failed)
    n = SIZES[size]
    notes = [
        f"Size: {describe(size)}; seeds {REPORT_SEED}-{REPORT_SEED + n - 1} at both goals for both loops "
        "(no tuning saw them: the controller was tuned on seeds 1..35). SIM clock, no compute charged: the vision "
        "loop's latency costs no simulated time here.",
        "Success: the box ends within 1.0 m of the goal, contact kept, within 30 s (thesis section 4.3); accuracy: "
        "the final box-to-goal distance over all trials; time: from the start to the controller's final command. "
        "Prediction errors: the predictor's t+1 pose against the truth at the time it is valid for (planar x, y, "
        "yaw), the mean of the trials' means. End of trial: success, stopped short (the controller ended the push "
        "outside the success radius), contact lost, timeout, unfinished (the run ended first).",
        f"With {n} trials per goal a success rate is known to about +-{binomial_halfwidth(n):.0f} percentage "
        "points (95%, near 90%): rates a few points apart are not told apart. The thesis' real-robot rates (about "
        "30%) are far below these simulated ones: its robot, box and floor were real, its pose estimates 4x worse "
        "(ADD 21.9 mm), and its time column is not in the text (it says 'comparable').",
    ]
    md = c.write_outputs(runner, "Experiment 4: pushing, MoCap against vision feedback (thesis Table 4)",
                         notes, c.markdown_table(header, rows) + "\n\n" + failed_md,
                         c.clean_nan({**c.header(size, runner), "summary": summary, "figures": [fig],
                                      "failed": [{"config": t.tags["config"], "goal": t.goal, "seed": t.seed,
                                                  "end": t.end, "end_reason": t.end_reason,
                                                  "replay": replay_command(t)} for t in failed],
                                      "trials": [t.as_json() for t in trials]}))
    return md


def summarise(ts):
    ends = {k: 0 for k in END_ORDER}
    for t in ts:
        ends[t.end] += 1
    dist = [t.metric("world.final_goal_distance_m") for t in ts]
    dur = [t.metric("world.episode_duration_s") for t in ts]
    return {
        "n": len(ts), "successes": ends["success"], "success_rate": ends["success"] / len(ts) if ts else float("nan"),
        "accuracy_mean_m": c.nan_mean(dist), "accuracy_std_m": c.nan_std(dist),
        "time_mean_s": c.nan_mean(dur), "time_std_s": c.nan_std(dur),
        "pred_translation_mm": 1000 * c.nan_mean([t.metric("prediction_error.translation_error_m") for t in ts]),
        "pred_rotation_deg": c.nan_mean([t.metric("prediction_error.rotation_error_deg") for t in ts]),
        "ends": ends, "seeds": c.seeds_text(ts),
    }


def binomial_halfwidth(n, p=0.9):
    return 100 * 1.96 * math.sqrt(p * (1 - p) / n) if n else float("nan")


def failed_table(failed):
    if not failed:
        return "No trial failed."
    rows = [[t.tags["config"], f"({t.goal})", str(t.seed), t.end,
             c.fmt(t.metric("world.final_goal_distance_m"), 2), f"`{replay_command(t)}`"] for t in failed]
    return ("Failed trials (replay one with its top-down plot, `trajectory.png` in the out_dir it names):\n\n" +
            c.markdown_table(["loop", "goal", "seed", "end", "final distance (m)", "replay"], rows))


def read_path(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return ([float(r["robot_x_m"]) for r in rows], [float(r["robot_y_m"]) for r in rows],
            [float(r["box_x_m"]) for r in rows], [float(r["box_y_m"]) for r in rows])


def figure5(out_dir, trials):
    plt = c.matplotlib_pyplot()
    from matplotlib.patches import Circle
    fig, axes = plt.subplots(1, len(CONFIGS), figsize=(6.5 * len(CONFIGS), 4.6), sharey=True)
    for ax, (config, _, what) in zip(axes, CONFIGS):
        n = 0
        for t in trials:
            if t.tags["config"] != config:
                continue
            p = os.path.join(trial_dir(out_dir, config, t.goal, t.seed), "trajectory.csv")
            if not os.path.exists(p):
                continue
            rx, ry, bx, by = read_path(p)
            n += 1
            ok = t.end == "success"
            ax.plot(rx, ry, color="#1f77b4", lw=0.6, alpha=0.35)
            ax.plot(bx, by, color=GOAL_COLOURS.get(t.goal, "k"), lw=1.0 if ok else 1.6, alpha=0.8 if ok else 1.0,
                    ls="-" if ok else "--")
            if not ok:
                ax.plot(bx[-1], by[-1], "kx", ms=8)
                ax.annotate(str(t.seed), (bx[-1], by[-1]), fontsize=7, xytext=(3, 3), textcoords="offset points")
        for goal, colour in GOAL_COLOURS.items():
            gx, gy = (float(v) for v in goal.split(","))
            ax.add_patch(Circle((gx, gy), 1.0, fill=False, ec=colour, lw=1.2, ls=":"))
            ax.plot(gx, gy, "*", color=colour, ms=12)
        ax.plot([], [], color="#1f77b4", lw=0.8, label="robot")
        ax.plot([], [], color=GOAL_COLOURS["5,0"], label="box, goal (5, 0)")
        ax.plot([], [], color=GOAL_COLOURS["4,2"], label="box, goal (4, 2)")
        ax.plot([], [], "k--", label="failed trial (x: its end, seed)")
        ax.set_aspect("equal")
        ax.set_title(f"{what}: {n} trials", fontsize=10)
        ax.set_xlabel("x (m)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="lower right")
    axes[0].set_ylabel("y (m)")
    fig.tight_layout()
    path = os.path.join(out_dir, "figure5_trajectories.png")
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return os.path.basename(path)
