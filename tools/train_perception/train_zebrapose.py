#!/usr/bin/python3
"""pushflow-train-zebrapose: trains the zebrapose network on a BOP dataset (pushflow_tools.perception)."""
import sys

from pushflow_tools.perception.train_zebrapose import main

if __name__ == "__main__":
    sys.exit(main())
