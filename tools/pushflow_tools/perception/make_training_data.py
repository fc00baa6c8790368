"""pushflow-make-training-data: one command from nothing to the perception networks' training data: a BOP dataset
rendered by graphs/make_dataset.pbtxt (randomised pushes, domain-randomised looks, the graph's seed) plus the ground-truth code map of
every image (pushflow-code-labels).

    mkdir -p data
    /usr/bin/python3 tools/train_perception/make_training_data.py --out data/perception          # 6000 images
    /usr/bin/python3 tools/train_perception/make_training_data.py --out data/perception --full   # 20000 images
    /usr/bin/python3 tools/train_perception/make_training_data.py --out data/dark --images 500 \
        --set world.light_diffuse=0.1,0.3 --set executor.seed=7                                 # a look of its own
    /usr/bin/python3 tools/train_perception/make_training_data.py --out data/clutter --clutter train  # with clutter

Train/test split: bop_writer's, 80/20 within each manoeuvre (left turn, straight, right turn) in blocks of
--split-block consecutive frames, so the test frames are not the immediate neighbours of training frames. A manoeuvre
writes 4 x --split-block training images before its first test image, so both splits are certain to get images only
from 3 x 4 x --split-block + 1 images on (121 at the default 10): --images is at least that.

The dataset is made in a hidden folder beside --out and moved into --out when both steps succeeded: a failed or
stopped run leaves no half-made dataset (and, with --overwrite, the old one as it was). The parent of --out must
exist. Exit codes: 0 ok, 1 bad arguments, 2 a step failed, 130 interrupted.
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time

from pushflow_tools.perception.cli import EXIT_INTERRUPTED, EXIT_OK, EXIT_STEP_FAILED, ROOT, Parser, positive_int

TEST_EVERY = 5   # bop_writer's test_every, set here: image k of a manoeuvre is a test image when (k / block) % 5 == 4
MANOEUVRES = 3   # left, straight, right: each counts its own images
# What a dataset of ours consists of (bop_writer's entries and the step log); only these are replaced in --out.
DATASET_ENTRIES = ("camera.json", "models", "train", "test", "test_targets_bop19.json", "step_log.csv")


def min_images(split_block):
    """The fewest images that give both splits an image whatever the pushes: every manoeuvre may write its
    (TEST_EVERY - 1) * split_block training images before the first test image of any."""
    return MANOEUVRES * (TEST_EVERY - 1) * split_block + 1


def check_out(p, out, overwrite):
    parent = os.path.dirname(out)
    if out == parent:
        p.error(f"--out {out}: name a dataset folder, not the root")
    if not os.path.isdir(parent):
        p.error(f"--out {out}: its parent folder {parent} does not exist (make it first)")
    if not os.access(parent, os.W_OK | os.X_OK):
        p.error(f"--out {out}: cannot write into its parent folder {parent}")
    if os.path.exists(out) and not os.path.isdir(out):
        p.error(f"--out {out} exists and is not a folder")
    found = [e for e in DATASET_ENTRIES if os.path.exists(os.path.join(out, e))]
    if found and not overwrite:
        p.error(f"--out {out} already holds a dataset (found '{found[0]}'): --overwrite replaces it")


def move_into(staging, out):
    """Puts the dataset made in staging into out: a rename, or, where out is a folder already, its dataset entries
    replaced by the new ones (other files in out stay)."""
    if not os.path.exists(out):
        os.rename(staging, out)
        return
    for entry in DATASET_ENTRIES:
        old = os.path.join(out, entry)
        if os.path.isdir(old) and not os.path.islink(old):
            shutil.rmtree(old)
        elif os.path.lexists(old):
            os.remove(old)
    for entry in os.listdir(staging):
        os.rename(os.path.join(staging, entry), os.path.join(out, entry))
    os.rmdir(staging)


def main(argv=None):
    p = Parser(prog="pushflow-make-training-data", description=__doc__,
               formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", required=True, help="dataset folder to create (its parent must exist)")
    p.add_argument("--images", type=positive_int, default=6000, help="train + test images (default 6000)")
    p.add_argument("--full", action="store_true", help="20000 images")
    p.add_argument("--split-block", type=positive_int, default=10,
                   help="consecutive images of a manoeuvre that share a split (default 10)")
    p.add_argument("--build-dir", default=os.path.join(ROOT, "build", "release"))
    p.add_argument("--overwrite", action="store_true", help="replace an existing dataset in --out")
    p.add_argument("--clutter", choices=("none", "train", "unseen"), default="none",
                   help="scene clutter (sim_world's presets: other boxes, a box like the pushed one, cylinders, walls, "
                        "something passing over the box, shadows): train for training data; unseen, with other "
                        "objects and textures, for test sets only (default none)")
    p.add_argument("--set", action="append", default=[], metavar="NODE.PARAM=VALUE",
                   help="a setting of the dataset graph, e.g. world.light_diffuse=0.1,0.3 for a look of its own or "
                        "executor.seed=2 for other scenes (repeatable)")
    args = p.parse_args(argv)
    images = 20000 if args.full else args.images
    if images < min_images(args.split_block):
        p.error(f"--images {images}: at least {min_images(args.split_block)} are needed with --split-block "
                f"{args.split_block}, or the test split may get no image ({MANOEUVRES} manoeuvres x "
                f"{TEST_EVERY - 1} x {args.split_block} training images can come first)")
    bin_dir = os.path.join(args.build_dir, "bin")
    for tool in ("pushflow", "pushflow-code-labels"):
        if not os.path.exists(os.path.join(bin_dir, tool)):
            p.error(f"{os.path.join(bin_dir, tool)} is missing: build first (make build)")
    out = os.path.abspath(args.out)
    check_out(p, out, args.overwrite)
    staging = tempfile.mkdtemp(prefix=f".{os.path.basename(out)}.partial-", dir=os.path.dirname(out))
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(staging, 0o777 & ~umask)  # the folder a plain mkdir would have made
    steps = [
        [os.path.join(bin_dir, "pushflow"), "run", os.path.join(ROOT, "graphs", "make_dataset.pbtxt"),
         "--set", f"bop.output_dir={staging}", "--set", f"bop.num_images={images}",
         "--set", f"bop.test_every={TEST_EVERY}", "--set", f"bop.split_block={args.split_block}",
         "--set", f"driver.step_log={staging}/step_log.csv", "--set", f"world.clutter={args.clutter}",
         *[a for kv in args.set for a in ("--set", kv)]],
        [os.path.join(bin_dir, "pushflow-code-labels"), "--dataset", staging, "--codes",
         os.path.join(ROOT, "plugins", "assets", "obj_000001.pfcodes"), "--overwrite"],
    ]
    start = time.time()
    try:
        for step in steps:
            print("+ " + " ".join(step), file=sys.stderr, flush=True)
            rc = subprocess.call(step, cwd=ROOT)
            if rc != 0:
                print(f"pushflow-make-training-data: '{os.path.basename(step[0])}' failed (exit {rc}); nothing was "
                      f"written to {out}", file=sys.stderr)
                return EXIT_STEP_FAILED
        move_into(staging, out)
    except KeyboardInterrupt:
        print(f"pushflow-make-training-data: interrupted; nothing was written to {out}", file=sys.stderr)
        return EXIT_INTERRUPTED
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    print(f"{images} images with code labels in {out} ({(time.time() - start) / 60:.1f} min)")
    return EXIT_OK

