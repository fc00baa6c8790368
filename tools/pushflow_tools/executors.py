"""Where a sweep's runs execute, chosen on the command line:

  --executor local [--jobs N]    processes on this machine, N at a time (default 1)
  --executor dask [--workers N]  a Dask distributed LocalCluster of N one-thread workers on 127.0.0.1
  --executor dask --scheduler-file F | --scheduler ADDRESS
                                 a running Dask cluster, whose workers have pushflow installed at the same prefix
                                 (and, for experiments that write pictures, the output folder on a shared
                                 filesystem)

Either way a run is one pushflow process (runs.execute) and its result comes back to this process, which writes it.
An executor's run() yields (key, result, attempts) as runs end, in any order; the results do not depend on it.
"""

import concurrent.futures
import logging
import os
import signal
import uuid
from concurrent.futures import ThreadPoolExecutor

from . import runs
from .cli import number

EXECUTORS = ("local", "dask")


def add_arguments(parser):
    g = parser.add_argument_group("where the runs execute")
    g.add_argument("--executor", choices=EXECUTORS, default="local",
                   help="local: processes on this machine (default); dask: Dask distributed")
    g.add_argument("--jobs", type=number(int, 1), default=None, metavar="N",
                   help="local: runs at once (default 1; at most the CPUs here)")
    g.add_argument("--workers", type=number(int, 1), default=None, metavar="N",
                   help="dask: workers of the LocalCluster started when no scheduler is given (default: the CPUs)")
    g.add_argument("--scheduler-file", metavar="F", help="dask: the scheduler file of a running cluster")
    g.add_argument("--scheduler", metavar="ADDRESS", help="dask: a running scheduler, e.g. tcp://10.0.0.5:8786")


def check_arguments(args, parser):
    """Refuses combinations that mean nothing (parser.error: exit 1)."""
    if args.executor == "local":
        for flag, value in (("--workers", args.workers), ("--scheduler-file", args.scheduler_file),
                            ("--scheduler", args.scheduler)):
            if value is not None:
                parser.error(f"argument {flag}: only with --executor dask")
    else:
        if args.jobs is not None:
            parser.error("argument --jobs: only with --executor local (dask: --workers)")
        if args.scheduler_file and args.scheduler:
            parser.error("argument --scheduler: give --scheduler-file or --scheduler, not both")
        if args.workers is not None and (args.scheduler_file or args.scheduler):
            parser.error("argument --workers: a running cluster has its own workers (it is for the LocalCluster)")
        if args.scheduler_file and not os.path.isfile(args.scheduler_file):
            parser.error(f"argument --scheduler-file: {args.scheduler_file} does not exist")
        try:
            import distributed  # noqa: F401
        except ImportError:
            parser.error("--executor dask needs Dask distributed: apt-get install python3-distributed (make deps)")


def from_arguments(args, log):
    if args.executor == "local":
        return LocalExecutor(args.jobs or 1, log)
    return DaskExecutor(args.workers, args.scheduler_file, args.scheduler, log)


def cpus():
    return len(os.sched_getaffinity(0))


class LocalExecutor:
    def __init__(self, jobs, log):
        if jobs > cpus():
            print(f"--jobs {jobs} is more than the {cpus()} CPUs here: running {cpus()} at a time (runs that share "
                  "a core run slower)", file=log)
            jobs = cpus()
        self.jobs = jobs
        self.description = f"local, {jobs} process{'es' if jobs > 1 else ''} at a time"
        self.record = {"executor": "local", "jobs": jobs}

    def run(self, specs, stop):
        """specs: [(key, spec)]. A stop ends the runs under way (execute() sees it) and starts no other; so does an
        error of the caller (or its closing this generator early), with SIGKILL."""
        pool = ThreadPoolExecutor(max_workers=self.jobs)
        aborted = []

        def stop_or_abort():
            return signal.SIGKILL if aborted else stop()
        try:
            futures = {pool.submit(runs.execute, spec, stop_or_abort): key for key, spec in specs}
            pending = set(futures)
            while pending:
                done, pending = concurrent.futures.wait(pending, timeout=0.2, return_when="FIRST_COMPLETED")
                for f in done:
                    try:
                        yield futures[f], f.result(), 1
                    except Exception as e:  # noqa: BLE001 (a run that could not start: named, the sweep goes on)
                        yield futures[f], e, 1
        except BaseException:  # GeneratorExit included
            aborted.append(True)
            raise
        finally:
            pool.shutdown(wait=True, cancel_futures=True)

    def close(self):
        pass


class DaskExecutor:
    def __init__(self, workers, scheduler_file, address, log):
        import cloudpickle
        from distributed import Client, LocalCluster
        # The task is this package's runs.execute, sent by value: the workers need pushflow, not this package.
        cloudpickle.register_pickle_by_value(runs)
        self.cluster = None
        if scheduler_file or address:
            self.client = Client(scheduler_file=scheduler_file) if scheduler_file else Client(address)
            self.description = f"dask, the cluster at {self.client.scheduler.address}"
        else:
            workers = workers or cpus()
            self.cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                                        dashboard_address=None, silence_logs=logging.ERROR)
            self.client = Client(self.cluster)
            self.description = f"dask, a LocalCluster of {workers} worker{'s' if workers > 1 else ''}"
        n = len(self.client.scheduler_info()["workers"])
        self.record = {"executor": "dask", "workers": n, "scheduler": self.client.scheduler.address,
                       "local_cluster": self.cluster is not None}
        print(f"dask: {n} worker(s) at {self.client.scheduler.address}", file=log, flush=True)

    def run(self, specs, stop):
        """As LocalExecutor.run. A worker lost under a run makes the scheduler run it elsewhere (up to its
        allowed-failures, then KilledWorker); attempts counts the starts."""
        from distributed import KilledWorker, TimeoutError, wait
        sweep = uuid.uuid4().hex[:8]
        futures = {self.client.submit(runs.execute_on_dask_worker, spec, key=f"pushflow-run-{key}-{sweep}",
                                      pure=False): key for key, spec in specs}
        pending = set(futures)
        try:
            while pending and not stop():
                try:
                    done = wait(list(pending), timeout=0.2, return_when="FIRST_COMPLETED").done
                except TimeoutError:
                    continue
                pending -= done
                for f in done:
                    attempts = self._starts(f.key)
                    try:
                        result = f.result()
                    except KilledWorker as e:
                        result = RuntimeError(f"lost with its worker {attempts} times: {e}")
                    except Exception as e:  # noqa: BLE001
                        result = e
                    f.release()
                    yield futures[f], result, attempts
        finally:
            if pending:
                self.client.cancel(list(pending))

    def _starts(self, key):
        """How often the task started: 1, unless the scheduler counts workers lost while it was theirs (it counts a
        task a lost worker only held in its queue too); then the starts the workers logged."""
        def suspicious(dask_scheduler, key=key):
            ts = dask_scheduler.tasks.get(key)
            return ts.suspicious if ts is not None else 0
        if not self.client.run_on_scheduler(suspicious):
            return 1
        events = self.client.get_events(runs.DASK_START_TOPIC)
        return max(1, sum(1 for _, msg in events if msg.get("key") == key))

    def close(self):
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()
