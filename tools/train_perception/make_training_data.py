#!/usr/bin/python3
"""pushflow-make-training-data: the perception networks' training data (pushflow_tools.perception)."""
import sys

from pushflow_tools.perception.make_training_data import main

if __name__ == "__main__":
    sys.exit(main())
