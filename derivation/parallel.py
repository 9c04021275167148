"""Run two independent parts of the derivation at once, on two processes.

:func:`both` runs one function in a child made by ``os.fork`` while this process runs the
other. The child inherits this process as it is, sympy's caches and everything derived so
far included, so the work both parts share is done once, before; it sends its result back
pickled through a pipe. The derivation is deterministic, so the result is the same
whichever process computed it. Where ``os.fork`` is missing or fails, or the child fails
for any reason, this process runs the child's function itself: an error is then raised
here, with its ordinary traceback.
"""

from __future__ import annotations

import os
import pickle
import signal
from collections.abc import Callable
from typing import TypeVar

__all__ = ["both"]

Here = TypeVar("Here")
There = TypeVar("There")


def _read_all(descriptor: int) -> bytes:
    chunks = []
    while chunk := os.read(descriptor, 1 << 20):
        chunks.append(chunk)
    return b"".join(chunks)


def _child(there: Callable[[], object], descriptor: int) -> None:
    """Run ``there``, write its pickled result to ``descriptor`` and leave without cleanup.

    ``os._exit`` skips the ``atexit`` handlers and the buffered output, which belong to the
    parent; a failure is reported by the exit status alone (the parent reruns the part).
    """
    status = 1
    try:
        view = memoryview(pickle.dumps(there(), protocol=pickle.HIGHEST_PROTOCOL))
        while view:
            view = view[os.write(descriptor, view):]
        status = 0
    except BaseException:  # noqa: BLE001 - the parent runs the part again and raises
        status = 1
    finally:
        os._exit(status)


def both(here: Callable[[], Here], there: Callable[[], There], *,
         processes: int = 2) -> tuple[Here, There]:
    """``(here(), there())``, with ``there`` run in a forked child when ``processes`` is 2.

    Parameters
    ----------
    here : callable
        Run in this process.
    there : callable
        Run in a child process, its result returned pickled; run in this process instead
        when ``processes`` is 1, where ``os.fork`` does not exist, or if the child does
        not deliver a result.
    processes : int
        2 (the default) to use a child process, 1 to run both functions here, in turn.

    Examples
    --------
    >>> both(lambda: "here", lambda: sum(range(10)))
    ('here', 45)
    """
    if processes < 2 or not hasattr(os, "fork"):
        return here(), there()
    read_end, write_end = os.pipe()
    try:
        pid = os.fork()
    except OSError:  # no process to be had (EAGAIN, ENOMEM): this one does both
        os.close(read_end)
        os.close(write_end)
        return here(), there()
    if pid == 0:
        os.close(read_end)
        _child(there, write_end)
    os.close(write_end)
    try:
        mine = here()
        data = _read_all(read_end)
    except BaseException:
        os.kill(pid, signal.SIGKILL)
        raise
    finally:
        os.close(read_end)
        _pid, status = os.waitpid(pid, 0)
    if os.waitstatus_to_exitcode(status) == 0 and data:
        return mine, pickle.loads(data)
    return mine, there()
