#!/usr/bin/python3
"""Copy what experiment.py left in experiments_output/NAME (table.md and the PNGs) into tools/experiments/results/NAME,
the copies the README shows and the repository keeps.

  publish.py [--from DIR] NAME...      (default: every experiment with an output folder)
"""

import argparse
import glob
import os
import shutil
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--from", dest="src", default=os.path.join(REPO, "experiments_output"),
                   help="the folder holding one output folder per experiment (default: experiments_output)")
    p.add_argument("names", nargs="*")
    a = p.parse_args()
    names = a.names or sorted(d for d in os.listdir(a.src) if os.path.isfile(os.path.join(a.src, d, "table.md")))
    for name in names:
        src = os.path.join(a.src, name)
        if not os.path.isfile(os.path.join(src, "table.md")):
            print(f"publish.py: {src}/table.md does not exist (run experiment.py {name} first)", file=sys.stderr)
            return 1
        dst = os.path.join(HERE, "results", name)
        os.makedirs(dst, exist_ok=True)
        files = [os.path.join(src, "table.md")] + sorted(glob.glob(os.path.join(src, "*.png")))
        for f in files:
            shutil.copy2(f, dst)
        print(f"{name}: {len(files)} files -> {os.path.relpath(dst, REPO)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
