"""The ``smallpert`` command line program."""

from __future__ import annotations

import argparse
import errno
import gc
import importlib
import os
import sys
from collections.abc import Sequence
from typing import NoReturn

from smallpert.analysis import interrupts
from smallpert.analysis.errors import SmallpertError, printable

__all__ = ["COMMAND_MODULES", "build_parser", "main", "run"]

# Sub-command modules under smallpert.analysis.commands, in the order ``smallpert --help`` lists
# them.
COMMAND_MODULES: tuple[str, ...] = (
    "analyze", "modes", "tf",
    "data",
    "trim", "linearize", "validity",
    "control", "sweep",
    "verify",
    "handout", "explore",
    "derive",
)


class _Parser(argparse.ArgumentParser):
    """argparse's parser with a usage error in one line, the offending flag named in it.

    argparse prints the whole usage before the error; the usage is what ``--help`` is for.
    Sub-command parsers are of the same class (argparse makes them so).
    """

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {printable(message, limit=400)} "
                     f"(see: {self.prog} --help)\n")


def _version() -> str:
    """The installed distribution's version (pyproject.toml's, through its metadata)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("smallpert")
    except PackageNotFoundError:  # run from a source tree that was never installed
        return "(not installed)"


class _VersionAction(argparse.Action):
    """``--version``: the version read when asked, not at every start.

    Reading the distribution's metadata imports :mod:`importlib.metadata` (and the email
    parser behind it), a cost every command would otherwise pay before it starts.
    """

    def __init__(self, option_strings: list[str], dest: str = argparse.SUPPRESS,
                 default: str = argparse.SUPPRESS, help: str | None = None) -> None:
        super().__init__(option_strings=option_strings, dest=dest, default=default,
                         nargs=0, help=help or "show program's version number and exit")

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace,
                 values: object, option_string: str | None = None) -> NoReturn:
        parser._print_message(f"smallpert {_version()}\n", sys.stdout)
        parser.exit()


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """Return the argument parser with every sub-command registered, or only ``only``.

    Parameters
    ----------
    only : str, optional
        A name of :data:`COMMAND_MODULES`: register that sub-command alone (what a run of
        it parses; the others' parsers are not built). Default: all of them.
    """
    parser = _Parser(
        prog="smallpert",
        description="Aircraft small-perturbation analysis: derive, analyse, trim, control.",
    )
    parser.add_argument("--version", action=_VersionAction)
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name in COMMAND_MODULES if only is None else (only,):
        importlib.import_module(f"smallpert.analysis.commands.{name}").register(subparsers)
    return parser


def _silence_stdout() -> None:
    """Point stdout at the null device, so that the interpreter's final flush stays quiet."""
    try:
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    except (OSError, ValueError):  # stdout closed altogether
        pass


def _say(line: str) -> None:
    """Print one line on standard error; nothing if it cannot be written (full, closed)."""
    try:
        print(line, file=sys.stderr, flush=True)
    except (OSError, ValueError):
        pass


def _prepare_streams() -> bool:
    """Make the standard streams safe to print to; False if standard output is closed.

    A closed standard error (``2>&-``) becomes the null device, so that messages are lost
    rather than printed on standard output (print's fallback for a missing stream); text
    the output encoding cannot show (ω on an ASCII terminal) is written as escapes.
    """
    if sys.stderr is None:
        sys.stderr = open(os.devnull, "w", encoding="utf-8")
    if sys.stdout is None:
        return False
    for stream in (sys.stdout, sys.stderr):
        reconfigure = getattr(stream, "reconfigure", None)
        if reconfigure is not None:
            try:
                reconfigure(errors="backslashreplace")
            except (OSError, ValueError):
                pass
    return True


def main(argv: Sequence[str] | None = None) -> int:
    """Run the program; user mistakes print one line on standard error and return 2.

    Ctrl-C ends it with status 130 and one line (an output set being written is left as it
    was: :mod:`smallpert.analysis.output`); a closed pipe on standard output is not an error of ours
    (silent, status 1); a standard output that cannot be written (a full disk) or is closed
    is one line and status 1. A standard error that cannot be written changes nothing but
    the message.

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments after the program name (default ``sys.argv[1:]``).
    """
    if not _prepare_streams():
        _say("smallpert: error: the standard output is closed: expected a terminal, file or "
             "pipe to print on")
        return 1
    arguments = list(sys.argv[1:] if argv is None else argv)
    try:
        # A run of one command builds that command's parser only; anything else (no
        # command, --help, --version, a misspelt name) gets all of them.
        parser = build_parser(arguments[0] if arguments and arguments[0] in COMMAND_MODULES
                              else None)
        args = parser.parse_args(arguments)
        _refuse_empty_values(parser, args)
    except SystemExit as done:  # --help, or a usage error already printed in one line
        return done.code if isinstance(done.code, int) else 2
    except KeyboardInterrupt:
        _say("smallpert: interrupted")
        return 130
    try:
        with interrupts.watching():
            status = int(args.func(args) or 0)
            interrupts.check()  # a Ctrl-C that Python dropped on its way (see interrupts)
        sys.stdout.flush()
        return status
    except SmallpertError as error:
        # One line whatever the message holds: control and separator characters escaped.
        _say(f"smallpert {args.command}: error: {printable(str(error), limit=4000)}")
        return error.status
    except KeyboardInterrupt:
        _say(f"smallpert {args.command}: interrupted; an output set not yet complete was "
             "left as it was")
        return 130
    except BrokenPipeError:
        # The reader went away (``smallpert modes f104a | head``): not an error of ours.
        _silence_stdout()
        return 1
    except OSError as error:
        if error.filename is None and error.errno in (errno.ENOSPC, errno.EIO, errno.EBADF,
                                                      errno.EDQUOT):
            _silence_stdout()
            _say(f"smallpert {args.command}: error: cannot write the standard output "
                 f"({error.strerror})")
            return 1
        if error.filename is not None:
            # A path the system refused (a name too long, a folder that vanished): named,
            # with the system's reason, in one line.
            _say(f"smallpert {args.command}: error: {printable(str(error.filename), limit=80)}: "
                 f"{error.strerror or error}")
            return 2
        raise


def _refuse_empty_values(parser: argparse.ArgumentParser, args: argparse.Namespace) -> None:
    """A usage error for a flag given an empty value (``--save ''``, ``--dask ''``).

    No flag of the program means anything by an empty string; taking it as "not given"
    would silently skip what was asked for.
    """
    commands = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    sub = commands.choices[args.command]
    for action in sub._actions:
        if not action.option_strings or action.nargs == 0:
            continue
        value = getattr(args, action.dest, None)
        values = value if isinstance(value, list) else [value]
        if any(isinstance(v, str) and not v.strip() for v in values) and value != action.default:
            sub.error(f"{action.option_strings[-1]} {values[0]!r}: expected a value")


#: Commands that end with nothing left to finalize: every output set is complete and
#: closed, every process pool shut down and waited for. They leave as :func:`run` says.
#: (``sweep`` is not among them: Dask's clients and clusters register exit handlers of
#: their own.)
FINISHED_AT_RETURN = frozenset(COMMAND_MODULES) - {"sweep"}


#: Commands run with the cyclic garbage collector off (from :func:`run` only, for the
#: process's life): their work is symbolic, sympy expressions are trees that hold no cycle,
#: and what they compute is bounded by the model or the file given. The collector's passes
#: over sympy's import and the derivation free nothing (measured: ``smallpert derive`` and
#: ``smallpert verify`` about 4 % and 7 % sooner, 2 MB more at the peak). Commands that
#: draw figures are not among them: matplotlib's figures are freed only by the collector.
COLLECTOR_OFF = frozenset({"derive", "verify"})


def _nothing_running() -> bool:
    """No other thread and no child process of multiprocessing still alive (a command
    that left one is given the interpreter's finalization, which waits for it)."""
    import threading

    processes = sys.modules.get("multiprocessing")
    return threading.active_count() == 1 and not (processes and processes.active_children())


def run() -> NoReturn:
    """The program's entry point: :func:`main`, its status given to the operating system.

    A run of a command of :data:`FINISHED_AT_RETURN` that succeeded with nothing left
    running (no other thread, no child process), and an interrupted run (status 130),
    leave directly (``os._exit``, after flushing both streams), without
    the interpreter's finalization: freeing a derivation's sympy expressions object by
    object takes a fifth of a second that the operating system spends at once (measured:
    ``smallpert derive`` 0.2 s, ``control`` 0.2 s, ``verify`` 0.05-0.1 s sooner). An
    interrupted run's status must be handed over so anyway: seen here, CPython could
    otherwise end a run that caught its Ctrl-C and returned 130 by re-raising SIGINT at
    exit (status -2), after a process pool's fork had met the signal. Nothing is left to
    finalize in either case: the pools are shut down and every output set is either the
    previous one or complete. A command of :data:`COLLECTOR_OFF` runs with the cyclic
    garbage collector off.
    """
    arguments = sys.argv[1:]
    if arguments[:1] and arguments[0] in COLLECTOR_OFF:
        gc.disable()
    status = main(arguments)
    if status == 130 or (status == 0 and arguments[:1]
                         and arguments[0] in FINISHED_AT_RETURN and _nothing_running()):
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except (OSError, ValueError):
                pass
        os._exit(status)
    sys.exit(status)


if __name__ == "__main__":
    run()
