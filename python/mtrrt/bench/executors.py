"""Where a bench's runs execute: an executor hands tasks to workers and yields each
task's outcome as it finishes, in any order.

* ``local`` (the default): worker processes on this machine, ``spawn``-ed (safe with
  the Rust core's threads), each running one task at a time.
* ``dask``: Dask distributed (the ``mtrrt[dask]`` extra). Without a scheduler address it
  starts a ``LocalCluster`` here (``workers`` processes of one thread each); with one it
  joins that cluster (``dask scheduler`` / ``dask worker``, Kubernetes, SLURM, SSH...).
  ``distributed`` is imported only when this executor is made.

Workers only compute and return results; the caller (the driver) writes everything.

A worker that dies. A task whose worker process dies (killed, out of memory, a crash
in native code) is *retried* on a live worker, as Dask does; one whose workers died
more than ``allowed_failures`` times (Dask's ``distributed.scheduler.allowed-failures``,
3 by default, and the same number for ``local``) yields a :class:`Failure` and the rest
go on. A run is deterministic, so a retry gives the result the first attempt would
have: a death from outside (a killed or pre-empted worker) costs nothing, and a run
that kills every worker it touches ends as a failure after ``allowed_failures + 1``
deaths instead of hanging. A task yields exactly once: a result is never lost or
doubled. Dask blames every task *assigned* to a worker that dies, queued or running,
so the ``LocalCluster`` is started with ``worker-saturation`` 1.0 (one task per
thread); start a shared cluster's scheduler the same way (see the README).

Dask spends a few milliseconds of scheduler time per task, as long as a short run, so
its tasks carry batches of up to 8 runs while there are plenty (8 tasks per worker
thread remain). A batch whose workers died too often is split: each of its runs is
retried alone with the full allowance, so only a run that kills workers by itself
ends as a failure.
"""

from __future__ import annotations

import multiprocessing
import os
import pickle
import signal
import traceback
from abc import ABC, abstractmethod
from collections import deque
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from multiprocessing.connection import wait
from typing import Any, Self, TypeVar

__all__ = [
    "ALLOWED_FAILURES",
    "EXECUTORS",
    "DaskExecutor",
    "DaskMissing",
    "Executor",
    "ExecutorError",
    "Failure",
    "LocalExecutor",
    "default_workers",
    "make_executor",
]

T = TypeVar("T")
R = TypeVar("R")

EXECUTORS = ("local", "dask")
# Deaths a task survives before it fails: Dask's default for allowed-failures.
ALLOWED_FAILURES = 3
DASK_INSTALL = 'pip install "mtrrt[dask]"'


class ExecutorError(RuntimeError):
    """The executor cannot start or lost its workers' scheduler; finished runs are kept."""


class DaskMissing(ExecutorError):
    """``--executor dask`` without Dask distributed installed."""


@dataclass(frozen=True)
class Failure:
    """A task that gave no result, and why: its workers died more often than allowed
    (``died``), or it could not run at all (it raised, or a worker could not load it)."""

    reason: str
    died: bool = True


def default_workers() -> int:
    """The cores this process may run on."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not Linux
        return max(1, os.cpu_count() or 1)


class Executor(ABC):
    """Runs ``fn(item)`` for every item on its workers; a context manager."""

    name: str = ""

    @abstractmethod
    def map_unordered(
        self, fn: Callable[[T], R], items: Sequence[T], *, note: Callable[[str], None] | None = None
    ) -> Iterator[tuple[T, R | Failure]]:
        """Yield ``(item, fn(item))`` for each item as it finishes, or ``(item, Failure)``.

        ``fn`` and the items are pickled to the workers, so ``fn`` must be importable
        there (a module-level function, or a ``functools.partial`` of one). ``note`` is
        told of worker deaths and retries. Closing the iterator early abandons the rest.
        """

    @abstractmethod
    def describe(self) -> str:
        """One line for the user: where the runs go."""

    def missing_files(self, paths: Sequence[str]) -> dict[str, list[str]]:
        """Which of ``paths`` each worker cannot see, by worker (empty: all there).
        Local workers share this machine's files."""
        return {}

    def close(self) -> None:  # noqa: B027  (nothing to release by default)
        """Stop the workers this executor started."""

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


# -- local: processes on this machine -------------------------------------------------


def _worker_main(conn: Any) -> None:
    """A local worker: receive a pickled (fn, item), send back ("ok", result) or ("error", text)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the driver handles Ctrl-C
    while True:
        try:
            data = conn.recv_bytes()
        except (EOFError, OSError):
            return
        if not data:
            return
        try:
            fn, item = pickle.loads(data)
            reply: tuple[str, Any] = ("ok", fn(item))
        except (KeyboardInterrupt, SystemExit):
            raise
        except BaseException:  # noqa: BLE001  (reported to the driver, the worker goes on)
            reply = ("error", traceback.format_exc().strip())
        try:
            out = pickle.dumps(reply, protocol=pickle.HIGHEST_PROTOCOL)
        except Exception as exc:  # noqa: BLE001
            out = pickle.dumps(("error", f"the result could not be pickled: {exc!r}"))
        conn.send_bytes(out)


@dataclass
class _Proc:
    process: Any  # multiprocessing.Process
    conn: Any  # the driver's end of the pipe


def _exit_text(code: int | None) -> str:
    if code is None:
        return "exit status unknown"
    if code < 0:
        try:
            return f"killed by {signal.Signals(-code).name}"
        except ValueError:
            return f"killed by signal {-code}"
    return f"exit status {code}"


class LocalExecutor(Executor):
    """``workers`` spawned processes on this machine, started on first use and kept
    (with what they cached) until :meth:`close`; one task at a time each, so a death
    is charged to exactly the task its worker was running."""

    name = "local"

    def __init__(self, workers: int | None = None, *, allowed_failures: int = ALLOWED_FAILURES) -> None:
        self.workers = default_workers() if workers is None else max(1, int(workers))
        self.allowed_failures = max(0, int(allowed_failures))
        self.deaths = 0  # worker processes that died under a task, over this executor's life
        self._ctx = multiprocessing.get_context("spawn")
        self._procs: list[_Proc] = []

    def describe(self) -> str:
        return f"local: {self.workers} worker process{'es' if self.workers != 1 else ''}"

    def pids(self) -> list[int]:
        """Process ids of the live workers (for tests and the curious)."""
        return [p.process.pid for p in self._procs if p.process.is_alive()]

    def _spawn(self) -> _Proc:
        parent, child = self._ctx.Pipe(duplex=True)
        process = self._ctx.Process(target=_worker_main, args=(child,), daemon=True, name="mtrrt-bench-worker")
        process.start()
        child.close()
        proc = _Proc(process, parent)
        self._procs.append(proc)
        return proc

    def _discard(self, proc: _Proc, *, kill: bool) -> int | None:
        if proc in self._procs:
            self._procs.remove(proc)
        if kill and proc.process.is_alive():
            proc.process.kill()
        proc.process.join(5.0)
        proc.conn.close()
        return proc.process.exitcode

    def map_unordered(
        self, fn: Callable[[T], R], items: Sequence[T], *, note: Callable[[str], None] | None = None
    ) -> Iterator[tuple[T, R | Failure]]:
        pending: deque[tuple[T, int]] = deque((item, 0) for item in items)  # (item, deaths so far)
        size = min(self.workers, len(pending))
        idle = [p for p in self._procs if p.process.is_alive()]
        busy: dict[int, tuple[_Proc, T, int]] = {}  # id(proc) -> (proc, item, deaths)
        done: deque[tuple[T, R | Failure]] = deque()
        try:
            while pending or busy or done:
                # Hand out work before handing back results, so no worker waits on the driver.
                while pending and (idle or len(busy) + len(idle) < size):
                    proc = idle.pop() if idle else self._spawn()
                    item, deaths = pending.popleft()
                    try:
                        proc.conn.send_bytes(pickle.dumps((fn, item), protocol=pickle.HIGHEST_PROTOCOL))
                    except OSError:  # it died while idle: no task is charged
                        self._discard(proc, kill=True)
                        pending.appendleft((item, deaths))
                        continue
                    busy[id(proc)] = (proc, item, deaths)
                if done:
                    yield done.popleft()
                    continue
                ready = set(wait([w for p, _, _ in busy.values() for w in (p.conn, p.process.sentinel)]))
                for key, (proc, item, deaths) in list(busy.items()):
                    if proc.conn not in ready and proc.process.sentinel not in ready:
                        continue
                    del busy[key]
                    try:
                        if not proc.conn.poll():
                            raise EOFError
                        kind, payload = pickle.loads(proc.conn.recv_bytes())
                    except (EOFError, OSError, pickle.UnpicklingError):
                        code = self._discard(proc, kill=True)
                        self.deaths += 1
                        deaths += 1
                        why = f"its worker process died {deaths} time{'s' if deaths > 1 else ''} ({_exit_text(code)})"
                        if deaths > self.allowed_failures:
                            done.append((item, Failure(why)))
                        else:
                            if note is not None:
                                note(f"a worker process died ({_exit_text(code)}); its run is retried ({why})")
                            pending.appendleft((item, deaths))
                        continue
                    idle.append(proc)
                    done.append((item, payload if kind == "ok" else Failure(str(payload), died=False)))
        finally:
            for proc, _, _ in busy.values():  # abandoned mid-task: their results must not leak
                self._discard(proc, kill=True)

    def close(self) -> None:
        for proc in self._procs:
            try:
                proc.conn.send_bytes(b"")
            except OSError:
                pass
        for proc in list(self._procs):
            proc.process.join(2.0)
            self._discard(proc, kill=True)
        self._procs.clear()


# -- dask: a Dask distributed cluster --------------------------------------------------


def _import_distributed() -> Any:
    try:
        import distributed
    except ImportError as exc:
        raise DaskMissing(
            f"--executor dask needs Dask distributed, which is not installed ({exc}); install it with `{DASK_INSTALL}`"
        ) from exc
    return distributed


def _mtrrt_version() -> str | None:
    try:
        from importlib.metadata import version

        return version("mtrrt")
    except Exception:  # noqa: BLE001  (a source checkout without metadata)
        return None


@dataclass(frozen=True)
class _Done:
    """A task's return values, wrapped: what was gathered is then results or an error, unmistakably."""

    value: list[Any]


def _run_batch(fn: Callable[[Any], Any], batch: list[Any]) -> _Done:
    """The Dask task: ``fn`` of each item of a batch."""
    return _Done([fn(item) for item in batch])


def _missing_files(paths: list[str]) -> list[str]:
    """Run on a worker: the paths it does not have."""
    return [p for p in paths if not os.path.exists(p)]


def _scheduler_settings(dask_scheduler: Any) -> tuple[float, int]:
    """Run on the scheduler: its worker saturation and allowed failures."""
    return float(dask_scheduler.WORKER_SATURATION), int(dask_scheduler.allowed_failures)


class DaskExecutor(Executor):
    """Tasks on a Dask cluster: a ``LocalCluster`` of ``workers`` single-threaded
    processes started here, or the cluster whose scheduler is at ``scheduler``."""

    name = "dask"

    def __init__(
        self,
        workers: int | None = None,
        scheduler: str | None = None,
        *,
        connect_timeout: float = 30.0,
        worker_timeout: float = 120.0,
        batch: int | None = None,
    ) -> None:
        distributed = _import_distributed()
        import dask

        self.batch = batch  # items per Dask task; None: chosen per call (see _batch_size)
        self.scheduler = scheduler
        self.cluster: Any = None
        self.warnings: list[str] = []
        self.allowed_failures = int(dask.config.get("distributed.scheduler.allowed-failures"))
        try:
            if scheduler is None:
                self.workers = default_workers() if workers is None else max(1, int(workers))
                with dask.config.set({"distributed.scheduler.worker-saturation": 1.0}):
                    self.cluster = distributed.LocalCluster(
                        n_workers=self.workers,
                        threads_per_worker=1,
                        processes=True,
                        dashboard_address=":0",  # any free port: never clashes with another cluster
                    )
                self.client = distributed.Client(self.cluster)
            else:
                self.client = distributed.Client(scheduler, timeout=connect_timeout)
        except (OSError, TimeoutError) as exc:
            self.close()
            where = f"the Dask scheduler at {scheduler}" if scheduler else "a Dask LocalCluster"
            raise ExecutorError(f"could not start or reach {where}: {exc}") from exc
        if scheduler is not None:
            self._check_cluster(workers, worker_timeout)

    def _check_cluster(self, workers: int | None, worker_timeout: float) -> None:
        try:
            self.client.wait_for_workers(1, timeout=worker_timeout)
        except TimeoutError as exc:
            self.close()
            raise ExecutorError(
                f"no Dask worker joined the scheduler at {self.scheduler} within {worker_timeout:.0f} s; "
                f"start some with `dask worker {self.scheduler} --nthreads 1`"
            ) from exc
        threads = self.client.nthreads()
        self.workers = len(threads)
        if workers is not None:
            self.warnings.append(f"--workers {workers} ignored: the cluster at {self.scheduler} has its own workers")
        if any(n > 1 for n in threads.values()):
            self.warnings.append(
                "some Dask workers run several threads: a run's peak memory then includes its neighbours', "
                "and a worker's death counts against every run it held; start workers with --nthreads 1"
            )
        try:
            saturation, allowed = self.client.run_on_scheduler(_scheduler_settings)
        except Exception:  # noqa: BLE001  (an old or locked-down scheduler: settings unknown)
            return
        if not (saturation <= 1.0):
            self.warnings.append(
                f"the scheduler's worker-saturation is {saturation:g}: a worker's death then also counts against "
                "the runs queued behind the one it was running; start the scheduler with "
                "DASK_DISTRIBUTED__SCHEDULER__WORKER_SATURATION=1.0"
            )
        self.allowed_failures = allowed
        versions = self.client.get_versions(packages=["mtrrt"]).get("workers") or {}
        have = {addr: (info.get("packages") or {}).get("mtrrt") for addr, info in versions.items()}
        missing = sorted(addr for addr, v in have.items() if not v)
        if missing:
            self.close()
            raise ExecutorError(
                f"mtrrt is not installed on Dask worker(s) {', '.join(missing)}; install the same mtrrt there"
            )
        mine = _mtrrt_version()
        other = sorted({v for v in have.values() if v and v != mine})
        if mine and other:
            self.warnings.append(f"Dask workers run mtrrt {', '.join(other)}, this process mtrrt {mine}")

    def describe(self) -> str:
        if self.cluster is not None:
            return f"dask: LocalCluster of {self.workers} worker process{'es' if self.workers != 1 else ''}"
        return f"dask: scheduler {self.scheduler}, {self.workers} worker{'s' if self.workers != 1 else ''} at start"

    def missing_files(self, paths: Sequence[str]) -> dict[str, list[str]]:
        out = self.client.run(_missing_files, list(paths))
        return {addr: missing for addr, missing in out.items() if missing}

    def worker_pids(self) -> dict[str, int]:
        """Process id of each worker, by address."""
        return dict(self.client.run(os.getpid))

    def _batch_size(self, n: int) -> int:
        """Items per task: Dask spends a few ms of scheduler time per task, as long as a
        short run, so short runs go in batches of up to 8, while keeping 8 tasks per
        worker thread for the load to balance (many workers: one run per task)."""
        if self.batch is not None:
            return max(1, int(self.batch))
        threads = self.workers if self.cluster is not None else sum(self.client.nthreads().values()) or 1
        return max(1, min(8, n // (8 * threads)))

    def map_unordered(
        self, fn: Callable[[T], R], items: Sequence[T], *, note: Callable[[str], None] | None = None
    ) -> Iterator[tuple[T, R | Failure]]:
        distributed = _import_distributed()
        from concurrent.futures import CancelledError

        from distributed.scheduler import KilledWorker

        if not items:
            return
        token = os.urandom(4).hex()
        count = iter(range(1 << 62))
        futures: dict[Any, list[T]] = {}

        def submit(batch: list[T]) -> Any:
            key = f"mtrrt-bench-{token}-{next(count)}"
            future = self.client.submit(_run_batch, fn, batch, key=key, pure=False, retries=0)
            futures[future] = batch
            return future

        size = self._batch_size(len(items))
        done = distributed.as_completed(
            [submit(list(items[i : i + size])) for i in range(0, len(items), size)],
            with_results=True,
            raise_errors=False,
        )
        try:
            for future, result in done:
                batch = futures.pop(future)
                del future  # released: the scheduler forgets it (and never recomputes it)
                # Judge by what was gathered, not by the future's status now: a worker that died
                # after its result was gathered sends a finished future back to "pending".
                if isinstance(result, _Done):
                    yield from zip(batch, result.value, strict=True)
                    continue
                if isinstance(result, CancelledError):
                    where = f" at {self.scheduler}" if self.scheduler else ""
                    raise ExecutorError(f"the Dask scheduler{where} cancelled the runs (lost or shut down): {result}")
                exc = result[1] if isinstance(result, tuple) and len(result) == 3 else result
                if isinstance(exc, KilledWorker) and len(batch) > 1:
                    # Which of the batch kills its workers is unknown: each goes on alone, with
                    # Dask's full allowance of deaths again.
                    if note is not None:
                        note(f"a batch of {len(batch)} runs killed its workers; each is retried alone")
                    for item in batch:
                        done.add(submit([item]))
                elif isinstance(exc, KilledWorker):
                    deaths = exc.args[2] + 1
                    yield batch[0], Failure(f"Dask workers died {deaths} times while running it (KilledWorker)")
                else:
                    text = "".join(traceback.format_exception_only(type(exc), exc)).strip()
                    for item in batch:
                        yield item, Failure(f"the Dask task failed: {text}", died=False)
        finally:
            if futures:
                self.client.cancel(list(futures))

    def close(self) -> None:
        client = getattr(self, "client", None)
        if client is not None:
            client.close()
        if self.cluster is not None:
            self.cluster.close()
            self.cluster = None


def make_executor(kind: str, workers: int | None = None, scheduler: str | None = None) -> Executor:
    """The executor ``kind`` (``local`` or ``dask``); raises :class:`ExecutorError`
    (:class:`DaskMissing` when Dask is not installed)."""
    if kind == "local":
        if scheduler is not None:
            raise ExecutorError("--scheduler needs --executor dask")
        return LocalExecutor(workers)
    if kind == "dask":
        return DaskExecutor(workers, scheduler)
    raise ExecutorError(f"unknown executor {kind!r}; choose one of {', '.join(EXECUTORS)}")
