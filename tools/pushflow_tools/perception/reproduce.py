"""pushflow-reproduce-model: one command from nothing to a shipped perception model, with the settings it was
shipped with: renders the training data if --data does not hold it yet (make_training_data.py, 6000 images, the
dataset graph's seed 1), then trains and exports into the plugin's assets folder (overwriting the shipped files;
git diff shows whether the bytes came out the same).

    /usr/bin/python3 tools/train_perception/reproduce.py zebrapose
    /usr/bin/python3 tools/train_perception/reproduce.py zebrapose_small
    /usr/bin/python3 tools/train_perception/reproduce.py cnn_detector

A run stopped part-way (Ctrl-C) resumes from its checkpoint when started again with --resume.
"""
import argparse
import os
import subprocess
import sys

from pushflow_tools.perception import cli
from pushflow_tools.perception.cli import ROOT, SCRIPTS

# The shipped models and the exact training arguments they were made with (besides --dataset).
MODELS = {
    "zebrapose": ["train_zebrapose.py", "--name", "zebrapose", "--widths", "16,24,48,96", "--iterations", "4500",
                  "--threads", "1"],
    "zebrapose_small": ["train_zebrapose.py", "--name", "zebrapose_small", "--widths", "12,16,32,64",
                        "--iterations", "4500", "--threads", "1"],
    "cnn_detector": ["train_detector.py", "--iterations", "1500", "--threads", "1"],
}


def main(argv=None):
    p = cli.Parser(prog="pushflow-reproduce-model", description=__doc__,
                   formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("model", choices=sorted(MODELS))
    default_data = os.path.join(ROOT, "data", "perception")
    p.add_argument("--data", default=default_data, help="training data folder")
    p.add_argument("--resume", action="store_true", help="continue the model's checkpoint")
    args = p.parse_args(argv)
    if not os.path.exists(os.path.join(args.data, "camera.json")):
        if args.data == default_data:  # the repository's data/ (ignored by git), which a fresh clone lacks
            os.makedirs(os.path.dirname(default_data), exist_ok=True)
        if subprocess.call([sys.executable, os.path.join(SCRIPTS, "make_training_data.py"), "--out", args.data]) != 0:
            return 2
    script, *options = MODELS[args.model]
    # The trainer runs in the repository root and writes its command into the model card: a data folder inside the
    # repository is given relative to it, so the card does not name this machine's paths.
    data = os.path.abspath(args.data)
    if data.startswith(ROOT + os.sep):
        data = os.path.relpath(data, ROOT)
    command = [sys.executable, os.path.join(SCRIPTS, script), "--dataset", data] + options
    if args.resume:
        command.append("--resume")
    print("+ " + " ".join(command), file=sys.stderr, flush=True)
    return subprocess.call(command, cwd=ROOT)

