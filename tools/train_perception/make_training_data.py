#!/usr/bin/env python3
"""pushflow-make-training-data: one command from nothing to the perception networks' training data: a BOP dataset
rendered by graphs/make_dataset.pbtxt (randomised pushes, domain-randomised looks, the graph's seed) plus the ground-truth code map of
every image (pushflow-code-labels).

    /usr/bin/python3 tools/train_perception/make_training_data.py --out data/perception          # 6000 images
    /usr/bin/python3 tools/train_perception/make_training_data.py --out data/perception --full   # 20000 images

Train/test split: bop_writer's, 80/20 within each manoeuvre in blocks of --split-block consecutive frames, so the
test frames are not the immediate neighbours of training frames. Exit codes: 0 ok, 1 bad arguments, 2 a step failed.
"""
import argparse
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def main(argv):
    p = argparse.ArgumentParser(prog="pushflow-make-training-data", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", required=True, help="dataset folder to create")
    p.add_argument("--images", type=int, default=6000, help="train + test images (default 6000)")
    p.add_argument("--full", action="store_true", help="20000 images")
    p.add_argument("--split-block", type=int, default=10)
    p.add_argument("--build-dir", default=os.path.join(ROOT, "build", "release"))
    p.add_argument("--overwrite", action="store_true", help="replace an existing dataset in --out")
    args = p.parse_args(argv)
    images = 20000 if args.full else args.images
    if images < 10:
        p.error("--images must be at least 10")
    bin_dir = os.path.join(args.build_dir, "bin")
    for tool in ("pushflow", "pushflow-code-labels"):
        if not os.path.exists(os.path.join(bin_dir, tool)):
            p.error(f"{os.path.join(bin_dir, tool)} is missing: build first (make build)")
    out = os.path.abspath(args.out)
    steps = [
        [os.path.join(bin_dir, "pushflow"), "run", os.path.join(ROOT, "graphs", "make_dataset.pbtxt"),
         "--set", f"bop.output_dir={out}", "--set", f"bop.num_images={images}",
         "--set", f"bop.split_block={args.split_block}", "--set", f"driver.step_log={out}/step_log.csv"]
        + (["--set", "bop.overwrite=true"] if args.overwrite else []),
        [os.path.join(bin_dir, "pushflow-code-labels"), "--dataset", out, "--codes",
         os.path.join(ROOT, "plugins", "assets", "obj_000001.pfcodes"), "--overwrite"],
    ]
    start = time.time()
    for step in steps:
        print("+ " + " ".join(step), file=sys.stderr, flush=True)
        if subprocess.call(step, cwd=ROOT) != 0:
            print(f"pushflow-make-training-data: '{os.path.basename(step[0])}' failed", file=sys.stderr)
            return 2
    print(f"{images} images with code labels in {out} ({(time.time() - start) / 60:.1f} min)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
