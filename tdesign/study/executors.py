"""Where cases run: in this process, in local worker processes, or on a Dask cluster.

No scheduler of our own: local processes come from ``concurrent.futures`` (spawned, so no
compiled-kernel thread pool is ever forked), clusters from ``dask.distributed``.
"""

from __future__ import annotations

import multiprocessing
import os
import threading
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from multiprocessing.managers import SyncManager
from typing import Callable, Iterable

from ..errors import InputError
from .cases import evaluate_case


_REPORTS = None     # in a local worker process: the queue its cases report progress into


def _exit_with_parent() -> None:
    """End this helper process (a local worker, the reports' manager) when the run that
    started it is gone: a run killed outright (SIGKILL, an out-of-memory kill) cannot tell its
    pool, whose processes would otherwise wait on their pipes for ever, holding memory."""
    parent = os.getppid()

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(0.5)
        os._exit(1)

    threading.Thread(target=watch, daemon=True, name="exit-with-parent").start()


def _quiet_worker(reports=None) -> None:
    # several workers share the cores: one compiled-kernel thread each
    import numba

    numba.set_num_threads(1)
    _exit_with_parent()
    global _REPORTS
    _REPORTS = reports


def _evaluate_in_worker(payload: dict) -> dict:
    """A case in a local worker: its reports from inside go to the parent's progress bar."""
    reports = _REPORTS

    def inner(text: str) -> None:
        reports.put(f"case {payload['index']}: {text}")

    return evaluate_case(payload, inner if reports is not None else None)


def _relay(reports, inner: Callable[[str], None]) -> None:
    """Hand the workers' reports to ``inner`` until the sentinel ``None`` arrives."""
    while (text := reports.get()) is not None:
        inner(text)


def run_cases(payloads: Iterable[dict], workers: int = 1, scheduler: str | None = None,
              on_result: Callable[[dict], None] = lambda record: None, *,
              after: dict[str, str] | None = None,
              prepare: Callable[[dict, dict], dict] | None = None,
              inner: Callable[[str], None] | None = None,
              finished: dict[str, dict] | None = None,
              follow: Callable[[dict], list[dict]] | None = None,
              work: Callable[[dict], float] | None = None) -> None:
    """Evaluate every payload and hand each finished record to ``on_result`` as it arrives.

    Parameters
    ----------
    payloads : case payloads (see :func:`tdesign.study.cases.case_payload`).
    workers : local worker processes; 1 runs in this process (no pool, no server).
    scheduler : a Dask scheduler address; when given, the cases run on that cluster.
    after : {key: key of the case it waits for}: a case starts once that one has finished
        (a warm start); cases with nothing to wait for start at once, in parallel.
    prepare : ``prepare(payload, record)`` completes a waiting payload from the finished
        record of the case it waited for.
    finished : records finished before this call (by key), for ``after``.
    inner : where a case reports from inside: in this process directly, from local workers
        through a queue (a Dask worker reports only when its case finishes).
    follow : ``follow(record)`` gives the payloads a finished case asks for next (the checks
        of a sizing optimum, the refresh they call for), run with the rest instead of after
        all of them, and ahead of the cases not started yet: they continue work already
        under way, whose outcome may ask for more (a check waiting behind fresh runs holds
        up its refresh).
    work : what a payload costs; of the cases ready (the follow-ups first), the one heading
        the costliest chain starts first -- its own cost plus that of the longest chain of
        cases waiting for it (the critical-path rule: a short run that a long one waits for
        goes before a longer run nothing waits for; a long case that becomes ready while
        short ones wait does not end the run alone) --, and local workers take a case only
        when one is free.
    """
    pending = list(payloads)
    if not pending:
        return
    seen = {p["key"] for p in pending}      # every case handed to this call, run or to run
    followups: set[str] = set()
    after = after or {}
    done = dict(finished or {})
    prepare = prepare or (lambda payload, record: payload)

    def ready() -> list[dict]:
        chosen = [p for p in pending if after.get(p["key"]) is None
                  or after[p["key"]] in done]
        for payload in chosen:
            pending.remove(payload)
        return costliest_first([payload if after.get(payload["key"]) is None else
                                prepare(payload, done[after[payload["key"]]])
                                for payload in chosen])

    def finish(record: dict) -> None:
        done[record["key"]] = record
        # the follow-ups first: their work is known before this case is counted done
        following = []
        for payload in [] if follow is None else follow(record):
            if payload["key"] not in done and payload["key"] not in seen:
                seen.add(payload["key"])
                followups.add(payload["key"])
                following.append(payload)
        on_result(record)
        pending.extend(following)

    def chain(payload: dict) -> float:
        """The cost of ``payload`` and of the longest chain of cases waiting for it."""
        waiting = [p for p in pending if after.get(p["key"]) == payload["key"]]
        return (0.0 if work is None else work(payload)) + max(map(chain, waiting), default=0.0)

    def costliest_first(chosen: list[dict]) -> list[dict]:
        # stable: cases of equal rank keep their order
        return sorted(chosen, key=lambda p: (p["key"] not in followups, -chain(p)))

    if scheduler:
        from distributed import Client, as_completed as dask_completed

        try:
            client = Client(scheduler, timeout="10s")
        except (OSError, TimeoutError) as error:
            raise InputError(f"cannot reach the Dask scheduler at {scheduler} ({error})",
                             field="executor.scheduler") from None
        try:
            def submit(payload: dict):
                # the cluster schedules; the cost only orders what is waiting (a
                # follow-up ahead of every case not started yet)
                rank = chain(payload) + (1e12 if payload["key"] in followups else 0.0)
                return client.submit(evaluate_case, payload, pure=False, priority=rank)

            running = dask_completed([submit(p) for p in ready()])
            for future in running:
                finish(future.result())
                for payload in ready():
                    running.add(submit(payload))
        finally:
            client.close()
    elif workers <= 1:
        waiting: list[dict] = []
        while waiting := costliest_first(waiting + ready()):
            # one at a time: a follow-up or a warm start ready after it may go first
            finish(evaluate_case(waiting.pop(0), inner))
    else:
        context = multiprocessing.get_context("spawn")
        # a manager's queue: a worker's put returns once the report is delivered, so none
        # arrives after its case's result
        manager = SyncManager(ctx=context) if inner is not None else None
        if manager is not None:
            manager.start(_exit_with_parent)
        reports = manager.Queue() if manager is not None else None
        relay = None if reports is None else threading.Thread(
            target=_relay, args=(reports, inner), daemon=True)
        if relay is not None:
            relay.start()
        try:
            with ProcessPoolExecutor(max_workers=workers, mp_context=context,
                                     initializer=_quiet_worker,
                                     initargs=(reports,)) as pool:
                waiting: list[dict] = []
                running: set = set()
                while True:
                    # a case is handed to the pool only when a worker is free, so the
                    # costliest of those ready then is the one that starts
                    waiting = costliest_first(waiting + ready())
                    while waiting and len(running) < workers:
                        running.add(pool.submit(_evaluate_in_worker, waiting.pop(0)))
                    if not running:
                        break
                    complete, running = wait(running, return_when=FIRST_COMPLETED)
                    for future in complete:
                        finish(future.result())
        finally:
            if relay is not None:
                reports.put(None)
                relay.join(timeout=5)
                manager.shutdown()
    if pending:
        raise RuntimeError(f"{len(pending)} cases wait for cases that never ran")
