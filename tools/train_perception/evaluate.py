#!/usr/bin/python3
"""pushflow-evaluate-perception: pose accuracy of an estimator graph on a BOP split (pushflow_tools.perception)."""
import sys

from pushflow_tools.perception.evaluate import main

if __name__ == "__main__":
    sys.exit(main())
