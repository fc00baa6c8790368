"""Trial tables and recording sizes (entry scripts: tools/eval/).

  summarize_trials   tables `pushflow run --trials-json` files, one row per goal, with Wilson intervals
  recording_formats  the recorders on the same streams of the vision loop: file size per minute and what it costs

Each program is a module with `main(argv=None)`; tools/eval/<program>.py runs it.
"""
