"""What a sweep request costs, estimated before any work, and the requests refused for it.

A request is refused (:class:`~smallpert.analysis.errors.SmallpertError`, one line, exit
status 2) when its estimate shows that it cannot fit in this machine's memory, or cannot
finish within the time limit (``--time-limit``, one hour by default) on the cores that
would run it: this machine's, or the workers of the Dask scheduler named by ``--dask``.
The line gives the estimate and the way out (a cluster, fewer samples or grid points).

The estimate is a sum of measured costs (``python benchmarks/sweep.py`` prints the first
two; the others were measured with ``/usr/bin/time -v`` on ``smallpert sweep``):

- :data:`CPU_PER_CONDITION`, CPU seconds to name, measure and rate one condition in the
  batched path (one thread; threads and workers divide it);
- :data:`CPU_PER_GRID_POINT`, CPU seconds to convert one grid point's dimensionless set
  (scalar Python, serial, on the machine that plans the sweep);
- :data:`BYTES_PER_CHUNK_CONDITION`, the peak bytes of a chunk per condition (one chunk per
  thread in flight, two per worker);
- :data:`BYTES_PER_SAMPLE_ROW`, bytes per row of a samples file (every column kept, then
  joined);
- :data:`BYTES_PER_GRID_POINT` and :data:`BYTES_PER_WORKER` (one local Dask worker process
  with numpy and smallpert loaded).

The estimate is deliberately simple: it decides only what is far out of reach (a trillion
samples, a billion grid points, a hundred thousand workers), so a factor of two in the
costs does not change a verdict that matters.

Examples
--------
>>> request = Request(conditions=10**12, grid_points=1, chunk_size=65536, threads=2)
>>> estimate(request, cores=2).seconds > 3600
True
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

from smallpert.analysis.cores import usable_cores
from smallpert.analysis.errors import SmallpertError

__all__ = ["BYTES_PER_CHUNK_CONDITION", "BYTES_PER_GRID_POINT", "BYTES_PER_SAMPLE_ROW",
           "BYTES_PER_WORKER", "CPU_PER_CONDITION", "CPU_PER_GRID_POINT",
           "DEFAULT_TIME_LIMIT", "Estimate", "Request", "available_memory", "check_request",
           "estimate", "usable_cores"]

#: CPU seconds per condition, batched path, one thread (measured 1.6 to 2.5 µs).
CPU_PER_CONDITION = 2.5e-6
#: CPU seconds per grid point: its dimensionless set converted in scalar Python (0.1 to 0.5 ms).
CPU_PER_GRID_POINT = 5e-4
#: Peak bytes per condition of a chunk in flight (about 50 MiB for 65,536 conditions).
BYTES_PER_CHUNK_CONDITION = 900
#: Bytes per row of a samples file while it is built (about 60 columns of float64, joined).
BYTES_PER_SAMPLE_ROW = 1500
#: Bytes per grid point held by the plan (two families' parameters).
BYTES_PER_GRID_POINT = 4000
#: Bytes of one local Dask worker process (python, numpy, dask, smallpert imported).
BYTES_PER_WORKER = 150 * 2**20
#: CPU seconds to start one local Dask worker process.
CPU_PER_WORKER_START = 1.0
#: Bytes of the planning process itself (interpreter, numpy, the command).
BASE_BYTES = 120 * 2**20
#: The time limit of a request, in seconds, unless --time-limit says otherwise.
DEFAULT_TIME_LIMIT = 3600.0
#: Share of the available memory a request may plan to use.
MEMORY_SHARE = 0.8


@dataclass(frozen=True)
class Request:
    """The size of a sweep request, known before it is planned.

    Parameters
    ----------
    conditions : grid points × samples.
    grid_points : points of the flight-condition grid (1 without a grid).
    chunk_size : conditions per chunk.
    threads : threads on this machine (local runs).
    samples_file : whether every sample is kept for a samples file.
    local_workers : processes of a local Dask cluster (``--workers``), or 0.
    remote_workers : workers of a Dask scheduler (``--dask``), or 0.
    """

    conditions: int
    grid_points: int
    chunk_size: int
    threads: int
    samples_file: bool = False
    local_workers: int = 0
    remote_workers: int = 0


@dataclass(frozen=True)
class Estimate:
    """Seconds (wall, on the cores that run the chunks) and bytes (this machine) of a request."""

    seconds: float
    bytes: float
    cores: int

    def describe(self) -> str:
        """The estimate as the refusal prints it ("about 3.2 h on 2 cores, 1.5 GiB")."""
        return f"about {_duration(self.seconds)} on {self.cores} cores, {_size(self.bytes)}"


def available_memory() -> float | None:
    """Bytes of memory available to a new computation, or None where the system cannot say.

    Linux: ``MemAvailable`` of /proc/meminfo (free memory plus what the page cache gives
    back); other POSIX systems: the physical memory (``sysconf``); elsewhere None, and the
    memory check is skipped.
    """
    try:
        with open("/proc/meminfo", encoding="ascii") as stream:
            for line in stream:
                if line.startswith("MemAvailable:"):
                    return float(line.split()[1]) * 1024
    except OSError:
        pass
    try:
        return float(os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (AttributeError, ValueError, OSError):
        return None


def estimate(request: Request, *, cores: int) -> Estimate:
    """The wall seconds and bytes a request needs on ``cores`` cores of this machine.

    Parameters
    ----------
    request : Request
        The request's size (conditions, grid points, chunk size, threads, workers).
    cores : int
        The cores of this machine.

    Examples
    --------
    >>> e = estimate(Request(conditions=10**6, grid_points=1, chunk_size=65536, threads=2),
    ...              cores=2)
    >>> round(e.seconds, 2), e.cores
    (1.25, 2)
    """
    if request.remote_workers:
        runners = request.remote_workers
    elif request.local_workers:
        runners = min(request.local_workers, cores)
    else:
        runners = min(request.threads, cores)
    seconds = (request.conditions * CPU_PER_CONDITION / max(runners, 1)
               + request.grid_points * CPU_PER_GRID_POINT
               + request.local_workers * CPU_PER_WORKER_START / cores)
    chunk = min(request.chunk_size, request.conditions)
    chunks = -(-request.conditions // max(request.chunk_size, 1))
    if request.remote_workers:
        chunk_bytes = 0.0  # on the workers' machines
    else:
        # At most two chunks in flight per thread or worker, and never more than there are.
        runners_here = request.local_workers or request.threads
        chunk_bytes = min(2 * runners_here, chunks) * chunk * BYTES_PER_CHUNK_CONDITION
    total = (BASE_BYTES + chunk_bytes + request.local_workers * BYTES_PER_WORKER
             + request.grid_points * BYTES_PER_GRID_POINT
             + (request.conditions * BYTES_PER_SAMPLE_ROW if request.samples_file else 0))
    return Estimate(seconds, total, runners)


def check_request(request: Request, *, time_limit: float = DEFAULT_TIME_LIMIT,
                  cores: int | None = None, memory: float | None = None) -> Estimate:
    """Return the request's estimate, or raise SmallpertError if it cannot fit or finish.

    Parameters
    ----------
    request : Request
        The request's size (conditions, grid points, chunk size, threads, workers).
    time_limit : float, default DEFAULT_TIME_LIMIT
        Seconds the request may take (``--time-limit`` in hours × 3600).
    cores : int, optional
        This machine's cores (default: :func:`usable_cores`).
    memory : float, optional
        This machine's available bytes (default: :func:`available_memory`).

    Examples
    --------
    >>> check_request(Request(10**12, 1, 65536, 2), cores=2, memory=2**34)
    Traceback (most recent call last):
    ...
    smallpert.analysis.errors.SmallpertError: sweep of 1e+12 conditions: estimated about ...
    """
    cores = cores or usable_cores()
    memory = available_memory() if memory is None else memory
    found = estimate(request, cores=cores)
    what = f"sweep of {_count(request.conditions)} conditions"
    if request.grid_points > 1:
        what += f" ({_count(request.grid_points)} grid points)"
    way_out = ("fewer --samples or grid points" if request.remote_workers else
               "fewer --samples or grid points, or --dask ADDRESS for a cluster")
    if memory is not None and found.bytes > MEMORY_SHARE * memory:
        raise SmallpertError(f"{what}: estimated {found.describe()}, more than the "
                             f"{_size(MEMORY_SHARE * memory)} of memory this machine can give "
                             f"it: expected {way_out}"
                             + (", a smaller --chunk-size or fewer --threads/--workers"
                                if request.grid_points * BYTES_PER_GRID_POINT
                                < 0.5 * found.bytes else ""))
    if found.seconds > time_limit:
        raise SmallpertError(f"{what}: estimated {found.describe()}, beyond the time limit "
                             f"of {_duration(time_limit)}: expected {way_out} (or a larger "
                             "--time-limit)")
    return found


def _count(n: int) -> str:
    return f"{n:,}" if n < 10**9 else f"{float(n):.3g}"


def _duration(seconds: float) -> str:
    if not math.isfinite(seconds) or seconds > 3.15e9:
        return "more than a century"
    for unit, size in (("days", 86400.0), ("h", 3600.0), ("min", 60.0)):
        if seconds >= size:
            return f"{seconds / size:.3g} {unit}"
    return f"{seconds:.3g} s"


def _size(n: float) -> str:
    for unit, size in (("TiB", 2.0**40), ("GiB", 2.0**30), ("MiB", 2.0**20)):
        if n >= size:
            return f"{n / size:.3g} {unit}"
    return f"{n / 1024:.3g} KiB"
