#!/usr/bin/python3
"""pushflow-reproduce-model: a shipped perception model from nothing (pushflow_tools.perception)."""
import sys

from pushflow_tools.perception.reproduce import main

if __name__ == "__main__":
    sys.exit(main())
