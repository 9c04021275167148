"""Produce named texts in two processes: the derivation's emitters on the two cores.

The emitters of :func:`smallpert.derivation.derive.render` turn sympy expressions into
text, and each emitter's work is independent of the others'. :func:`texts` runs one share
of them in a child made by ``os.fork`` (which inherits the derived forms and sympy's caches
as they are, so nothing symbolic crosses between the processes) while this process runs
the other share; the child sends back only its texts, pickled through a pipe. Every text is
a deterministic function of the model, so the result is the same dictionary whichever
process computed an entry. Where ``os.fork`` is missing, or the child fails for any
reason, this process computes the child's share itself: an error is then raised here, with
its ordinary traceback.
"""

from __future__ import annotations

import os
import pickle
import signal
from collections.abc import Callable, Sequence

__all__ = ["Job", "texts"]

#: One emitted file: its name and the function producing its text.
Job = tuple[str, Callable[[], str]]


def _run(jobs: Sequence[Job]) -> dict[str, str]:
    return {name: produce() for name, produce in jobs}


def _read_all(descriptor: int) -> bytes:
    chunks = []
    while chunk := os.read(descriptor, 1 << 20):
        chunks.append(chunk)
    return b"".join(chunks)


def _child(jobs: Sequence[Job], descriptor: int) -> None:
    """Run ``jobs``, write their pickled texts to ``descriptor`` and leave without cleanup.

    ``os._exit`` skips the parent's ``atexit`` handlers and buffered output, which belong
    to the parent; any failure is reported by the exit status alone.
    """
    status = 1
    try:
        data = pickle.dumps(_run(jobs), protocol=pickle.HIGHEST_PROTOCOL)
        view = memoryview(data)
        while view:
            view = view[os.write(descriptor, view):]
        status = 0
    except BaseException:  # noqa: BLE001 - the parent recomputes the share and raises
        status = 1
    finally:
        os._exit(status)


def texts(here: Sequence[Job], there: Sequence[Job], *, processes: int = 2) -> dict[str, str]:
    """The texts of every job: ``here`` in this process, ``there`` in a forked child.

    Parameters
    ----------
    here : sequence of (name, function)
        Jobs run in this process.
    there : sequence of (name, function)
        Jobs run in the child when ``processes`` is 2 and ``os.fork`` exists; in this
        process otherwise, or if the child does not deliver their texts.
    processes : int
        2 (the default) to use a child process, 1 to run everything here.

    Returns
    -------
    dict
        The text of every job by its name, ``here`` first, then ``there``.

    Examples
    --------
    >>> texts([("a", lambda: "x")], [("b", lambda: "y")])
    {'a': 'x', 'b': 'y'}
    """
    if processes < 2 or not there or not hasattr(os, "fork"):
        return {**_run(here), **_run(there)}
    read_end, write_end = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child
        os.close(read_end)
        _child(there, write_end)
    os.close(write_end)
    received: dict[str, str] | None = None
    try:
        mine = _run(here)
        data = _read_all(read_end)
    except BaseException:
        os.kill(pid, signal.SIGKILL)
        raise
    finally:
        os.close(read_end)
        _pid, status = os.waitpid(pid, 0)
    if os.waitstatus_to_exitcode(status) == 0:
        received = pickle.loads(data)
    if received is None or set(received) != {name for name, _ in there}:
        received = _run(there)
    return {**mine, **received}
