#!/usr/bin/python3
"""The fault soak: `soak.py --help` (pushflow_tools.soak)."""
import sys

from pushflow_tools.soak import main

if __name__ == "__main__":
    sys.exit(main())
