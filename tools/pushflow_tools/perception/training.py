"""What the two trainers share: the command line, the CPU training loop with progress, time budget, resumable
checkpoints and Ctrl-C, and the export of a model as the plugins load it (ONNX + model card + SHA-256)."""
import argparse
import math
import os
import shlex
import signal
import sys
import time

import numpy as np
import torch

from pushflow_tools.perception import cli, onnx_export

# Exit codes of the trainers.
EXIT_OK, EXIT_BAD_INPUT, EXIT_OUT_OF_TIME, EXIT_INTERRUPTED = 0, 1, 3, 130


def make_parser(prog, doc, default_name, default_widths, default_iterations, default_batch):
    p = cli.Parser(prog=prog, description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--dataset", required=True, action="append", metavar="DIR[:WEIGHT]",
                   help="BOP dataset folder (graphs/make_dataset.pbtxt); repeat it to train on a mix, each drawn "
                        "with its weight (default 1), e.g. --dataset data/sim:3 --dataset data/robot; the progress "
                        "validation uses the first one's test split")
    p.add_argument("--init", default="", metavar="MODEL",
                   help="start from a trained model's weights (its .onnx or .model.pbtxt, e.g. the shipped one) "
                        "instead of random ones: fine-tuning; --widths must be the model's")
    p.add_argument("--name", default=default_name, help="model name: <out-dir>/<name>.onnx, .model.pbtxt, .sha256")
    p.add_argument("--widths", default=default_widths, help="U-Net channel widths w0,w1,w2,w3")
    p.add_argument("--iterations", type=int, default=default_iterations)
    p.add_argument("--batch", type=int, default=default_batch)
    p.add_argument("--lr", type=float, default=1e-3, help="Adam learning rate (warm-up, cosine decay to 1%%)")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--threads", type=int, default=2, help="torch CPU threads")
    p.add_argument("--device", default="auto", choices=["auto", "cpu", "cuda"],
                   help="where to train: auto (the default) is a CUDA GPU when torch sees one, else the CPU; the "
                        "exported model runs on the CPU either way")
    p.add_argument("--max-views", type=int, default=0, help="use at most this many training views (0 = all)")
    p.add_argument("--val-views", type=int, default=200, help="test-split views for the progress validation")
    p.add_argument("--val-every", type=int, default=500, help="validate every this many iterations")
    p.add_argument("--checkpoint", default="", help="checkpoint file (default <out-dir>/../checkpoints/<name>.pt)")
    p.add_argument("--checkpoint-every", type=int, default=250)
    p.add_argument("--resume", action="store_true", help="continue from --checkpoint")
    p.add_argument("--minutes", type=float, default=0, help="stop after this wall time with a checkpoint (0 = none)")
    p.add_argument("--no-augment", action="store_true", help="train without the image augmentations")
    p.add_argument("--export-only", action="store_true",
                   help="export the model of --checkpoint as it is, without training (e.g. a run stopped early)")
    return p


def check_args(parser, args, argv):
    try:
        args.widths = tuple(int(w) for w in args.widths.split(","))
        assert len(args.widths) == 4 and all(w > 0 for w in args.widths)
    except (ValueError, AssertionError):
        parser.error("--widths must be four positive integers, e.g. 16,24,48,96")
    if args.iterations < 1 or args.batch < 1:
        parser.error("--iterations and --batch must be positive")
    args.datasets = []
    for text in args.dataset:
        folder, weight = text, 1.0
        if ":" in text and not os.path.isdir(text):
            folder, _, weight_text = text.rpartition(":")
            try:
                weight = float(weight_text)
                assert math.isfinite(weight) and weight > 0
            except (ValueError, AssertionError):
                parser.error(f"--dataset '{text}': the weight after ':' must be a positive number")
        if not os.path.isdir(folder):
            parser.error(f"--dataset '{folder}' is not a folder")
        args.datasets.append((folder, weight))
    args.dataset = args.datasets[0][0]
    if args.device == "cuda" and not torch.cuda.is_available():
        parser.error("--device cuda: torch sees no CUDA GPU (torch.cuda.is_available() is false)")
    args.device = torch.device("cuda" if args.device == "cuda" or (args.device == "auto" and torch.cuda.is_available())
                               else "cpu")
    if args.init:
        args.init = init_onnx(parser, args.init)
    if not args.checkpoint:
        args.checkpoint = os.path.join(os.path.dirname(os.path.abspath(args.out_dir)), "checkpoints",
                                       args.name + ".pt")
    args.command = " ".join([parser.prog] + [shlex.quote(a) for a in argv if a not in ("--resume", "--export-only")])
    if args.export_only:
        args.resume = True


def init_onnx(parser, path):
    """The ONNX file of --init: the path itself, or the onnx_file its model card names (relative to the card)."""
    if not os.path.isfile(path):
        parser.error(f"--init '{path}' is not a file")
    if not path.endswith(".pbtxt"):
        return path
    with open(path) as f:
        for line in f:
            key, _, value = line.partition(":")
            if key.strip() == "onnx_file":
                return os.path.join(os.path.dirname(os.path.abspath(path)), value.strip().strip('"'))
    parser.error(f"--init '{path}' is a model card without an onnx_file")


def init_model(args, model, images):
    """Loads --init into `model` (onnx_export.load_into, its BatchNorms set from `images`, a batch of training
    inputs), exiting with its message when the shapes differ."""
    if not args.init:
        return
    try:
        convolutions = onnx_export.load_into(model, args.init, images)
    except (ValueError, OSError) as e:
        raise SystemExit(f"{os.path.basename(sys.argv[0])}: --init: {e}")
    print(f"started from '{args.init}' ({convolutions} convolutions)", file=sys.stderr)


def to_input_tensor(images):
    """uint8 RGB images [N, H, W, 3] -> float NCHW in [0, 1], the networks' input."""
    return torch.from_numpy(np.stack(images)).permute(0, 3, 1, 2).float().div_(255.0)


def on_device(args, tensors):
    """The batch's tensors on the training device (the same tensors on the CPU); other values as they are."""
    return tuple(t.to(args.device) if isinstance(t, torch.Tensor) else t for t in tensors)


def learning_rate(args, iteration):
    warmup = min(100, args.iterations // 10)
    if iteration < warmup:
        return args.lr * (iteration + 1) / warmup
    progress = (iteration - warmup) / max(1, args.iterations - warmup)
    return args.lr * (0.01 + 0.99 * 0.5 * (1 + math.cos(math.pi * progress)))


class Trainer:
    """Runs `step(rng) -> (loss tensor, progress text)` for args.iterations with Adam, checkpointing the model, the
    optimizer, the numpy generator and `extra_state` (a dict of picklable values the step keeps, restored in place on
    resume). `validate() -> text` runs every args.val_every iterations."""

    def __init__(self, args, model, extra_state=None):
        self.args = args
        self.model = model.to(args.device)
        self.optimizer = torch.optim.Adam(model.parameters(), lr=args.lr)
        self.rng = np.random.default_rng(args.seed)
        self.extra_state = extra_state if extra_state is not None else {}
        self.iteration = 0
        self.seconds = 0.0
        torch.set_num_threads(args.threads)
        torch.manual_seed(args.seed)
        print(f"training on {args.device}" + (f" ({torch.cuda.get_device_name(args.device)})"
                                              if args.device.type == "cuda" else ""), file=sys.stderr)

    def resume(self):
        path = self.args.checkpoint
        if not os.path.exists(path):
            raise SystemExit(f"{os.path.basename(sys.argv[0])}: no checkpoint '{path}' to resume")
        state = torch.load(path, map_location=self.args.device)
        if tuple(state["widths"]) != self.args.widths:
            raise SystemExit(f"'{path}' is a {state['widths']} network, not {self.args.widths}")
        try:
            self.model.load_state_dict(state["model"])
        except RuntimeError as e:  # another head (e.g. another --code-bits): shapes differ
            raise SystemExit(f"'{path}' does not fit this network: {str(e).splitlines()[0]}")
        self.optimizer.load_state_dict(state["optimizer"])
        self.rng.bit_generator.state = state["rng"]
        self.extra_state.update(state["extra"])
        self.iteration, self.seconds = state["iteration"], state["seconds"]
        print(f"resumed '{path}' at iteration {self.iteration} ({self.seconds / 60:.1f} min trained)",
              file=sys.stderr)

    def save(self):
        path = self.args.checkpoint
        os.makedirs(os.path.dirname(path), exist_ok=True)
        torch.save({"model": self.model.state_dict(), "optimizer": self.optimizer.state_dict(),
                    "rng": self.rng.bit_generator.state, "extra": self.extra_state, "iteration": self.iteration,
                    "seconds": self.seconds, "widths": self.args.widths}, path + ".tmp")
        os.replace(path + ".tmp", path)

    def run(self, step, validate):
        """Returns EXIT_OK when all iterations ran, else the exit code (checkpoint written). With --export-only it
        returns EXIT_OK at once, the model as resumed."""
        args = self.args
        if args.export_only:
            self.model.eval()
            return EXIT_OK
        interrupted = []
        previous_handler = signal.signal(signal.SIGINT, lambda *_: interrupted.append(True))
        t0, start_iteration, seconds_before = time.time(), self.iteration, self.seconds
        self.model.train()
        try:
            while self.iteration < args.iterations:
                for group in self.optimizer.param_groups:
                    group["lr"] = learning_rate(args, self.iteration)
                loss, text = step(self.rng)
                self.optimizer.zero_grad()
                loss.backward()
                self.optimizer.step()
                self.iteration += 1
                elapsed = time.time() - t0
                self.seconds = seconds_before + elapsed
                if self.iteration % 25 == 0 or self.iteration == args.iterations:
                    rate = (self.iteration - start_iteration) / max(elapsed, 1e-9)
                    eta = (args.iterations - self.iteration) / max(rate, 1e-9)
                    print(f"it {self.iteration}/{args.iterations} loss {loss.item():.4f} {text} "
                          f"{rate * args.batch:.1f} samples/s, {self.seconds / 60:.1f} min, eta {eta / 60:.1f} min",
                          file=sys.stderr, flush=True)
                out_of_time = args.minutes > 0 and elapsed > 60 * args.minutes
                if self.iteration % args.checkpoint_every == 0 or interrupted or out_of_time:
                    self.save()
                if self.iteration % args.val_every == 0:
                    self.model.eval()
                    with torch.no_grad():
                        print("  validation: " + validate(), file=sys.stderr, flush=True)
                    self.model.train()
                if interrupted:
                    print(f"interrupted: checkpoint '{args.checkpoint}' at iteration {self.iteration}",
                          file=sys.stderr)
                    return EXIT_INTERRUPTED
                if out_of_time and self.iteration < args.iterations:
                    print(f"--minutes reached: checkpoint '{args.checkpoint}' at iteration {self.iteration}; "
                          "run the same command with --resume to continue", file=sys.stderr)
                    return EXIT_OUT_OF_TIME
        finally:
            signal.signal(signal.SIGINT, previous_handler)
        self.save()
        self.model.eval()
        return EXIT_OK


def _quoted(text):
    return '"' + str(text).replace("\\", "\\\\").replace('"', '\\"') + '"'


def export_model(args, model, input_height, input_width, card_fields, metrics, training_views, train_minutes):
    """Writes <out-dir>/<name>.onnx, .sha256 and .model.pbtxt (proto/pushflow/model_card.proto). `card_fields`: the
    card's scalar fields beyond name, file, checksum and training record; `metrics`: (key, value, note) tuples."""
    os.makedirs(args.out_dir, exist_ok=True)
    model.to("cpu")  # the product runs the model on the CPU
    onnx_path = os.path.join(args.out_dir, args.name + ".onnx")
    sha256 = onnx_export.export(model, onnx_path, input_height, input_width)
    with open(os.path.join(args.out_dir, args.name + ".sha256"), "w") as f:
        f.write(f"{sha256}  {args.name}.onnx\n")
    lines = [f"# pushflow model card, written by {args.command.split()[0]}",
             f"name: {_quoted(args.name)}", f"onnx_file: {_quoted(args.name + '.onnx')}",
             f"onnx_sha256: {_quoted(sha256)}"]
    for key, value in card_fields:
        lines.append(f"{key}: {_quoted(value) if isinstance(value, str) else value}")
    lines.append(f"training_config: {_quoted(args.command + f'  ({training_views} training views)')}")
    lines.append(f"train_minutes: {train_minutes:.1f}")
    for key, value, note in metrics:
        lines.append(f"metric {{ key: {_quoted(key)} value: {value:.6g} note: {_quoted(note)} }}")
    card = os.path.join(args.out_dir, args.name + ".model.pbtxt")
    with open(card, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"wrote {onnx_path} ({os.path.getsize(onnx_path) / 1e6:.2f} MB) and {card}")
    return card

