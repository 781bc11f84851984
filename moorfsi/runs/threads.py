"""How many NGSolve threads a fluid run uses: the cores this process may run on
(``os.sched_getaffinity``) less those other processes keep busy right now (sampled from
``/proc/stat`` over a quarter second; the 1-minute ``os.getloadavg`` where that is not
available).  NGSolve's task manager spins its threads in lock-step: one thread that shares
its core with another process stalls every parallel loop, and all-cores with one core busy
measured about 5 times slower than one thread (issue 13 item 6)."""

from __future__ import annotations

import math
import os
import time

#: a core counts as busy when other processes use more than this share of it
BUSY_SHARE = 0.5


def allowed_cores() -> list[int]:
    try:
        return sorted(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return list(range(os.cpu_count() or 1))


def _cpu_times(cores: list[int]) -> tuple[float, float] | None:
    """(busy, total) jiffies of ``cores`` from /proc/stat; None where unreadable."""
    try:
        with open("/proc/stat", encoding="ascii") as stat:
            lines = stat.read().splitlines()
    except OSError:
        return None
    wanted = {f"cpu{k}" for k in cores}
    busy = total = 0.0
    found = 0
    for line in lines:
        parts = line.split()
        if parts and parts[0] in wanted:
            values = [float(v) for v in parts[1:]]
            idle = values[3] + (values[4] if len(values) > 4 else 0.0)   # idle + iowait
            total += sum(values[:8])
            busy += sum(values[:8]) - idle
            found += 1
    return (busy, total) if found else None


def busy_cores(cores: list[int] | None = None, sample_s: float = 0.25) -> tuple[float, str]:
    """(cores kept busy by other processes, how it was measured)."""
    cores = allowed_cores() if cores is None else cores
    first = _cpu_times(cores)
    if first is not None:
        time.sleep(sample_s)
        second = _cpu_times(cores)
        if second is not None and second[1] > first[1]:
            share = (second[0] - first[0]) / (second[1] - first[1])
            return share * len(cores), f"{share * len(cores):.2f} cores busy over {sample_s:g} s"
    try:
        load = os.getloadavg()[0]
    except (AttributeError, OSError):
        return 0.0, "load unknown"
    return min(load, float(len(cores))), f"1-minute load {load:.2f}"


def choose_threads(requested: int | None = None, mpi_processes: int = 1,
                   measure=busy_cores) -> tuple[int, str]:
    """(threads, the reason in words): ``requested`` ([fluid] threads) if given, one per
    process under mpirun, else the free cores (at least one)."""
    if requested is not None:
        return requested, f"{requested} thread{'s' if requested > 1 else ''} ([fluid] threads)"
    if mpi_processes > 1:
        return 1, f"1 thread per process ({mpi_processes} MPI processes)"
    cores = allowed_cores()
    busy, how = measure(cores)
    occupied = min(len(cores) - 1, math.floor(busy + (1.0 - BUSY_SHARE)))
    threads = max(1, len(cores) - max(0, occupied))
    return threads, (f"{threads} thread{'s' if threads > 1 else ''}: {len(cores)} cores, "
                     f"{how} by other processes; [fluid] threads = n overrides")
