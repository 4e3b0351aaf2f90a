"""Where the runs go: local threads, each waiting on its run's child process (a thread pool,
not a process pool: a killed run must not break the pool, as it breaks a
``ProcessPoolExecutor``), or a ``dask.distributed`` cluster, whose workers start the same
child processes (the run folders must then be on a file system they share)."""
from __future__ import annotations

import concurrent.futures as cf

from ...core.errors import InputError
from .runner import run_case


class LocalBackend:
    def __init__(self, workers: int):
        self.workers = workers
        self._pool = cf.ThreadPoolExecutor(max_workers=workers, thread_name_prefix="sweep")

    def describe(self) -> str:
        return f"{self.workers} local worker{'s' * (self.workers != 1)}"

    def submit(self, job: dict) -> cf.Future:
        return self._pool.submit(run_case, job)

    def close(self) -> None:
        self._pool.shutdown(wait=True, cancel_futures=True)


class DaskBackend:
    def __init__(self, address: str):
        try:
            from dask.distributed import Client
        except ImportError:
            raise InputError("--scheduler needs dask.distributed, the optional extra 'dask': "
                             "pip install 'jkrdem[dask]'", token="--scheduler") from None
        try:
            self._client = Client(address, timeout="20s")
        except (OSError, TimeoutError, ValueError) as exc:
            raise InputError(f"cannot reach the dask scheduler at '{address}': {exc}",
                             token=address) from None
        self.address = address

    def describe(self) -> str:
        n = len(self._client.scheduler_info().get("workers", {}))
        return f"dask scheduler {self.address} ({n} workers)"

    def submit(self, job: dict) -> cf.Future:
        # a plain Future, so that the driver waits on both backends alike; retries=1: a dask
        # worker that died (not the run's child) gives the run to another worker
        done: cf.Future = cf.Future()
        task = self._client.submit(run_case, job, pure=False, retries=1,
                                   key=f"jkrdem-sweep-{job['spec']['case']}-{id(done)}")

        def finish(task):
            try:
                done.set_result(task.result())
            except BaseException as exc:       # noqa: BLE001 — handed to the driver
                done.set_exception(exc)
        task.add_done_callback(finish)
        done.task = task
        return done

    def close(self) -> None:
        self._client.close()


def make_backend(workers: int, scheduler: str | None):
    return DaskBackend(scheduler) if scheduler else LocalBackend(workers)
