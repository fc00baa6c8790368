"""What the tools' tables share: statistics over trials (pooled means, NaN-aware), seed lists, markdown tables, and
writing an experiment's table.md and results.json."""

import json
import math
import os
import subprocess
import time

from .paths import ROOT, relative_to_root


def fmt_duration(s):
    s = int(round(s))
    return f"{s // 60}:{s % 60:02d}"


def nan_mean(values):
    v = [x for x in values if x is not None and not math.isnan(x)]
    return sum(v) / len(v) if v else float("nan")


def nan_std(values):
    v = [x for x in values if x is not None and not math.isnan(x)]
    if len(v) < 2:
        return float("nan") if not v else 0.0
    m = sum(v) / len(v)
    return math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1))


def weighted_mean(pairs):
    """Mean of per-trial means, each weighted by its count: the pooled mean over the trials' samples."""
    num = den = 0.0
    for value, weight in pairs:
        if weight and not math.isnan(value):
            num += value * weight
            den += weight
    return num / den if den else float("nan")


def pooled_metric(trials, metric, count_metric):
    return weighted_mean((t.metric(metric), t.metric(count_metric, 0)) for t in trials)


def pooled_compute_ms(trials, node):
    """Mean compute per invocation of a node over all trials (each trial's mean weighted by its invocations)."""
    return weighted_mean((t.compute_mean_ms(node), t.compute_count(node)) for t in trials)


def seeds_text(trials):
    """A compact list of the seeds (and goals) trials ran: '10000-10004 at (5,0); 10000-10004 at (4,2)'."""
    by_goal = {}
    for t in trials:
        by_goal.setdefault(t.goal or "graph's goal", []).append(t.seed)
    parts = []
    for goal, seeds in by_goal.items():
        parts.append(f"{ranges(sorted(set(seeds)))} at ({goal})")
    return "; ".join(parts)


def ranges(seeds):
    """Sorted seeds as runs: '10000-10009', '10000-10034 every 2nd' (the goals alternate), '10000,10005'."""
    out, i = [], 0
    while i < len(seeds):
        j = i
        step = seeds[i + 1] - seeds[i] if i + 1 < len(seeds) else 0
        if step in (1, 2):
            while j + 1 < len(seeds) and seeds[j + 1] - seeds[j] == step:
                j += 1
        if j - i >= 2 or (step == 1 and j > i):
            out.append(f"{seeds[i]}-{seeds[j]}" + (" every 2nd" if step == 2 else ""))
        else:
            j = i
            out.append(str(seeds[i]))
        i = j + 1
    return ",".join(out)


def fmt(x, digits=1):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    return f"{x:.{digits}f}"


def markdown_table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    for r in rows:
        lines.append("| " + " | ".join(str(c) for c in r) + " |")
    return "\n".join(lines)


def write_outputs(runner, title, notes, table, results):
    """table.md (title, the notes, the table, the failed runs, when, where and how long it ran) and results.json;
    returns the markdown. A sweep stopped by a signal (results["interrupted"], from header()) says so first."""
    if results.get("interrupted"):
        stopped = stopped_text(results["interrupted"], results["runs_finished"], results["runs_planned"])
        notes = [f"**Partial: {stopped}; the table and figures hold the finished runs only.**"] + notes
    ran = (f"Ran {results.get('started', '?')} at commit {results.get('git_commit', '?')}: "
           f"{fmt_duration(results.get('runtime_s', 0))} (min:s) on {results.get('ran_on', '?')}.")
    failed, out_dir = runner.failed_md(), runner.out_dir
    md = (f"# {title}\n\n" + "".join(f"{n}\n\n" for n in notes) + table + "\n\n" + (failed + "\n" if failed else "")
          + ran + "\n")
    with open(os.path.join(out_dir, "table.md"), "w") as f:
        f.write(md)
    with open(os.path.join(out_dir, "results.json"), "w") as f:
        json.dump(results, f, indent=1, default=_json_default, allow_nan=False)
    return md


def _json_default(o):
    raise TypeError(f"not JSON: {o!r}")


def clean_nan(o):
    """NaN is not JSON: None instead."""
    if isinstance(o, float):
        return None if math.isnan(o) or math.isinf(o) else o
    if isinstance(o, dict):
        return {k: clean_nan(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [clean_nan(v) for v in o]
    return o


def header(size, runner, extra=None):
    """The common part of an experiment's results.json."""
    info = {
        "experiment": runner.name, "size": size, "pushflow": relative_to_root(runner.pushflow),
        "git_commit": runner.commit, "host_cpus": os.cpu_count(),
        "started": time.strftime("%Y-%m-%d %H:%M:%S", time.localtime(runner.started_wall)),
        "runtime_s": round(time.monotonic() - runner.started, 1),
        "ran_on": runner.executor.description, "sweep": runner.record(),
    }
    if runner.stop.received:
        info.update(interrupted=runner.stop.signal_name, runs_planned=runner.runs_planned,
                    runs_finished=runner.runs_finished)
    if extra:
        info.update(extra)
    return info


def stopped_text(signal_name, finished, planned):
    return f"stopped by {signal_name} after {finished} of {planned} runs"


def git_commit():
    """The source tree's commit; "-" where the tools run installed."""
    try:
        return subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, stdout=subprocess.PIPE,
                              stderr=subprocess.DEVNULL, text=True).stdout.strip() or "-"
    except OSError:
        return "-"


def matplotlib_pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt
