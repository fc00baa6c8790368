"""pushflow's Python tools: one package for the experiment runners, the fault soak, the perception trainers and the
trial tables.

  runs         the trial model: a run (graph + overrides + seed) and what it left (metrics, end, times, replay command)
  runner       the one runner: a resumable run table, progress with an ETA, failures listed, stop signals
  executors    where runs execute: `local --jobs N` (processes here) or `dask` (Dask distributed)
  experiments  the thesis' experiments (tools/experiments/experiment.py)
  soak         the fault soak (tools/soak/soak.py)
  perception   the CNN trainers and their evaluation (tools/train_perception/)
  eval         trial tables and recording sizes (tools/eval/)

The scripts under tools/ are thin entry points into it. In the source tree each of their folders holds a link to
this package, so `tools/experiments/experiment.py ...` runs as it is; `cmake --install` installs the package and the
scripts together under <prefix>/lib/pushflow/python.
"""
