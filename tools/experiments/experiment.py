#!/usr/bin/python3
"""The thesis' experiments in simulation: `experiment.py --help` (pushflow_tools.experiments.main)."""
import sys

from pushflow_tools.experiments.main import main

if __name__ == "__main__":
    sys.exit(main())
