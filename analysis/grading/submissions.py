"""Finding a class's submissions and checking each, on every core.

A submission is a hand file (``.toml``) or a MATLAB/Octave script (``.m``, with its
``.verify.toml`` beside it when it has one) anywhere under the submissions folder. A file
directly in the folder is named by its file name; one in a subfolder by the subfolder's
name, the student's (``alice/hw3.m`` is alice's). Each is checked exactly as
``smallpert verify FILE AIRCRAFT`` checks it; a malformed one is a result with its one-line
error, and never stops the batch.

The work runs in a process pool, one worker per available core (forked after the derived
forms are loaded, so that each worker starts with them), as the loop design does.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import time
from collections.abc import Callable, Mapping
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from smallpert.analysis.cores import usable_cores
from smallpert.analysis.errors import SmallpertError, printable

__all__ = ["MAX_SECONDS", "MAX_SUBMISSIONS", "Graded", "Submission", "find_submissions",
           "grade_all", "grade_one"]

#: Submissions graded at most in one batch.
MAX_SUBMISSIONS = 5000
#: Seconds one submission may take; beyond, it is a row with that error and the batch goes on.
MAX_SECONDS = 120.0
_SIDECAR = ".verify.toml"
_SUFFIXES = (".toml", ".m")


@dataclass(frozen=True)
class Submission:
    """One file to grade: its path, its path relative to the folder, and the student."""

    path: Path
    file: str
    student: str


@dataclass
class Graded:
    """The result of one submission: the report (``Report.to_dict()``) or the error."""

    submission: Submission
    report: dict[str, Any] | None = None
    error: str = ""
    notes: list[str] = field(default_factory=list)
    seconds: float = 0.0

    @property
    def passes(self) -> bool:
        """Whether the submission was read and every set passes."""
        return self.report is not None and bool(self.report["passes"])


def find_submissions(folder: str | Path) -> list[Submission]:
    """Every ``.toml`` and ``.m`` file under ``folder`` (not the scripts' ``.verify.toml``
    files, nor hidden files or folders), in sorted order; SmallpertError if there are none.

    Parameters
    ----------
    folder : str or Path
        The folder of submissions.

    Examples
    --------
    >>> import tempfile
    >>> root = Path(tempfile.mkdtemp())
    >>> (root / "alice").mkdir()
    >>> _ = (root / "alice" / "hw.m").write_text("A = 1;")
    >>> _ = (root / "alice" / "hw.verify.toml").write_text("")
    >>> _ = (root / "bob.toml").write_text("")
    >>> [(s.file, s.student) for s in find_submissions(root)]
    [('alice/hw.m', 'alice'), ('bob.toml', 'bob')]
    """
    root = Path(folder)
    if not root.is_dir():
        raise SmallpertError(f"{printable(str(folder))}: expected a folder of submissions "
                             "(.toml hand files or .m scripts)")
    found: list[Submission] = []
    for directory, subdirectories, files in os.walk(root):
        subdirectories[:] = sorted(d for d in subdirectories if not d.startswith("."))
        for name in sorted(files):
            path = Path(directory) / name
            if name.startswith(".") or name.endswith(_SIDECAR) or \
                    not name.lower().endswith(_SUFFIXES) or path.is_symlink() \
                    or not path.is_file():
                continue
            relative = path.relative_to(root)
            student = relative.parts[0] if len(relative.parts) > 1 else path.stem
            found.append(Submission(path, relative.as_posix(), student))
            if len(found) > MAX_SUBMISSIONS:
                raise SmallpertError(f"{printable(str(folder))}: more than {MAX_SUBMISSIONS} "
                                     "submissions")
    if not found:
        raise SmallpertError(f"{printable(str(folder))}: no submissions (.toml hand files or "
                             ".m scripts) in it")
    return sorted(found, key=lambda s: s.file)


# Set in each worker (and in the parent) by _prepare: the derived forms and the options.
_STATE: dict[str, Any] = {}


def _prepare(values: Mapping[str, float] | None, matrices: Mapping[str, Mapping[str, str]],
             names: Mapping[str, str]) -> None:
    from smallpert.derivation.verify.expected import expected_from_emitted

    if "forms" not in _STATE:
        _STATE["forms"] = expected_from_emitted()
    _STATE.update(values=values, matrices=matrices, names=names)


def grade_one(submission: Submission) -> Graded:
    """Check one submission as ``smallpert verify`` does (after :func:`grade_all`'s setup).

    A malformed file, a refused script or any failure of the check is the result's
    ``error``, one line, never an exception.

    Parameters
    ----------
    submission : Submission
        The submission to check.
    """
    from smallpert.derivation.verify.compare import VerifyError, compare_hand_file
    from smallpert.derivation.verify.expressions import ExpressionError
    from smallpert.derivation.verify.hand_file import HandFileError, read_hand_file
    from smallpert.derivation.verify.script_file import verify_script
    from smallpert.derivation.verify.script_tokens import ScriptError

    start = time.perf_counter()
    forms, values = _STATE["forms"], _STATE["values"]
    graded = Graded(submission)
    label = submission.file
    previous = _alarm(MAX_SECONDS)
    try:
        if submission.path.suffix.lower() == ".m":
            report = verify_script(submission.path, values, matrices=_STATE["matrices"],
                                   names=_STATE["names"], forms=forms)
        else:
            report = compare_hand_file(read_hand_file(submission.path, forms), forms, values)
        graded.report = report.to_dict()
    except (HandFileError, VerifyError, ExpressionError, ScriptError) as error:
        graded.error = printable(str(error).replace(str(submission.path), label), limit=400)
    except RecursionError:
        graded.error = f"{label}: nested too deeply to be read"
    except _TooLong:
        graded.error = f"{label}: the check took more than {MAX_SECONDS:g} s and was stopped"
    except Exception as error:  # noqa: BLE001 - one bad submission never stops the batch
        graded.error = printable(f"{label}: could not be checked ({type(error).__name__}: "
                                 f"{error})", limit=400)
    finally:
        _alarm(0.0, previous)
    graded.seconds = time.perf_counter() - start
    return graded


class _TooLong(BaseException):
    """Raised in a submission's check when its time is up (a BaseException, so that no
    ``except Exception`` on the way swallows it)."""


def _raise_too_long(_signum: int, _frame: object) -> None:
    raise _TooLong


def _alarm(seconds: float, restore: Any = None) -> Any:
    """Arm (or, with 0, disarm) a timer that interrupts one submission's check; return the
    handler it replaced. Without SIGALRM (not POSIX) there is no limit."""
    if not hasattr(signal, "setitimer"):
        return None
    if seconds > 0:
        previous = signal.signal(signal.SIGALRM, _raise_too_long)
        signal.setitimer(signal.ITIMER_REAL, seconds)
        return previous
    signal.setitimer(signal.ITIMER_REAL, 0)
    if restore is not None:
        signal.signal(signal.SIGALRM, restore)
    return None


def grade_all(submissions: list[Submission], values: Mapping[str, float] | None, *,
              matrices: Mapping[str, Mapping[str, str]] | None = None,
              names: Mapping[str, str] | None = None, workers: int | None = None,
              progress: Callable[[Graded, int, int], None] | None = None) -> list[Graded]:
    """Grade every submission, in ``workers`` processes (default: one per core).

    ``values`` are the aircraft values (None: symbolic and random points only);
    ``matrices`` and ``names`` apply to every script (each script's ``.verify.toml``
    fills in what they leave out); ``progress(graded, done, total)`` is called as each
    one finishes. The results are in the order of ``submissions``.

    Parameters
    ----------
    submissions : list of Submission
        The submissions to grade (:func:`find_submissions`).
    values : mapping of str to float or None
        The aircraft values to compare at, or None for symbolic and random points only.
    matrices : mapping of str to mapping of str to str, optional
        The scripts' matrix names per set, applied to every script.
    names : mapping of str to str, optional
        The scripts' variable names for the model's symbols, applied to every script.
    workers : int, optional
        The number of processes (default: one per core, at most one per submission).
    progress : callable, optional
        Called as ``progress(graded, done, total)`` as each submission finishes.
    """
    _prepare(values, dict(matrices or {}), dict(names or {}))
    count = max(1, min(workers or usable_cores(), len(submissions)))
    results: dict[int, Graded] = {}

    def finished(index: int, graded: Graded) -> None:
        results[index] = graded
        if progress is not None:
            progress(graded, len(results), len(submissions))

    if count == 1:
        for index, submission in enumerate(submissions):
            finished(index, grade_one(submission))
    else:
        # Forked workers inherit the loaded forms and sympy (no re-import per worker).
        context = multiprocessing.get_context(
            "fork" if "fork" in multiprocessing.get_all_start_methods() else "spawn")
        with ProcessPoolExecutor(max_workers=count, mp_context=context,
                                 initializer=_prepare,
                                 initargs=(values, dict(matrices or {}), dict(names or {}))
                                 ) as pool:
            futures = {pool.submit(grade_one, s): i for i, s in enumerate(submissions)}
            for future in as_completed(futures):
                finished(futures[future], future.result())
    return [results[index] for index in range(len(submissions))]
