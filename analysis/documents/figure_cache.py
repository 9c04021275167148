"""Figures kept by the inputs' hash: a report drawn once is copied on the next run.

Drawing and rasterizing the figures is most of what ``smallpert analyze`` and
``smallpert handout`` spend (the PNG of one Bode page alone takes about half a second to
draw). A figure's bytes depend only on the code that draws it and on what it is drawn
from, so they are kept in a cache directory under a key made of both:

- the code: a digest of every source file of ``smallpert.analysis`` and
  ``smallpert.generated``, the installed matplotlib and numpy and the user's
  ``matplotlibrc`` (their files' sizes and times), so that an edited or upgraded drawing
  never reuses old bytes;
- the inputs: a canonical digest of the objects the figures are drawn from (the
  condition's analysis, ...), walked field by field in a fixed order, so that the same
  inputs give the same key in every process (``pickle`` does not: set and dict orders
  follow the hash seed).

A :class:`CachedFigure` stands where a matplotlib figure would in a document
(:class:`~smallpert.analysis.documents.model.Figure`): each format is taken from the cache
if it is there, otherwise the figure is drawn (once, whatever the number of formats) and
rendered, and the bytes are stored. The cache is ``$SMALLPERT_CACHE_DIR`` if set, else
``$XDG_CACHE_HOME/smallpert`` or ``~/.cache/smallpert``, one folder per key; a folder that
cannot be written only means no cache. It is kept under :data:`CACHE_LIMIT_BYTES`: when a
command opens it (:func:`figure_cache`) and it holds more, the key folders used least
recently go (:func:`prune`; an edited source file gives every report a new key, so the
old folders would otherwise pile up). Delete the folder to empty it; ``--no-cache`` on
the commands draws everything afresh and stores nothing (a :class:`FigureMemory`: each
figure still drawn once and rendered once per format, in memory).

With a :class:`~smallpert.analysis.documents.figure_farm.FigureFarm`, a figure that is not
in the cache is drawn and rendered in a child process from the moment it is made, while
the program computes the rest of its documents.

Examples
--------
>>> import tempfile
>>> cache = FigureCache(("example", 1.5), directory=Path(tempfile.mkdtemp()))
>>> cache.key == FigureCache(("example", 1.5), directory=cache.directory).key
True
>>> cache.key == FigureCache(("example", 2.5), directory=cache.directory).key
False
"""

from __future__ import annotations

import dataclasses
import glob
import hashlib
import importlib.util
import json
import os
import re
import shutil
import struct
import time
from collections.abc import Callable
from enum import Enum
from functools import cached_property, lru_cache
from pathlib import Path, PurePath
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from smallpert.analysis.documents.figure_farm import FigureFarm

__all__ = ["CACHE_LIMIT_BYTES", "CachedFigure", "FigureCache", "FigureMemory",
           "cache_directory", "canonical_digest", "figure_cache", "prune"]

_PACKAGE = Path(__file__).resolve().parents[2]


def cache_directory() -> Path:
    """The folder of the cache: ``$SMALLPERT_CACHE_DIR``, else the user's cache folder."""
    chosen = os.environ.get("SMALLPERT_CACHE_DIR")
    if chosen:
        return Path(chosen)
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "smallpert"


@lru_cache(maxsize=1)
def _code_digest() -> bytes:
    """Digest of the numeric side's source files and of the installed drawing libraries."""
    digest = hashlib.sha256()
    for folder in ("analysis", "generated"):
        for path in sorted((_PACKAGE / folder).rglob("*")):
            if path.suffix in (".py", ".toml", ".js") and "__pycache__" not in path.parts:
                digest.update(str(path.relative_to(_PACKAGE)).encode("utf-8"))
                digest.update(path.read_bytes())
    # matplotlib reads a style file of the user's (matplotlib.matplotlib_fname, which it
    # would take importing matplotlib to ask): the places it looks, as they are now.
    config = os.environ.get("MPLCONFIGDIR") or str(Path.home() / ".config" / "matplotlib")
    for rc in (Path("matplotlibrc"), Path(os.environ.get("MATPLOTLIBRC", "matplotlibrc")),
               Path(config) / "matplotlibrc"):
        if rc.is_file():
            info = rc.stat()
            digest.update(f"rc:{rc.resolve()}:{info.st_size}:{info.st_mtime_ns}".encode())
    for library in ("matplotlib", "numpy"):
        spec = importlib.util.find_spec(library)  # found, not imported
        origin = Path(spec.origin) if spec is not None and spec.origin else None
        for file in (origin, origin.parent / "_version.py") if origin else ():
            if file.exists():
                info = file.stat()
                digest.update(f"{library}:{file}:{info.st_size}:{info.st_mtime_ns}".encode())
    return digest.digest()


def canonical_digest(value: Any) -> str:
    """Hex digest of ``value`` walked in a fixed order, the same in every process.

    Dataclasses and plain objects field by field, mappings by sorted key, sets sorted,
    arrays by dtype, shape and bytes, floats by their exact bits; a cycle is written as a
    reference to the object's first visit. An object of any other kind raises TypeError.

    Parameters
    ----------
    value : object
        What the figures are drawn from.

    Examples
    --------
    >>> canonical_digest({"b": {2, 1}, "a": 0.1}) == canonical_digest({"a": 0.1, "b": {1, 2}})
    True
    """
    digest = hashlib.sha256()
    _feed(digest, value, {})
    return digest.hexdigest()


def _feed(digest: Any, value: Any, seen: dict[int, int]) -> None:
    import numpy as np

    update = digest.update
    if value is None or isinstance(value, bool):
        update(f"<{value}>".encode())
    elif isinstance(value, int):
        update(b"i%d;" % value)
    elif isinstance(value, float):
        update(b"f" + struct.pack("<d", value))
    elif isinstance(value, complex):
        update(b"c" + struct.pack("<dd", value.real, value.imag))
    elif isinstance(value, str):
        data = value.encode("utf-8", "surrogatepass")
        update(b"s%d:" % len(data) + data)
    elif isinstance(value, bytes):
        update(b"b%d:" % len(value) + value)
    elif isinstance(value, (PurePath, Enum)):
        _feed(digest, f"{type(value).__qualname__}:{value}", seen)
    elif isinstance(value, np.ndarray):
        if value.dtype == object:
            update(b"o%d[" % value.size)
            for item in value.ravel():
                _feed(digest, item, seen)
            update(b"]")
        else:
            update(f"a{value.dtype.str}{value.shape}".encode())
            update(np.ascontiguousarray(value).tobytes())
    elif isinstance(value, np.generic):
        _feed(digest, value.item(), seen)
    elif isinstance(value, (list, tuple)):
        update(b"l%d[" % len(value))
        for item in value:
            _feed(digest, item, seen)
        update(b"]")
    elif isinstance(value, (set, frozenset)):
        parts = sorted(canonical_digest(item) for item in value)
        update(b"S" + "".join(parts).encode())
    elif isinstance(value, dict):
        items = sorted(((canonical_digest(k), v) for k, v in value.items()), key=lambda kv: kv[0])
        update(b"d%d{" % len(items))
        for key, item in items:
            update(key.encode())
            _feed(digest, item, seen)
        update(b"}")
    else:
        if id(value) in seen:
            update(b"r%d;" % seen[id(value)])
            return
        seen[id(value)] = len(seen)
        kind = type(value)
        update(f"O{kind.__module__}.{kind.__qualname__}(".encode())
        if dataclasses.is_dataclass(value):
            fields = {f.name: getattr(value, f.name) for f in dataclasses.fields(value)}
        elif hasattr(value, "__dict__") and kind.__module__.startswith("smallpert."):
            # values a cached_property has computed are derived, and present or not
            fields = {name: item for name, item in vars(value).items()
                      if not isinstance(getattr(kind, name, None), cached_property)}
        else:
            raise TypeError(f"no canonical digest for {kind.__qualname__}")
        for name in sorted(fields):  # private ones too: a condition keeps its data there
            update(name.encode() + b"=")
            _feed(digest, fields[name], seen)
        update(b")")


#: The most the cache folder holds after :func:`prune` (a report's folder is 1-2 MB).
CACHE_LIMIT_BYTES = 200 * 1024 * 1024
#: A key folder used this recently (s) is never pruned: another run may be reading it.
RECENT_SECONDS = 600.0
_KEY = re.compile(r"[0-9a-f]{24}")


def prune(directory: Path, keep: str, limit: int = CACHE_LIMIT_BYTES,
          now: float | None = None) -> list[str]:
    """Remove the key folders used least recently until ``directory`` holds ``limit`` bytes.

    Only folders named as a key (24 hexadecimal digits, not links) are counted or removed,
    whatever else the folder holds; never ``keep`` (the current report's) nor one used in
    the last :data:`RECENT_SECONDS` (a folder's time is that of its last use: a stored
    entry, or :func:`figure_cache` opening it). What cannot be read or removed is left;
    a run that then misses an entry draws it again.

    Parameters
    ----------
    directory : Path
        The cache folder.
    keep : str
        The key of the report being made.
    limit : int
        Bytes the folder may hold afterwards.
    now : float, optional
        The time to count from (default: now), seconds since the epoch.

    Returns
    -------
    list of str
        The keys removed, least recently used first.

    Examples
    --------
    >>> import tempfile
    >>> folder = Path(tempfile.mkdtemp())
    >>> for age, key in ((3000, "a" * 24), (2000, "b" * 24), (1000, "c" * 24)):
    ...     _ = (folder / key).mkdir(), (folder / key / "f-0.svg").write_bytes(b"x" * 100)
    ...     os.utime(folder / key, (time.time() - age,) * 2)
    >>> [k[0] for k in prune(folder, keep="c" * 24, limit=150)]
    ['a', 'b']
    """
    now = time.time() if now is None else now
    folders: list[tuple[float, int, Path]] = []
    kept = 0
    try:
        entries = list(os.scandir(directory))
    except OSError:
        return []
    for entry in entries:
        if not (_KEY.fullmatch(entry.name) and entry.is_dir(follow_symlinks=False)):
            continue
        try:
            used = entry.stat(follow_symlinks=False).st_mtime
            size = sum(f.stat(follow_symlinks=False).st_size for f in os.scandir(entry.path))
        except OSError:
            continue
        if entry.name == keep or now - used < RECENT_SECONDS:
            kept += size
        else:
            folders.append((used, size, Path(entry.path)))
    total = kept + sum(size for _, size, _ in folders)
    removed = []
    for _used, size, folder in sorted(folders, key=lambda f: (f[0], f[2].name)):
        if total <= limit:
            break
        shutil.rmtree(folder, ignore_errors=True)
        if not folder.exists():
            total -= size
            removed.append(folder.name)
    return removed


def figure_cache(inputs: Any, enabled: bool = True,
                 farm: FigureFarm | None = None) -> FigureCache | None:
    """The cache of a report drawn from ``inputs``; None if disabled or not hashable.

    The report's folder, if there, is marked as used now, and the cache is pruned to
    :data:`CACHE_LIMIT_BYTES` (:func:`prune`).

    Parameters
    ----------
    inputs : object
        Everything the report's figures are drawn from.
    enabled : bool
        False for ``--no-cache``.
    farm : FigureFarm, optional
        Child processes that draw the figures missing from the cache.
    """
    if not enabled:
        return None
    try:
        cache = FigureCache(inputs, farm=farm)
    except TypeError:  # an input of a kind canonical_digest does not walk: draw afresh
        return None
    try:
        os.utime(cache.folder)
    except OSError:  # not made yet (it is when the first entry is stored), or read-only
        pass
    prune(cache.directory, keep=cache.key, limit=CACHE_LIMIT_BYTES)
    return cache


class FigureCache:
    """The figures of one report: its key, its folder, and what was reused or drawn.

    Parameters
    ----------
    inputs : object
        Everything the report's figures are drawn from (hashed by :func:`canonical_digest`
        with the code's digest).
    directory : Path, optional
        The cache folder (default :func:`cache_directory`).
    farm : FigureFarm, optional
        Child processes that draw and render, from the moment it is made, each figure
        with a format missing in the cache.
    """

    def __init__(self, inputs: Any, directory: Path | None = None,
                 farm: FigureFarm | None = None) -> None:
        digest = hashlib.sha256(_code_digest())
        digest.update(canonical_digest(inputs).encode())
        self.key = digest.hexdigest()[:24]
        self.directory = cache_directory() if directory is None else directory
        self.farm = farm
        self.reused = 0
        self.drawn = 0

    @property
    def folder(self) -> Path:
        """This report's folder in the cache."""
        return self.directory / self.key

    def figure(self, name: str, draw: Callable[[], Any],
               prepare: Callable[[], object] | None = None) -> CachedFigure:
        """A figure stored as ``name``, drawn by ``draw()`` only if a format is missing.

        Parameters
        ----------
        name : str
            The figure's file stem, unique within the report.
        draw : callable
            Returns the matplotlib figure.
        prepare : callable, optional
            Computes, in this process, what ``draw`` is drawn from (kept by the caller:
            a design, a simulation), before the figure is given to a child of the farm;
            else each child would compute it for itself. Not called when nothing is drawn.
        """
        figure = CachedFigure(self, name, draw)
        if self.farm is not None and self.farm.active and self._missing(name):
            if prepare is not None:
                prepare()
            self.farm.submit(figure)
        return figure

    def _missing(self, name: str) -> bool:
        """Whether a format the farm renders has no entry of ``name`` in the folder."""
        assert self.farm is not None
        stem = glob.escape(name)
        return any(next(self.folder.glob(f"{stem}-*.{fmt}"), None) is None
                   for fmt in self.farm.formats)

    def lookup(self, entry: str) -> bytes | None:
        """The stored bytes of ``entry`` (``<name>-<variant>.<format>``), or None.

        Parameters
        ----------
        entry : str
            The entry's file name.
        """
        try:
            return (self.folder / entry).read_bytes()
        except OSError:
            return None

    def store(self, entry: str, data: bytes) -> None:
        """Keep ``data`` as ``entry`` (nothing if the folder cannot be written).

        Parameters
        ----------
        entry : str
            The entry's file name.
        data : bytes
            The rendered figure.
        """
        _store(self.folder / entry, data)

    def facts(self, name: str, compute: Callable[[], Any]) -> Any:
        """The JSON value ``compute()`` returns, kept beside the figures drawn from it.

        What a document prints beside its figures (a table of the results the figures
        show) is kept too, so that a report found in the cache needs neither. The value
        is returned as read back from JSON on every call, computed or not, so that both
        give the same document.

        Parameters
        ----------
        name : str
            The value's name, unique within the report.
        compute : callable
            Returns a value JSON can hold (dicts, lists, strings, numbers, None).
        """
        path = self.folder / f"{name}.json"
        try:
            value = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            pass
        else:
            self.reused += 1
            return value
        text = json.dumps(compute(), allow_nan=True)
        self.drawn += 1
        _store(path, text.encode("utf-8"))
        return json.loads(text)

    def summary(self) -> str:
        """One line: how many files were reused and made, and the key."""
        return (f"figures: {self.reused} file(s) reused from the cache, {self.drawn} made "
                f"(cache key {self.key}, in {self.directory}; --no-cache to redraw)")


class FigureMemory(FigureCache):
    """The figures of one run kept in memory only: what ``--no-cache`` uses.

    Nothing is read or stored on disk and there is no key; as with the cache, each figure
    is drawn once and rendered once per format (HTML asks for each SVG twice), and a
    :class:`~smallpert.analysis.documents.figure_farm.FigureFarm` may draw them in child
    processes.

    Parameters
    ----------
    farm : FigureFarm, optional
        Child processes that draw and render each figure from the moment it is made.

    Examples
    --------
    >>> memory = FigureMemory()
    >>> memory.facts("answer", lambda: {"x": 1.5}), memory.lookup("f-0.svg")
    ({'x': 1.5}, None)
    """

    def __init__(self, farm: FigureFarm | None = None) -> None:  # no key: no inputs hashed
        self.key = ""
        self.directory = Path()
        self.farm = farm
        self.reused = 0
        self.drawn = 0
        self.entries: dict[str, bytes] = {}

    def _missing(self, name: str) -> bool:
        return True

    def lookup(self, entry: str) -> bytes | None:
        """The bytes of ``entry`` rendered in this run, or None.

        Parameters
        ----------
        entry : str
            The entry's name (``<name>-<variant>.<format>``).
        """
        return self.entries.get(entry)

    def store(self, entry: str, data: bytes) -> None:
        """Keep ``data`` as ``entry`` for the rest of the run.

        Parameters
        ----------
        entry : str
            The entry's name.
        data : bytes
            The rendered figure.
        """
        self.entries[entry] = data

    def facts(self, name: str, compute: Callable[[], Any]) -> Any:
        """``compute()`` read back from JSON, as the cache gives it (nothing kept).

        Parameters
        ----------
        name : str
            The value's name (unused: nothing is kept).
        compute : callable
            Returns a value JSON can hold.
        """
        self.drawn += 1
        return json.loads(json.dumps(compute(), allow_nan=True))

    def summary(self) -> str:
        """One line: how many files were made, none kept."""
        return f"figures: {self.drawn} file(s) made, none kept (--no-cache)"


class CachedFigure:
    """A matplotlib figure drawn only when one of its formats is not in the cache.

    The renderers of :mod:`smallpert.analysis.documents.figures` ask :meth:`rendered`;
    ``savefig`` and any other attribute draw the figure and are the drawn figure's.
    """

    def __init__(self, cache: FigureCache, name: str, draw: Callable[[], Any]) -> None:
        self.cache, self.name, self._draw = cache, name, draw
        self._figure: Any = None
        self._made: dict[str, bytes] | None = None  # what a child of the farm rendered

    @property
    def figure(self) -> Any:
        """The matplotlib figure, drawn on first use."""
        if self._figure is None:
            self._figure = self._draw()
        return self._figure

    def savefig(self, *arguments: Any, **options: Any) -> None:
        """matplotlib's ``savefig`` on the drawn figure (no cache: the caller's stream).

        Parameters
        ----------
        *arguments, **options
            Those of :meth:`matplotlib.figure.Figure.savefig`.
        """
        self.figure.savefig(*arguments, **options)

    def __getattr__(self, attribute: str) -> Any:
        if attribute.startswith("_"):
            raise AttributeError(attribute)
        return getattr(self.figure, attribute)

    def rendered(self, fmt: str, options: dict[str, Any],
                 render: Callable[[Any], bytes]) -> bytes:
        """The figure in ``fmt`` with ``options``: from the cache, or ``render(figure)``.

        Parameters
        ----------
        fmt : str
            The file format (``png``, ``svg``, ``pdf``).
        options : dict
            Everything else that changes the bytes (metadata, resolution); part of the
            entry's name.
        render : callable
            Renders the drawn matplotlib figure to bytes.
        """
        variant = hashlib.sha256(repr(sorted(options.items())).encode()).hexdigest()[:8]
        entry = f"{self.name}-{variant}.{fmt}"
        data = self.cache.lookup(entry)
        if data is not None:
            self.cache.reused += 1
            return data
        if self._made is None and self.cache.farm is not None:
            self._made = self.cache.farm.take(self) or {}
        data = (self._made or {}).pop(entry, None)
        if data is None:
            data = render(self.figure)
        self.cache.drawn += 1
        self.cache.store(entry, data)
        return data


def _store(path: Path, data: bytes) -> None:
    """Write ``path`` whole (a temporary name, then renamed); nothing if it cannot be."""
    temporary = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        temporary.write_bytes(data)
        os.replace(temporary, path)
    except OSError:
        try:
            temporary.unlink()
        except OSError:
            pass
