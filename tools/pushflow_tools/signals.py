"""SIGINT and SIGTERM stop a sweep as they stop `pushflow run --trials`: the runs under way get the signal (SIGKILL
10 s later, or at a second signal), no run starts, what finished is written, and the tool exits 128 + the signal's
number (130, 143)."""

import signal


class StopSignals:
    """Installs the handlers for the `with` block (even where a signal was inherited as ignored: a job a script puts
    in the background ignores SIGINT) and restores the previous ones after it. Called, it says what the runs under
    way should get: 0 (go on), the signal that came, or SIGKILL after a second one."""

    SIGNALS = {signal.SIGINT: "SIGINT", signal.SIGTERM: "SIGTERM"}

    def __init__(self):
        self.signum = 0
        self._count = 0
        self._previous = {}

    def __enter__(self):
        self._previous = {s: signal.signal(s, self._on_signal) for s in self.SIGNALS}
        return self

    def __exit__(self, *exc):
        for s, handler in self._previous.items():
            signal.signal(s, handler)
        return False

    def __call__(self):
        if self._count > 1:
            return signal.SIGKILL
        return self.signum

    @property
    def received(self):
        return self.signum != 0

    @property
    def signal_name(self):
        return self.SIGNALS.get(self.signum, "")

    @property
    def exit_code(self):
        return 128 + self.signum if self.signum else 0

    def _on_signal(self, signum, _frame):
        self._count += 1
        if not self.signum:
            self.signum = signum
