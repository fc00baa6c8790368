"""pushflow-clutter-study: the shipped zebrapose and one fine-tuned with clutter, on a cluttered scene neither was
trained on, against the plain scene; and the detector's false positives there.

    /usr/bin/python3 tools/train_perception/clutter_study.py --out /tmp/clutter
    /usr/bin/python3 tools/train_perception/clutter_study.py --out /tmp/clutter --eval-images 1000 --iterations 600

1. Renders three datasets with make_training_data.py (the pushes and looks of graphs/make_dataset.pbtxt):
   - plain: the reference scene, for evaluation (executor.seed 901);
   - unseen: the same pushes and looks (seed 901) in sim_world's "unseen" clutter preset, for evaluation only;
   - train: other pushes (seed 902) in the "train" clutter preset: other objects and textures than unseen's.
2. Fine-tunes zebrapose_small (--init, its widths) on the train set for --iterations: zebrapose_clutter.
3. Scores both models with evaluate.py on the plain and the unseen sets (RoI from the ground-truth box, zebrapose,
   PnP: graphs/eval_bop_zebrapose.pbtxt), on the sets' train splits (no evaluation set is ever trained on).
4. Runs the full-frame detector (graphs/eval_bop_cnn_detector.pbtxt) over the same splits of both sets: RoIs that
   miss the box (pose_accuracy's rois_off_target, IoU below 0.1 with the true RoI) per 1000 frames.
5. Writes OUT/table.md and OUT/results.json; the fine-tuned model is in OUT/models.

Exit codes: 0 ok, 1 bad arguments, 2 a step failed (its command and the end of its output are printed).
"""
import json
import os
import sys
import time

from pushflow_tools.perception.cli import EXIT_OK, EXIT_STEP_FAILED, ROOT, SCRIPTS, Parser, positive_int
from pushflow_tools.perception.finetune_study import SHIPPED, WIDTHS, StepFailed, run

SETS = {"plain": ["--set", "executor.seed=901"],
        "unseen": ["--clutter", "unseen", "--set", "executor.seed=901"],
        "train": ["--clutter", "train", "--set", "executor.seed=902"]}


def detector_off_target(build_dir, dataset, split, out):
    """The detector over a split: (frames with a valid RoI, RoIs off the box)."""
    trials = os.path.join(out, f"detector_{os.path.basename(dataset)}.json")
    run([os.path.join(build_dir, "bin", "pushflow"), "run", os.path.join(ROOT, "graphs", "eval_bop_cnn_detector.pbtxt"),
         "--set", f"player.dataset_dir={dataset}", "--set", f"player.split={split}", "--trials", "1", "--quiet",
         "--trials-json", trials], f"the detector over {dataset}/{split}")
    with open(trials) as f:
        summary = json.load(f)["combinations"][0]["summary"]
    return int(summary["accuracy.rois_valid"]["mean"]), int(summary["accuracy.rois_off_target"]["mean"])


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    p = Parser(prog="pushflow-clutter-study", description=__doc__.split("\n\n")[0])
    p.add_argument("--out", required=True, help="folder for the data, the model and the results (made if missing)")
    p.add_argument("--eval-images", type=positive_int, default=1000, help="images of each evaluation set")
    p.add_argument("--train-images", type=positive_int, default=1000, help="images of the cluttered training set")
    p.add_argument("--iterations", type=positive_int, default=600, help="fine-tuning iterations of batch 16")
    p.add_argument("--threads", type=positive_int, default=2)
    p.add_argument("--build-dir", default=os.path.join(ROOT, "build", "release"))
    args = p.parse_args(argv)
    out = os.path.abspath(args.out)
    if not os.path.isdir(os.path.dirname(out)):
        p.error(f"--out {args.out}: its folder {os.path.dirname(out)} does not exist")
    os.makedirs(out, exist_ok=True)
    py, split = sys.executable, "train"
    models = os.path.join(out, "models")
    tuned = os.path.join(models, "zebrapose_clutter.model.pbtxt")
    start = time.time()
    try:
        for name, settings in SETS.items():
            data = os.path.join(out, name)
            images = args.train_images if name == "train" else args.eval_images
            if not os.path.isdir(data):
                run([py, os.path.join(SCRIPTS, "make_training_data.py"), "--out", data, "--images", str(images),
                     "--build-dir", args.build_dir, *settings], f"rendering {name} ({images} images) into {data}")
        run([py, os.path.join(SCRIPTS, "train_zebrapose.py"), "--dataset", os.path.join(out, "train"),
             "--init", SHIPPED, "--widths", WIDTHS, "--name", "zebrapose_clutter", "--iterations", str(args.iterations),
             "--val-views", "50", "--val-every", str(args.iterations), "--threads", str(args.threads),
             "--out-dir", models], f"fine-tuning zebrapose_small on the cluttered set, {args.iterations} iterations")
        scores, detector = {}, {}
        for name in ("plain", "unseen"):
            data = os.path.join(out, name)
            evaluation = os.path.join(out, f"evaluation_{name}.json")
            run([py, os.path.join(SCRIPTS, "evaluate.py"), "--dataset", data, "--split", split, "--build-dir",
                 args.build_dir, "--sweep", f"codes.model={SHIPPED},{tuned}", "--json", evaluation],
                f"scoring both models on {data}/{split}")
            with open(evaluation) as f:
                scores[name] = json.load(f)["rows"]
            detector[name] = detector_off_target(args.build_dir, data, split, out)
    except StepFailed as e:
        print(f"pushflow-clutter-study: {e}", file=sys.stderr)
        return EXIT_STEP_FAILED

    lines = [f"zebrapose_small, shipped and fine-tuned on the \"train\" clutter preset ({args.train_images} images, "
             f"{args.iterations} iterations), on the {split} split of a plain and an \"unseen\" cluttered scene "
             f"(the same pushes); `{' '.join(['clutter_study.py'] + argv)}`", "",
             "| model | scene | views estimated | ADD mean (mm) | ADD median (mm) | AUC ADD | recall at 0.1 d |",
             "|---|---|---|---|---|---|---|"]
    for index, model in enumerate(("shipped", "fine-tuned with clutter")):
        for name in ("plain", "unseen"):
            r = scores[name][index]
            lines.append(f"| {model} | {name} | {r['estimated']}/{r['targets']} | {r['add_mean_mm']:.1f} | "
                         f"{r['add_median_mm']:.1f} | {r['auc_add']:.3f} | {r['recall_01d']:.3f} |")
    lines += ["", "| detector (cnn_detector, shipped) | scene | frames with a RoI | RoIs off the box | "
              "per 1000 frames |", "|---|---|---|---|---|"]
    for name in ("plain", "unseen"):
        valid, off = detector[name]
        lines.append(f"| full frame | {name} | {valid} | {off} | {1000.0 * off / max(valid, 1):.1f} |")
    table = "\n".join(lines) + "\n"
    with open(os.path.join(out, "table.md"), "w") as f:
        f.write(table)
    with open(os.path.join(out, "results.json"), "w") as f:
        json.dump({"sets": SETS, "split": split, "iterations": args.iterations, "scores": scores,
                   "detector": {k: {"rois_valid": v[0], "rois_off_target": v[1]} for k, v in detector.items()}},
                  f, indent=1)
    print(table)
    print(f"wrote {out}/table.md and results.json ({(time.time() - start) / 60:.1f} min)")
    return EXIT_OK

