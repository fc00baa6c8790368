"""What the command lines of tools/train_perception share (make_training_data.py, evaluate.py, the trainers,
reproduce.py): the exit codes of tools/train_perception
(README) and an argparse parser whose errors exit 1, bad arguments, as every tool of the repository's does (argparse's
own 2 means a step failed here)."""
import argparse
import sys

EXIT_OK, EXIT_BAD_INPUT, EXIT_STEP_FAILED, EXIT_INTERRUPTED = 0, 1, 2, 130


class Parser(argparse.ArgumentParser):
    def error(self, message):
        self.print_usage(sys.stderr)
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        sys.exit(EXIT_BAD_INPUT)


def positive_int(text):
    """An argparse type: a whole number >= 1 (argparse names the option in the error)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a whole number") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"'{text}' is not a whole number >= 1")
    return value
