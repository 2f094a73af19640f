"""WorkerPool: a long job never delays another; a full pool refuses at once."""
from __future__ import annotations

import threading
import time

import pytest

from taig_ros.runtime import PoolFull, WorkerPool


def test_a_long_job_does_not_delay_a_short_one_and_idle_workers_are_reused():
    pool = WorkerPool("test", max_workers=4)
    release, short_done = threading.Event(), threading.Event()
    pool.submit(lambda: release.wait(30))
    pool.submit(short_done.set)
    assert short_done.wait(10)  # ran beside the long job, not after it
    again = threading.Event()
    pool.submit(again.set)  # the short job's worker is idle again and takes this one
    assert again.wait(10)
    release.set()
    pool.close()


def test_a_full_pool_refuses_with_a_reason_and_recovers():
    pool = WorkerPool("test", max_workers=2)
    release = threading.Event()
    started = threading.Semaphore(0)

    def blocker() -> None:
        started.release()
        release.wait(30)

    pool.submit(blocker)
    pool.submit(blocker)
    assert started.acquire(timeout=10) and started.acquire(timeout=10)
    with pytest.raises(PoolFull, match="all 2 test workers are busy"):
        pool.submit(lambda: None)
    release.set()
    done = threading.Event()
    deadline = time.monotonic() + 10
    while True:  # a worker is idle again once its blocker has returned
        try:
            pool.submit(done.set)
            break
        except PoolFull:
            assert time.monotonic() < deadline, "no worker became idle"
            release.wait(0.01)
    assert done.wait(10)
    pool.close()
