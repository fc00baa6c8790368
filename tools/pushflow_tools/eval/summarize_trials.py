"""Tables the pushing trials of `pushflow run GRAPH --trials N --trials-json FILE` runs, one row per goal.

    tools/eval/summarize_trials.py FILE.json [FILE.json ...] [--failures] [--pool]

A row gives the graph, the goal, the seeds, the success rate with its 95% Wilson interval (so two rows can be told
apart or not), how the failures ended (contact lost, timeout, other) and how many contacts were lost inside the
success radius, read from each trial's end text, then the mean final box-to-goal distance. --failures lists every
failed trial: its seed, the box's final distance and how it ended. --pool makes one row of the files of one graph
and goal (a run split into halves on two cores: seeds 4242.. and 4342..). A goal without trials (an interrupted run) gets
a row of dashes. Exit code 1 on bad arguments, and when a file cannot be read or is not a --trials-json file (no
'combinations' list, a trial without a seed, a world.success or final distance that is not a number), naming the file
and the trial.
"""
import json
import math
import re
import sys

from pushflow_tools.cli import Parser


def wilson(successes, n, z=1.96):
    """The 95% Wilson score interval of a success rate, in percent."""
    if n == 0:
        return 0.0, 0.0
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return 100 * (centre - half), 100 * (centre + half)


def ending(trial):
    """How a trial ended, from its end text: 'success', 'contact lost', 'timeout' or 'other'."""
    end = str(trial.get("end", ""))
    for kind in ("success", "contact lost", "timeout"):
        if f"trial 0 {kind}" in end or f": {kind}" in end:
            return kind
    return "other"


def radius_of(trial):
    """The success radius the world printed in its end text, m (1 m when it did not say)."""
    found = re.search(r"success radius ([0-9.]+) m", str(trial.get("end", "")))
    return float(found.group(1)) if found else 1.0


class BadTrials(ValueError):
    """A --trials-json file that is not one: what is wrong and where."""


def number(trial, key, where):
    """The trial's figure `key` (None when it has none), refused unless it is a number."""
    value = trial.get(key)
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise BadTrials(f"{where}: {key} is {json.dumps(value)}, not a number")
    return value


def read_combinations(path):
    """The combinations of a --trials-json file, each trial's figures checked."""
    with open(path) as f:
        run = json.load(f)
    if not isinstance(run, dict) or not isinstance(run.get("combinations"), list):
        raise BadTrials("not a --trials-json file of pushflow run: no 'combinations' list")
    for c, combo in enumerate(run["combinations"]):
        if not isinstance(combo, dict) or not isinstance(combo.get("trials"), list):
            raise BadTrials(f"combination {c + 1}: no 'trials' list")
        for i, t in enumerate(combo["trials"]):
            where = f"combination {c + 1} ({combo.get('sweep', '')}), trial {i + 1}"
            if not isinstance(t, dict) or not isinstance(t.get("seed"), int) or isinstance(t.get("seed"), bool):
                raise BadTrials(f"{where}: no integer seed")
            where += f" (seed {t['seed']})"
            number(t, "world.success", where)
            number(t, "world.final_goal_distance_m", where)
    return run.get("graph", path), run["combinations"]


def pooled(runs):
    """The runs of one graph as one: the trials of each sweep combination together, in the files' order."""
    by_graph = {}
    for graph, combinations in runs:
        sweeps = by_graph.setdefault(graph, {})
        for combo in combinations:
            sweeps.setdefault(str(combo.get("sweep", "")), []).extend(combo["trials"])
    return [(graph, [{"sweep": sweep, "trials": trials} for sweep, trials in sweeps.items()])
            for graph, sweeps in by_graph.items()]


def main(argv=None):
    parser = Parser(description=__doc__.split("\n\n")[0])
    parser.add_argument("files", nargs="+", help="--trials-json files of pushflow run")
    parser.add_argument("--failures", action="store_true", help="list every failed trial")
    parser.add_argument("--pool", action="store_true", help="one row per graph and goal over all the files")
    args = parser.parse_args(argv)
    runs = []
    for path in args.files:
        try:
            runs.append(read_combinations(path))
        except (OSError, ValueError) as e:  # BadTrials and json's errors are ValueErrors
            print(f"summarize_trials: {path}: {e}", file=sys.stderr)
            return 1
    if args.pool:
        runs = pooled(runs)
    print("| graph | goal | seeds | trials | success | 95% interval | contact lost | timeout | other "
          "| lost inside the radius | mean final distance |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    failures = []
    for graph, combinations in runs:
        for combo in combinations:
            trials = combo["trials"]
            seeds = [t["seed"] for t in trials]
            sweep = str(combo.get("sweep", ""))
            goal = re.search(r"world\.goal=([^ ]+)", sweep)
            goal = f"({goal.group(1).replace(',', ', ')})" if goal else sweep
            name = f"`{str(graph).split('/')[-1]}`"
            if not trials:
                print(f"| {name} | {goal} | - | 0 | - | - | - | - | - | - | - |")
                continue
            ends = [ending(t) for t in trials]
            ok = sum(t.get("world.success", 0) == 1 for t in trials)
            low, high = wilson(ok, len(trials))
            lost_inside = sum(e == "contact lost" and t.get("world.final_goal_distance_m", 1e9) <= radius_of(t)
                              for t, e in zip(trials, ends))
            distances = [t["world.final_goal_distance_m"] for t in trials if "world.final_goal_distance_m" in t]
            mean = sum(distances) / len(distances) if distances else float("nan")
            print(f"| {name} | {goal} | {min(seeds)}..{max(seeds)} | {len(trials)} "
                  f"| {100 * ok / len(trials):.1f}% | {low:.1f}-{high:.1f}% | {ends.count('contact lost')} "
                  f"| {ends.count('timeout')} | {ends.count('other')} | {lost_inside} | {mean:.3f} m |")
            failures += [(goal, t) for t in trials if t.get("world.success", 0) != 1]
    if args.failures:
        for goal, t in failures:
            print(f"  {goal} seed {t['seed']}: {t.get('world.final_goal_distance_m', float('nan')):.3f} m, "
                  f"{t.get('end', '')}")
    return 0

