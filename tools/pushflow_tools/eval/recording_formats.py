"""The recorders on the same streams of the vision loop: file size per minute of loop and what recording costs.

    tools/eval/recording_formats.py [--pushflow build/release/bin/pushflow] [--seeds 1,2,3] [--out DIR]

One push of graphs/push_vision.pbtxt per seed (SIM clock, so each run is the same push every time), run
  - without a recorder (the baseline, measured in the same run of this script);
  - with rosbag_recorder, as graphs/record_bag.pbtxt (ROS 1 bag, uncompressed: its default);
  - with mcap_recorder on the same streams (image, robot and box poses, robot state, prediction, estimate,
    commands), in each of its compressions.
Prints a Markdown table: file MB per minute of loop time, the recorder's write rate (mcap_recorder's own metric:
message megabytes per second of its process() and close(), which encode, compress and write), and the wall time
of the run against the baseline's. rosbag_recorder does not measure itself; its column is the run's wall time.
Exit 1 on bad arguments and when a run fails, naming it.
"""
import os
import re
import subprocess
import sys
import tempfile
import time

from pushflow_tools.cli import Parser

MCAP_STREAMS = {  # mcap_recorder port: the stream, as record_bag.pbtxt records them
    "image": "world.image", "robot_pose": "world.robot_pose", "object_pose": "world.object_pose_gt",
    "robot_state": "world.robot_state", "prediction": "predictor.object_pose", "estimate": "pnp.object_pose",
    "cmd_vel": "mppi.cmd_vel",
}


def mcap_graph(folder, compression):
    inputs = "\n".join(f'  input {{ port: "{p}" from: "{s}" }}' for p, s in MCAP_STREAMS.items())
    path = os.path.join(folder, f"record_mcap_{compression}.pbtxt")
    with open(path, "w") as f:
        f.write(f'extends: "{os.path.abspath("graphs/push_vision.pbtxt")}"\n'
                f'node {{ name: "record" plugin: "mcap_recorder" param {{ key: "compression" value: "{compression}" }}\n'
                f'{inputs}\n}}\n')
    return path


def run(pushflow, graph, sets, what):
    start = time.monotonic()
    r = subprocess.run([pushflow, "run", graph, *sum((["--set", s] for s in sets), [])], capture_output=True, text=True)
    wall = time.monotonic() - start
    if r.returncode != 0:
        sys.exit(f"recording_formats: {what} failed (exit {r.returncode}):\n{r.stderr[-2000:]}")
    return r.stdout + r.stderr, wall


def metric(text, name):
    m = re.search(rf"^\s*{re.escape(name)}\s+(\S+)$", text, re.M)
    return float(m.group(1)) if m else None


def main(argv=None):
    parser = Parser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--pushflow", default="build/release/bin/pushflow")
    parser.add_argument("--seeds", default="1,2,3", help="comma-separated seeds, one push each")
    parser.add_argument("--out", help="folder for the recordings (default: a temporary one, removed)")
    args = parser.parse_args(argv)
    seeds = [int(s) for s in args.seeds.split(",")]
    with tempfile.TemporaryDirectory() as tmp:
        out = args.out or tmp
        os.makedirs(out, exist_ok=True)
        rows = [("none (baseline)", "graphs/push_vision.pbtxt", None)]
        rows.append(("rosbag_recorder (bag, no compression)", "graphs/record_bag.pbtxt", "record_camera.bag_path"))
        for c in ("zstd", "lz4", "none"):
            rows.append((f"mcap_recorder ({c})", mcap_graph(tmp, c), "record.path"))
        print("| recorder | file MB per minute of loop | write rate, MB/s of messages | run wall time, s (sum of seeds) |")
        print("|---|---|---|---|")
        for name, graph, path_param in rows:
            size = loop_s = wall = 0.0
            rates = []
            for seed in seeds:
                sets = [f"executor.seed={seed}"]
                file = None
                if path_param:
                    file = os.path.join(out, f"{re.sub(r'[^a-z0-9]+', '_', name)}_{seed}")
                    sets.append(f"{path_param}={file}")
                    if "record_bag" in graph:  # every record_* node names the bag
                        sets += [f"record_{n}.bag_path={file}" for n in ("mocap", "prediction", "estimate", "cmd")]
                    if os.path.exists(file):
                        os.remove(file)
                text, seconds = run(args.pushflow, graph, sets, f"{name}, seed {seed}")
                wall += seconds
                m = re.search(r"after ([0-9.]+) ms of SIM time", text)
                loop_s += float(m.group(1)) / 1e3 if m else 0.0
                if file:
                    size += os.path.getsize(file) / 1e6
                rate = metric(text, "record.mcap_write_mb_per_s")
                if rate:
                    rates.append(rate)
            per_minute = f"{size / loop_s * 60:.0f}" if path_param and loop_s else "-"
            rate = f"{sum(rates) / len(rates):.0f}" if rates else "-"
            print(f"| {name} | {per_minute} | {rate} | {wall:.1f} |", flush=True)
        print(f"\n{len(seeds)} pushes (seeds {args.seeds}), {loop_s:.1f} s of loop time in all; "
              f"SIM clock, {os.cpu_count()} cores.")

