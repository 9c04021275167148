"""Figures drawn and rendered in forked processes while the program goes on.

Drawing a report's figures and rasterizing them is most of a first run of ``smallpert
analyze`` or ``smallpert handout``, and each figure is independent of the others. A
:class:`FigureFarm` takes a figure when it is made (a
:class:`~smallpert.analysis.documents.figure_cache.CachedFigure`, whose drawing is a
function of what the program has computed so far) and starts a child process with the
``fork`` start method: the child inherits everything the figure is drawn from, draws it,
renders it in each format the documents will ask for, and sends the bytes back. The
program meanwhile computes the rest of its documents; when a renderer asks for a figure's
bytes, the farm hands over the child's (waiting for it if need be).

At most :attr:`FigureFarm.workers` children run at a time (the cores the process may
use); what a child sent is received, and its place given to the next figure, whenever the
program gives a figure or waits for one (not only when it asks for that child's figure,
which may be much later). A figure still waiting for a child when it is asked for is
drawn by the program itself, as without a farm. No child starts before a second figure
is given (a figure alone would only be waited for), and where ``fork`` is not available,
or only one core is, nothing is started: every figure is then drawn in the program, in
the same order. Whatever a child fails at (an exception, a crash) is left to the
program: the figure is then drawn there, so an error surfaces where it would without a
farm. The bytes are the same either way: the same code draws the same figure (the
renderers fix every date, id and salt).

Examples
--------
>>> farm = FigureFarm(("svg",), workers=1)
>>> farm.workers, farm.active
(1, False)
"""

from __future__ import annotations

import multiprocessing
import os
import signal
from collections import deque
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from multiprocessing.connection import wait
from typing import TYPE_CHECKING, Any

from smallpert.analysis.cores import usable_cores

if TYPE_CHECKING:
    from smallpert.analysis.documents.figure_cache import CachedFigure

__all__ = ["FigureFarm"]


class FigureFarm:
    """Child processes that draw figures and render them in ``formats``.

    Parameters
    ----------
    formats : sequence of {"png", "svg", "pdf"}
        The formats the documents will ask for (those of
        :mod:`~smallpert.analysis.documents.figures`, with their default options); a format
        asked for but not listed is rendered by the program, one listed but never asked for
        is rendered for nothing.
    workers : int, optional
        Most children at a time (default:
        :func:`~smallpert.analysis.cores.usable_cores`). The farm is :attr:`active` only
        with two or more and the ``fork`` start method.
    """

    def __init__(self, formats: Sequence[str], workers: int | None = None) -> None:
        self.formats = tuple(formats)
        self.workers = usable_cores() if workers is None else workers
        self.active = self.workers > 1 and "fork" in multiprocessing.get_all_start_methods()
        self._waiting: deque[CachedFigure] = deque()
        self._running: dict[int, tuple[Any, Any]] = {}  # id(figure) -> (process, connection)
        self._figures: dict[int, CachedFigure] = {}
        self._done: dict[int, dict[str, bytes] | None] = {}  # received, not taken yet
        self._given = 0
        #: How many figures' entries children have handed over.
        self.delivered = 0

    def submit(self, figure: CachedFigure) -> None:
        """Have ``figure`` drawn and rendered in a child, now if a worker is free.

        Parameters
        ----------
        figure : CachedFigure
            The figure, not drawn yet; what it is drawn from must be computed already.
        """
        if not self.active or id(figure) in self._figures:
            return
        self._figures[id(figure)] = figure
        self._waiting.append(figure)
        self._given += 1
        if self._given > 1:
            self._collect(timeout=0.0)
            self._start()

    def take(self, figure: CachedFigure) -> dict[str, bytes] | None:
        """The entries a child rendered of ``figure`` (entry name -> bytes), once.

        None if it was not submitted, already taken, still waiting for a worker (the
        caller draws it: it would wait as long), or its child failed.

        Parameters
        ----------
        figure : CachedFigure
            A figure given to :meth:`submit`.
        """
        if self._figures.pop(id(figure), None) is None:
            return None
        if figure in self._waiting:
            self._waiting.remove(figure)
            return None
        while id(figure) in self._running:  # meanwhile the children that end make room
            self._collect(timeout=None)
            self._start()
        result = self._done.pop(id(figure))
        self.delivered += result is not None
        return result

    def close(self) -> None:
        """End the children still running (their figures are then drawn by the program)."""
        self._waiting.clear()
        for process, connection in self._running.values():
            process.terminate()
            process.join()
            connection.close()
        self._running.clear()
        self._figures.clear()
        self._done.clear()

    def __enter__(self) -> FigureFarm:
        return self

    def __exit__(self, *exc_info: object) -> None:
        self.close()

    def _start(self) -> None:
        context = multiprocessing.get_context("fork")
        while self._waiting and len(self._running) < self.workers:
            figure = self._waiting.popleft()
            _import_drawing(self.formats)
            receiver, sender = context.Pipe(duplex=False)
            # the child closes the program's ends of every farm pipe it inherits: held open
            # there, a sibling's pipe would never tell its writer that the program has gone
            # (a program killed while children draw would leave them blocked for ever)
            theirs = [receiver, *(c for _p, c in self._running.values())]
            process = context.Process(target=_render_in_child,
                                      args=(sender, figure, self.formats, theirs))
            # ^C is the program's: blocked while the child is made, so that one pressed
            # before the child ignores it (a terminal sends it to every process of the
            # group) cannot end the child with a traceback; here it arrives just after
            with _sigint_blocked():
                process.start()
            sender.close()  # the child's end; its end of file tells of a crash
            self._running[id(figure)] = (process, receiver)

    def _collect(self, timeout: float | None) -> None:
        """Receive what the children that have ended (or end within ``timeout``) sent."""
        handles = {handle: key for key, (process, connection) in self._running.items()
                   for handle in (connection, process.sentinel)}
        if not handles:
            return
        for key in {handles[handle] for handle in wait(list(handles), timeout)}:
            process, connection = self._running.pop(key)
            try:
                self._done[key] = self._receive(process, connection)
            finally:
                connection.close()
                process.join()

    @staticmethod
    def _receive(process: Any, connection: Any) -> dict[str, bytes] | None:
        while True:
            ready = wait([connection, process.sentinel])
            if connection in ready or connection.poll():
                try:
                    result = connection.recv()
                except (EOFError, OSError):
                    return None
                return result if isinstance(result, dict) else None
            if process.sentinel in ready:
                return None  # ended without a word: a crash


#: Format -> the matplotlib backend that renders it.
_BACKENDS = {"png": "matplotlib.backends.backend_agg", "svg": "matplotlib.backends.backend_svg",
             "pdf": "matplotlib.backends.backend_pdf"}


def _import_drawing(formats: tuple[str, ...]) -> None:
    """Import matplotlib and the formats' backends here, before a child is forked.

    A child inherits what is imported; what is not, each child imports for itself (about
    a second for ``matplotlib.figure``, once per figure: four times for a report).
    """
    import importlib

    for module in ("matplotlib.figure", *(_BACKENDS[f] for f in formats if f in _BACKENDS)):
        importlib.import_module(module)


@contextmanager
def _sigint_blocked() -> Iterator[None]:
    """SIGINT held back in this thread (where the system can), delivered when it ends."""
    if not hasattr(signal, "pthread_sigmask"):
        yield
        return
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)


def _render_in_child(connection: Any, figure: CachedFigure, formats: tuple[str, ...],
                     programs: Sequence[Any] = ()) -> None:
    """In the child: draw ``figure``, render each format, send the entries (None on error).

    ``programs`` are the program's ends of the farm's pipes, closed here first. A program
    that has gone (killed) leaves the child a pipe with no reader: it ends quietly.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # ^C is the program's; it ends the children
    if hasattr(signal, "pthread_sigmask"):  # blocked by the program while it made this child
        signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})
    from smallpert.analysis.documents.figure_cache import FigureMemory
    from smallpert.analysis.documents.figures import RENDERERS

    for inherited in programs:
        inherited.close()
    recorder = FigureMemory()
    figure.cache = recorder  # this process's copy: the entries go to the recorder only
    result: dict[str, bytes] | None
    try:
        for fmt in formats:
            RENDERERS[fmt](figure)
        result = recorder.entries
    except Exception:  # the program draws it again and meets the error there
        result = None
    try:
        connection.send(result)
        connection.close()
    except OSError:  # the program has gone: nobody to tell
        os._exit(1)
