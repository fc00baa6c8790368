"""The command line conventions every tool of the package shares: a bad command line exits 1 (argparse's own is
2), with the usage and the error on stderr; ranged numbers are checked where they are parsed."""

import argparse
import math
import sys

# Exit codes; a stop by SIGINT or SIGTERM exits 128 + its number (130, 143), as pushflow does.
EXIT_OK, EXIT_USAGE, EXIT_RUN_FAILED = 0, 1, 3


class Parser(argparse.ArgumentParser):
    def error(self, message):
        self.print_usage(sys.stderr)
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        sys.exit(EXIT_USAGE)


def number(parse, low, high=None, above=False):
    """An argparse type: a finite int or float (parse) of at least low (above low, with above) and at most high; a
    value out of range is an error that names the option."""
    kind = "a whole number" if parse is int else "a finite number"
    wanted = f"{kind} in {low}..{high}" if high is not None else f"{kind} {'>' if above else '>='} {low}"

    def check(text):
        try:
            value = parse(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"'{text}' is not {kind}") from None
        if not math.isfinite(value) or value < low or (above and value == low) or (high is not None and value > high):
            raise argparse.ArgumentTypeError(f"'{text}' is not {wanted}")
        return value
    return check
