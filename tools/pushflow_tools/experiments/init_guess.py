"""Experiment 3 (thesis Figure 9): does the predicted pose, as RANSAC/PnP's initial guess, help?

The iteration sweep of experiment 2, with and without the guess (pnp.use_initial_guess), in two loops:
  vision  predictions from the vision loop itself (graphs/experiment_ransac.pbtxt; Figure 9a);
  mocap   "baseline PNN" predictions from the MoCap loop, the perception open loop beside it
          (graphs/experiment_init_guess_mocap.pbtxt; Figure 9b).
Both charge the estimator's compute to the SIM clock.
"""

import os

from .. import report as c
from . import sweep

LOOPS = (
    ("vision", "graphs/experiment_ransac.pbtxt", "9a: vision-loop predictions"),
    ("mocap", "graphs/experiment_init_guess_mocap.pbtxt", "9b: MoCap-baseline predictions"),
)
SIZES = {"tiny": 1, "default": 2, "full": 35}


def describe(size):
    n, k = SIZES[size], len(sweep.iterations_for(size))
    return f"2 loops x 2 (with / without guess) x {k} iteration counts x {n} trial(s) = {4 * k * n} runs"


def run(runner, size, tiny=False):
    specs = []
    for loop, graph, _ in LOOPS:
        for guess in (True, False):
            specs += sweep.trials(graph, size, SIZES[size], {"loop": loop, "guess": "on" if guess else "off"},
                                  sets=[f"pnp.use_initial_guess={'true' if guess else 'false'}"], tiny=tiny)
    trials = runner.run(specs)
    points, rows = {}, []
    for loop, graph, what in LOOPS:
        for guess in ("on", "off"):
            for it in sweep.iterations_for(size):
                ts = [t for t in trials if t.tags["loop"] == loop and t.tags["guess"] == guess
                      and t.tags["iterations"] == it]
                s = sweep.summarise(ts)
                s["graph"] = graph
                points[f"{loop}/{guess}/{it}"] = s
                rows.append([what, guess] + sweep.row(it, s))
    fig = figure9(runner.out_dir, points, sweep.iterations_for(size))
    notes = [
        f"Size: {describe(size)}; every row ran the same seeds. SIM clock with the estimator's compute charged "
        "(charge MEASURED on roi, codes and pnp); not bit-reproducible. PnP runs every iteration it is given "
        "(confidence 1); with the guess on, the predicted pose is scored first as one of them and refined.",
        "9a (vision): the vision loop of push_vision, predictions from its own estimates. 9b (mocap): the MoCap "
        "baseline drives, the perception branch runs open loop beside it, so the prediction (and the RoI) comes "
        "from true poses and no estimate can degrade it. Columns as in experiment 2.",
        "Thesis (Figure 9, real robot): no gain from the vision loop's predictions (9a); with the MoCap baseline's "
        "predictions the estimate improves at every iteration count (9b).",
    ]
    title = ("Experiment 3: the prediction as PnP's initial guess (thesis Figure 9); SIM clock, estimator compute "
             "charged (MEASURED)")
    return c.write_outputs(runner, title,
                           notes, c.markdown_table(["loop", "initial guess"] + sweep.HEADER, rows),
                           c.clean_nan({**c.header(size, runner), "points": points, "figures": [fig],
                                        "trials": [t.as_json() for t in trials]}))


def figure9(out_dir, points, its):
    plt = c.matplotlib_pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
    for ax, (loop, _, what) in zip(axes, LOOPS):
        for guess, colour, style in (("on", "#2a6", "o-"), ("off", "#36c", "^-")):
            ax.semilogx(its, [points[f"{loop}/{guess}/{i}"]["estimate_add_mm"] for i in its], style, color=colour,
                        label=f"estimate, guess {guess}")
        pred = [points[f"{loop}/on/{i}"]["prediction_add_mm"] for i in its]
        ax.semilogx(its, pred, "s--", color="#c52", label="prediction (the guess)")
        ax.minorticks_off()
        ax.set_xticks(list(its))
        ax.set_xticklabels([str(i) for i in its], fontsize=8)
        ax.set_xlabel("RANSAC/PnP iterations")
        ax.set_title(f"Figure {what}", fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[0].set_ylabel("mean ADD (mm), log scale")
    for ax in axes:
        ax.set_yscale("log")
    fig.tight_layout()
    path = os.path.join(out_dir, "figure9_init_guess.png")
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return os.path.basename(path)
