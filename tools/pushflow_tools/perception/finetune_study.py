"""pushflow-finetune-study: how many images of a scene the shipped zebrapose has not seen it takes to fine-tune it
there, against training the same network from scratch on them.

    /usr/bin/python3 tools/train_perception/finetune_study.py --out /tmp/finetune
    /usr/bin/python3 tools/train_perception/finetune_study.py --out /tmp/finetune --sizes 25,100,400 --iterations 300

1. Renders the unseen scene with make_training_data.py: the same pushes with a look outside the training ranges of
   graphs/make_dataset.pbtxt (UNSEEN below: saturated dark floors with small checks, a dim sun, little ambient
   light, overexposure, twice the noise and blur) and other scenes (executor.seed 77).
2. For each N of --sizes: fine-tunes zebrapose_small (--init, its widths) on N of the scene's training views, and
   trains the same network from random weights on the same views, both for --iterations.
3. Scores the shipped model and every trained one with evaluate.py on the scene's test split (RoI from the
   ground-truth box, zebrapose, PnP: graphs/eval_bop_zebrapose.pbtxt).
4. Writes OUT/table.md, OUT/results.json and OUT/finetune.png (ADD against N).

Exit codes: 0 ok, 1 bad arguments, 2 a step failed (its command and the end of its output are printed).
"""
import json
import os
import subprocess
import sys
import time

from pushflow_tools.perception.cli import EXIT_OK, EXIT_STEP_FAILED, ROOT, SCRIPTS, Parser, positive_int

SHIPPED = os.path.join(ROOT, "plugins", "loop", "zebrapose", "assets", "zebrapose_small.model.pbtxt")
WIDTHS = "12,16,32,64"  # zebrapose_small's
# Outside every training range of graphs/make_dataset.pbtxt: saturated dark floors with small checks, a dim sun,
# little ambient light, overexposure, twice the noise and blur.
UNSEEN = ["world.floor_tint_saturation=0.7,1.0", "world.floor_tint_brightness=0.3,0.5",
          "world.floor_texrepeat_scale=3,4", "world.light_diffuse=0.1,0.3", "world.ambient_light=0.05,0.15", "world.exposure_gain=1.4,1.8",
          "world.image_noise_sigma=10,14", "world.image_blur_sigma_px=2,3", "executor.seed=77"]


class StepFailed(Exception):
    pass


def run(command, what):
    """Runs a step of a study, saying what it does on stderr (as the script that runs: finetune-study, ...)."""
    study = os.path.splitext(os.path.basename(sys.argv[0]))[0].replace("_", "-")
    print(f"{study}: {what}", file=sys.stderr, flush=True)
    done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True)
    if done.returncode != 0:
        tail = "\n".join((done.stdout + done.stderr).strip().splitlines()[-12:])
        raise StepFailed(f"{what} failed (exit {done.returncode}): {' '.join(command)}\n{tail}")
    return done.stdout


def plot(rows, shipped, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4))
    for kind, style in (("fine-tuned", "o-"), ("from scratch", "s--")):
        points = [(r["images"], r["add_mean_mm"]) for r in rows if r["kind"] == kind]
        ax.plot([p[0] for p in points], [p[1] for p in points], style, label=kind)
    ax.axhline(shipped["add_mean_mm"], color="grey", linestyle=":", label="shipped, not tuned")
    ax.set_xscale("log")
    ax.set_xlabel("training images of the unseen scene")
    ax.set_ylabel("ADD, mean (mm)")
    ax.set_title("zebrapose_small on a scene it was not trained on")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    p = Parser(prog="pushflow-finetune-study", description=__doc__.split("\n\n")[0])
    p.add_argument("--out", required=True, help="folder for the data, the models and the results (made if missing)")
    p.add_argument("--sizes", default="25,100,400", help="training images of the unseen scene, e.g. 25,100,400")
    p.add_argument("--iterations", type=positive_int, default=300, help="iterations of batch 16 per training run")
    p.add_argument("--images", type=positive_int, default=520, help="images rendered (train + test, default 520)")
    p.add_argument("--threads", type=positive_int, default=2)
    p.add_argument("--build-dir", default=os.path.join(ROOT, "build", "release"))
    args = p.parse_args(argv)
    try:
        sizes = [int(s) for s in args.sizes.split(",")]
        assert sizes and all(n > 0 for n in sizes)
    except (ValueError, AssertionError):
        p.error(f"--sizes needs positive whole numbers separated by commas, got '{args.sizes}'")
    out = os.path.abspath(args.out)
    if not os.path.isdir(os.path.dirname(out)):
        p.error(f"--out {args.out}: its folder {os.path.dirname(out)} does not exist")
    os.makedirs(out, exist_ok=True)
    data, models = os.path.join(out, "unseen"), os.path.join(out, "models")
    py = sys.executable
    start = time.time()
    try:
        if not os.path.isdir(data):
            run([py, os.path.join(SCRIPTS, "make_training_data.py"), "--out", data, "--images", str(args.images),
                 "--build-dir", args.build_dir, *[a for kv in UNSEEN for a in ("--set", kv)]],
                f"rendering the unseen scene ({args.images} images) into {data}")
        cards = []
        for n in sizes:
            for kind, init in (("fine-tuned", ["--init", SHIPPED]), ("from scratch", [])):
                name = f"{'tuned' if init else 'scratch'}_{n}"
                run([py, os.path.join(SCRIPTS, "train_zebrapose.py"), "--dataset", data, "--max-views", str(n),
                     "--widths", WIDTHS, "--name", name, "--iterations", str(args.iterations),
                     "--val-views", "50", "--val-every", str(args.iterations), "--threads", str(args.threads),
                     "--out-dir", models, *init],
                    f"training {name}: {kind}, {n} images, {args.iterations} iterations")
                cards.append((kind, n, os.path.join(models, name + ".model.pbtxt")))
        evaluation = os.path.join(out, "evaluation.json")
        run([py, os.path.join(SCRIPTS, "evaluate.py"), "--dataset", data, "--build-dir", args.build_dir,
             "--sweep", "codes.model=" + ",".join([SHIPPED] + [c for _, _, c in cards]), "--json", evaluation],
            f"scoring {len(cards) + 1} models on the test split of {data}")
    except StepFailed as e:
        print(f"pushflow-finetune-study: {e}", file=sys.stderr)
        return EXIT_STEP_FAILED
    with open(evaluation) as f:
        scored = json.load(f)["rows"]
    shipped, rows = scored[0], []
    for (kind, n, _), r in zip(cards, scored[1:]):
        rows.append(dict(r, kind=kind, images=n))

    lines = [f"zebrapose_small on a scene it was not trained on ({data}, test split: {shipped['targets']} views), "
             f"{args.iterations} iterations of 16 per training run; `{' '.join(['finetune_study.py'] + argv)}`", "",
             "| model | training images | estimated | ADD mean (mm) | ADD median (mm) | AUC ADD | recall at 0.1 d |",
             "|---|---|---|---|---|---|---|"]
    # ADD is over the views a model estimated: a model that estimated none shows 0 mm there and recall 0.
    for r in [dict(shipped, kind="shipped, not tuned", images="-")] + rows:
        lines.append(f"| {r['kind']} | {r['images']} | {r['estimated']}/{r['targets']} | {r['add_mean_mm']:.1f} | "
                     f"{r['add_median_mm']:.1f} | {r['auc_add']:.3f} | {r['recall_01d']:.3f} |")
    table = "\n".join(lines) + "\n"
    with open(os.path.join(out, "table.md"), "w") as f:
        f.write(table)
    with open(os.path.join(out, "results.json"), "w") as f:
        json.dump({"unseen": UNSEEN, "iterations": args.iterations, "shipped": shipped, "rows": rows}, f, indent=1)
    plot(rows, shipped, os.path.join(out, "finetune.png"))
    print(table)
    print(f"wrote {out}/table.md, results.json and finetune.png ({(time.time() - start) / 60:.1f} min)")
    return EXIT_OK

