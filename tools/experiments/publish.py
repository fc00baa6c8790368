#!/usr/bin/python3
"""Copy a sweep's tables and figures into docs/results: `publish.py --help` (pushflow_tools.experiments.publish)."""
import sys

from pushflow_tools.experiments.publish import main

if __name__ == "__main__":
    sys.exit(main())
