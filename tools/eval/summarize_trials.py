#!/usr/bin/python3
"""Tables the pushing trials of `pushflow run --trials-json` files (pushflow_tools.eval)."""
import sys

from pushflow_tools.eval.summarize_trials import main

if __name__ == "__main__":
    sys.exit(main())
