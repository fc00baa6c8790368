"""What the package's tests share: where the entry scripts and the test double are, reading the processes the test
double left, finding the processes a test started, waiting for them, and the test double's run that does not end
(the test double imports this module from its own folder)."""

import os
import signal
import subprocess
import time

TESTS = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.dirname(os.path.dirname(TESTS))
EXPERIMENT = os.path.join(TOOLS, "experiments", "experiment.py")
SOAK = os.path.join(TOOLS, "soak", "soak.py")
DOUBLE = os.path.join(TESTS, "pushflow_test_double.py")


def read(path):
    with open(path) as f:
        return f.read()


def alive(pid):
    """Whether the process runs (a zombie, dead but not yet reaped, does not)."""
    try:
        return read(f"/proc/{pid}/stat").rsplit(")", 1)[1].split()[0] != "Z"
    except (FileNotFoundError, ProcessLookupError):
        return False


def processes_with_env(entry):
    """The live processes (other than this one) whose environment holds `entry` ("NAME=VALUE"): with a value only
    one test uses, everything that test started, however deep (runs, their children, Dask's workers)."""
    found, want = [], entry.encode()
    for name in os.listdir("/proc"):
        if not name.isdigit() or int(name) == os.getpid():
            continue
        try:
            with open(f"/proc/{name}/environ", "rb") as f:
                env = f.read().split(b"\0")
        except OSError:  # gone, or not ours
            continue
        if want in env and alive(int(name)):
            found.append(int(name))
    return found


def parent_pid(pid):
    return int(read(f"/proc/{pid}/stat").rsplit(")", 1)[1].split()[1])


def wait_for(predicate, timeout_s=20.0):
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(0.05)
    return False


def signal_when(command, env, ready, sig, preexec_fn=None):
    """Starts `command`, sends it `sig` once ready() is true (within 20 s) and returns (exit code, stderr); None for
    the exit code when ready() never came true."""
    proc = subprocess.Popen(command, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=preexec_fn)
    try:
        if not wait_for(ready):
            return None, ""
        proc.send_signal(sig)
        _, stderr = proc.communicate(timeout=30)
    finally:
        proc.kill()
        proc.communicate()
    return proc.returncode, stderr


def ignore_sigint():
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def hang(state):
    """A test double's run that does not end: it starts a child that ignores SIGINT and SIGTERM (and holds none of
    the run's output pipes), writes "PID CHILD_PID" to hanging.PID in the folder `state` and sleeps; SIGINT or
    SIGTERM ends the run (not its child) with 128 + the signal's number, as pushflow exits."""
    for s in (signal.SIGINT, signal.SIGTERM):
        signal.signal(s, lambda sig, _: os._exit(128 + sig))

    def ignore_stop_signals():
        for s in (signal.SIGINT, signal.SIGTERM):
            signal.signal(s, signal.SIG_IGN)
    child = subprocess.Popen(["sleep", "60"], preexec_fn=ignore_stop_signals, stdin=subprocess.DEVNULL,
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(os.path.join(state, f"hanging.{os.getpid()}"), "w") as f:
        f.write(f"{os.getpid()} {child.pid}\n")
    time.sleep(60)
