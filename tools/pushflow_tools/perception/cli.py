"""What the command lines of tools/train_perception share (make_training_data.py, evaluate.py, the trainers,
reproduce.py, the studies): their exit codes (README), the package's parser (a bad command line exits 1; argparse's
own 2 means a step failed here), and where the repository and the entry scripts are."""
import os

from pushflow_tools.cli import Parser, number  # noqa: F401 (the trainers' parser)
from pushflow_tools.paths import ROOT

EXIT_OK, EXIT_BAD_INPUT, EXIT_STEP_FAILED, EXIT_INTERRUPTED = 0, 1, 2, 130

# The entry scripts (make_training_data.py, train_zebrapose.py, ...), which the studies and reproduce.py run.
SCRIPTS = os.path.join(ROOT, "tools", "train_perception")

# An argparse type: a whole number >= 1 (argparse names the option in the error).
positive_int = number(int, 1)
