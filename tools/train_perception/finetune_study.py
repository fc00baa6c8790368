#!/usr/bin/python3
"""pushflow-finetune-study: fine-tuning zebrapose on a scene it has not seen (pushflow_tools.perception)."""
import sys

from pushflow_tools.perception.finetune_study import main

if __name__ == "__main__":
    sys.exit(main())
