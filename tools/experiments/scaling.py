#!/usr/bin/python3
"""How a sweep scales with the executor on this machine: `scaling.py --help` (pushflow_tools.experiments.scaling)."""
import sys

from pushflow_tools.experiments.scaling import main

if __name__ == "__main__":
    sys.exit(main())
