#!/usr/bin/python3
"""The recorders' file sizes and costs on the vision loop's streams (pushflow_tools.eval)."""
import sys

from pushflow_tools.eval.recording_formats import main

if __name__ == "__main__":
    sys.exit(main())
