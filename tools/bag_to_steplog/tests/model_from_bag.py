#!/usr/bin/python3
"""Trains the box dynamics model from recorded bags and scores it against the shipped model.

Records two bags of simulated pushes (tests/record_pushes.pbtxt: push_driver in sim_world, the motion-capture poses
and the commands recorded as a robot's bag would hold them), one to train on and an independent one held out, turns
both into step logs with pushflow-bag-to-steplog, trains a model on the first with pushflow-train-pnn and prints the
held-out errors of that model and of the shipped one (plugins/assets/pnn_box.pnn), which was trained on step logs
written by the simulator itself. Exit 1 when the bag-trained model's 20-step errors are more than --tolerance times
the shipped model's.

    tools/bag_to_steplog/tests/model_from_bag.py --bin build/release/bin --work /tmp/model_from_bag \\
        --train-episodes 300 --heldout-episodes 50
"""

import argparse
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", "..", ".."))
TOPICS = ["--robot-pose-topic", "/mocap/robot/pose", "--object-pose-topic", "/mocap/object/pose",
          "--cmd-vel-topic", "/cmd_vel"]
ERROR_LINE = re.compile(r"^\s*(1-step|20-step): position error mean ([0-9.]+) m, median ([0-9.]+) m, "
                        r"yaw error mean ([0-9.]+) rad.*?(robot replayed|robot rolled out|$)")


def run(command, cwd=None):
    done = subprocess.run(command, cwd=cwd, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit("model_from_bag: %s failed (exit %d):\n%s" % (" ".join(command), done.returncode,
                                                               done.stderr[-2000:]))
    return done.stdout + done.stderr


def record(args, name, episodes, seed):
    folder = os.path.join(args.work, name)
    os.makedirs(folder, exist_ok=True)
    print("recording %d pushes (seed %d) into %s/pushes.bag" % (episodes, seed, folder), flush=True)
    run([os.path.join(args.bin, "pushflow"), "run", os.path.join(HERE, "record_pushes.pbtxt"), "--quiet",
         "--set", "world.episodes=%d" % episodes, "--set", "world.timeout_s=10",
         "--set", "executor.duration_s=%d" % (10 * episodes), "--set", "executor.seed=%d" % seed], cwd=folder)
    log = os.path.join(folder, "from_bag.csv")
    run([os.path.join(args.bin, "pushflow-bag-to-steplog"), "--bag", os.path.join(folder, "pushes.bag"),
         "--out", log, "--overwrite", *TOPICS])
    return log


def errors(args, model, log):
    """{'1-step': (mean, median, yaw), '20-step replayed': ..., '20-step unicycle': ...} of model on log."""
    out = run([os.path.join(args.bin, "pushflow-train-pnn"), "--evaluate", model, log])
    found = {}
    for line in out.splitlines():
        m = ERROR_LINE.match(line)
        if m:
            key = m.group(1) + {"robot replayed": " replayed", "robot rolled out": " unicycle"}.get(m.group(5), "")
            found[key] = tuple(float(m.group(i)) for i in (2, 3, 4))
    if len(found) != 3:
        sys.exit("model_from_bag: could not read the errors of %s from:\n%s" % (model, out))
    return found


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--bin", required=True, help="the folder of pushflow, pushflow-bag-to-steplog, "
                        "pushflow-train-pnn")
    parser.add_argument("--work", required=True, help="folder for the bags, step logs and the model")
    parser.add_argument("--train-episodes", type=int, default=300)
    parser.add_argument("--heldout-episodes", type=int, default=50)
    parser.add_argument("--epochs", type=int, default=200)
    parser.add_argument("--tolerance", type=float, default=1.25,
                        help="largest ratio of the bag-trained model's 20-step mean errors to the shipped one's")
    args = parser.parse_args()
    if args.train_episodes < 10 or args.heldout_episodes < 2:
        parser.error("--train-episodes needs at least 10 and --heldout-episodes at least 2")
    args.bin, args.work = os.path.abspath(args.bin), os.path.abspath(args.work)

    train = record(args, "train", args.train_episodes, 11)
    heldout = record(args, "heldout", args.heldout_episodes, 12)
    model = os.path.join(args.work, "from_bag.pnn")
    print("training %s on %s" % (model, train), flush=True)
    run([os.path.join(args.bin, "pushflow-train-pnn"), "--out", model, "--epochs", str(args.epochs),
         "--patience", "25", train])
    shipped = os.path.join(ROOT, "plugins", "assets", "pnn_box.pnn")
    ours, theirs = errors(args, model, heldout), errors(args, shipped, heldout)

    print("\nheld-out pushes: %d (seed 12), %s\n" % (args.heldout_episodes, heldout))
    print("| horizon | trained from the bag (%d pushes): mean / median, yaw | shipped model: mean / median, yaw "
          "| ratio of means |" % args.train_episodes)
    print("|---|---|---|---|")
    worst = 0.0
    for key in ("1-step", "20-step replayed", "20-step unicycle"):
        a, b = ours[key], theirs[key]
        ratio = a[0] / b[0] if b[0] > 0 else float("inf")
        if key.startswith("20"):
            worst = max(worst, ratio)
        print("| %s | %.1f / %.1f mm, %.4f rad | %.1f / %.1f mm, %.4f rad | %.2f |" % (
            key, 1e3 * a[0], 1e3 * a[1], a[2], 1e3 * b[0], 1e3 * b[1], b[2], ratio))
    if worst > args.tolerance:
        print("\nthe bag-trained model's 20-step errors are %.2f times the shipped model's (tolerance %.2f)" %
              (worst, args.tolerance))
        return 1
    print("\nwithin %.2f times the shipped model's 20-step errors (worst %.2f)" % (args.tolerance, worst))
    return 0


if __name__ == "__main__":
    sys.exit(main())
