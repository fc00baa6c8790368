#!/usr/bin/python3
"""pushflow-clutter-study: zebrapose and the detector on a cluttered scene (pushflow_tools.perception)."""
import sys

from pushflow_tools.perception.clutter_study import main

if __name__ == "__main__":
    sys.exit(main())
