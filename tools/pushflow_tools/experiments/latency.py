"""Latency profile of the vision loop: one push of graphs/push_vision.pbtxt in the WALL clock (real time, camera at
15 Hz), with the profiler's table, its JSON, a Chrome trace (chrome://tracing, ui.perfetto.dev) and a bar chart of
every node's compute time (p50 and p99) and of the end-to-end latencies the graph's profiler section names.
"""

import json
import os

from .. import report as c
from ..runs import Trial
from . import REPORT_SEED

GRAPH = "graphs/push_vision.pbtxt"
SEED, GOAL = REPORT_SEED, "5,0"


def describe(size):
    return "one push in the WALL clock" + (" (cut at 3 s)" if size == "tiny" else "")


def run(runner, size, tiny=False):
    out = runner.out_dir
    trace = os.path.join(out, "trace.json")
    t = Trial(label=f"push_vision WALL goal={GOAL} seed={SEED}", graph=GRAPH, seed=SEED, goal=GOAL,
              sets=["executor.clock=WALL"], extra_args=["--trace", trace] + (["--duration", "3"] if tiny else []),
              keep_stdout=True)
    runner.run([t])
    with open(os.path.join(out, "profile_table.txt"), "w") as f:
        f.write(t.stdout)
    with open(os.path.join(out, "profile.json"), "w") as f:
        json.dump(t.profile, f, indent=1)
    nodes = []
    for name, n in t.nodes.items():
        h = n["compute"]
        if not h.get("count"):
            continue
        nodes.append({"node": name, "plugin": n["plugin"], "invocations": h["count"],
                      **{k: h.get(f"{k}_ns", 0) * 1e-6 for k in ("mean", "p50", "p90", "p99", "max")}})
    latencies = [{"from": l["from"], "to": l["to"], "count": l["latency"].get("count", 0),
                  **{k: l["latency"].get(f"{k}_ns", 0) * 1e-6 for k in ("mean", "p50", "p90", "p99", "max")}}
                 for l in t.latency]
    seeds = c.seeds_text([t])
    rows = [[n["node"], n["plugin"], n["invocations"]] +
            [c.fmt(n[k], 3) for k in ("mean", "p50", "p90", "p99", "max")] + [seeds] for n in nodes]
    rows += [[f"{l['from']} -> {l['to']} (end to end)", "latency", l["count"]] +
             [c.fmt(l[k], 3) for k in ("mean", "p50", "p90", "p99", "max")] + [seeds] for l in latencies]
    fig = bar_chart(out, nodes, latencies) if nodes or latencies else None  # none when a signal stopped the run
    notes = [
        f"Size: {describe(size)}, seed {SEED}, goal ({GOAL}): `{t.replay_command()} --profile P.json --trace T.json`. "
        "WALL clock: the graph runs in real time, so the latencies include queueing on this machine's 2 cores "
        "(shared with whatever else ran). Per-node rows: compute time per invocation; end-to-end rows: from the "
        "camera/pose stamp at `world` to the output of the named node.",
        f"End of run: {t.end_reason}. Files: profile.json (the profiler's JSON), trace.json (Chrome trace), "
        "profile_table.txt (the profiler's table as pushflow printed it).",
        "Thesis (real robot, GPU): CNN 84 ms, RANSAC/PnP 150 iterations 34 ms, pose estimator at 7.5-8.5 Hz.",
    ]
    md = c.write_outputs(runner, "Latency profile of the vision loop", notes,
                         c.markdown_table(["node", "plugin", "invocations", "mean (ms)", "p50 (ms)", "p90 (ms)",
                                           "p99 (ms)", "max (ms)", "seeds (goal)"], rows),
                         c.clean_nan({**c.header(size, runner, {"graph": GRAPH, "clock": "WALL"}), "nodes": nodes,
                                      "latency": latencies, "end_reason": t.end_reason,
                                      "figures": [fig] if fig else [],
                                      "command": t.replay_command()}))
    print(t.stdout)
    return md


def bar_chart(out_dir, nodes, latencies):
    plt = c.matplotlib_pyplot()
    labels = [n["node"] for n in nodes] + [f"{l['from']}->{l['to']}" for l in latencies]
    p50 = [n["p50"] for n in nodes] + [l["p50"] for l in latencies]
    p99 = [n["p99"] for n in nodes] + [l["p99"] for l in latencies]
    fig, ax = plt.subplots(figsize=(8, 0.38 * len(labels) + 1.2))
    y = list(range(len(labels)))
    floor = 1e-3
    ax.barh([v - 0.2 for v in y], [max(v, floor) for v in p50], height=0.4, color="#4a90d9", label="p50")
    ax.barh([v + 0.2 for v in y], [max(v, floor) for v in p99], height=0.4, color="#e07b39", label="p99")
    ax.set_yticks(y)
    ax.set_yticklabels(labels, fontsize=8)
    ax.invert_yaxis()
    ax.set_xscale("log")
    ax.set_xlabel("ms (log scale): node compute per invocation; end-to-end latency (last rows)")
    ax.axhline(len(nodes) - 0.5, color="grey", lw=0.8)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, axis="x")
    ax.set_title("vision loop, WALL clock: per-node compute and end-to-end latency", fontsize=10)
    fig.tight_layout()
    path = os.path.join(out_dir, "latency_nodes.png")
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return os.path.basename(path)
