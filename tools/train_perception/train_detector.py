#!/usr/bin/python3
"""pushflow-train-detector: trains the cnn_detector network on a BOP dataset (pushflow_tools.perception)."""
import sys

from pushflow_tools.perception.train_detector import main

if __name__ == "__main__":
    sys.exit(main())
