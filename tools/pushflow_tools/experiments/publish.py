"""Copy what a sweep left in experiments_output/NAME (table.md, the PNGs, a soak's summary.json) into
docs/results/NAME, the copies the README shows and the repository keeps.

  publish.py [--from DIR] [--to DIR] NAME...      (default: every output folder with a table.md)
"""

import argparse
import glob
import os
import shutil
import sys

from .. import paths
from ..cli import EXIT_OK, EXIT_USAGE, Parser

KEPT = ("table.md", "*.png", "summary.json")   # results.json and the runs stay in the output folder


def main(argv=None):
    p = Parser(prog="publish.py", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--from", dest="src", default=paths.OUTPUT_DIR,
                   help="the folder holding one output folder per sweep (default: experiments_output)")
    p.add_argument("--to", dest="dst", default=os.path.join(paths.ROOT, "docs", "results"),
                   help="where the published copies go (default: docs/results)")
    p.add_argument("names", nargs="*", metavar="NAME")
    a = p.parse_args(argv)
    if not os.path.isdir(a.src):
        p.error(f"--from {a.src}: no such folder")
    names = a.names or sorted(d for d in os.listdir(a.src) if os.path.isfile(os.path.join(a.src, d, "table.md")))
    for name in names:
        src = os.path.join(a.src, name)
        if not os.path.isfile(os.path.join(src, "table.md")):
            print(f"publish.py: {src}/table.md does not exist (run the sweep first)", file=sys.stderr)
            return EXIT_USAGE
        dst = os.path.join(a.dst, name)
        os.makedirs(dst, exist_ok=True)
        files = sorted(f for pattern in KEPT for f in glob.glob(os.path.join(src, pattern)))
        for f in files:
            shutil.copy2(f, dst)
        print(f"{name}: {len(files)} files -> {paths.relative_to_root(dst)}")
    return EXIT_OK
