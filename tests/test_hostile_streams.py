"""Hostile streams and signals: closed and full outputs, odd encodings, Ctrl-C mid-run.

A reader that went away (a pipe closed before the program writes) is not the program's
error: status 1, nothing on standard error. A standard output on a full device, or closed
altogether, is one line on standard error and status 1; a closed or full standard error
changes the message only, never the status nor standard output. An ASCII-only output shows
escapes instead of failing. Ctrl-C (SIGINT) sent to ``analyze --out``, ``control --out``
and ``derive`` once they are computing or writing ends them with status 130 and one line,
and leaves the previous output set as it was.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from hostile import (
    INTERRUPTED,
    ROOT,
    SWAPS,
    Outcome,
    assert_clean_error,
    assert_no_traceback,
    copy_tree,
    environment,
    force_swap,
    nonfinite_tokens,
    run_cli,
    snapshot,
)

COMMANDS = {
    "modes": ["modes", "f104a"],
    "modes --json": ["modes", "f104a", "--json"],
    "data show": ["data", "show", "f104a"],
    "data check --json": ["data", "check", "nt33a", "--json"],
    "tf": ["tf", "f104a", "--input", "delta_a", "--output", "phi"],
    "trim --json": ["trim", "f104a", "--json"],
    "linearize": ["linearize", "nt33a"],
    "analyze --out": ["analyze", "f104a", "--no-figures", "--out", "OUT"],
}


def _arguments(name: str, tmp_path: Path) -> list[str]:
    return [str(tmp_path / "out") if a == "OUT" else a for a in COMMANDS[name]]


def _run(arguments: list[str], stdout, *, stderr=subprocess.PIPE, env=None) -> Outcome:
    process = subprocess.run([sys.executable, "-m", "smallpert.analysis.cli", *arguments], cwd=ROOT,
                             env=env or environment(), stdout=stdout, stderr=stderr,
                             stdin=subprocess.DEVNULL, timeout=300, check=False)
    return Outcome(process.returncode, "", (process.stderr or b"").decode("utf-8",
                                                                            "replace"))


@pytest.mark.parametrize("name", COMMANDS)
def test_reader_gone_before_the_first_line_is_silent(name, tmp_path):
    read, write = os.pipe()
    os.close(read)  # `smallpert ... | true`: the reader exits before anything is written
    try:
        outcome = _run(_arguments(name, tmp_path), write)
    finally:
        os.close(write)
    assert outcome.status == 1, outcome.stderr
    assert outcome.stderr == ""


FINISHED_RUNS = {
    # more than a pipe's buffer of standard output
    "modes --json": ["modes", "nt33a", "--json"],
    # figures drawn by forked children (the farm), an output set written
    "analyze --no-cache --out": ["analyze", "nt33a", "--no-cache", "--out", "OUT"],
    # the loops designed in a process pool, the farm, the nonlinear study
    "handout --no-cache --out": ["handout", "nt33a", "--no-cache", "--out", "OUT"],
}


@pytest.mark.parametrize("destination", ["pipe", "file"])
@pytest.mark.parametrize("name", [pytest.param(name, marks=[] if name.startswith("modes")
                                               else [pytest.mark.slow])
                                  for name in FINISHED_RUNS])
def test_a_finished_run_leaves_with_its_whole_output_written(name, destination, tmp_path,
                                                             capsys):
    # A command that succeeded leaves without the interpreter's finalization (cli.run,
    # os._exit): what it printed must all be out first, to a pipe as to a file, and the
    # status be 0; the same standard output and error as main() prints in this process.
    from smallpert.analysis.cli import main

    arguments = [str(tmp_path / "out") if a == "OUT" else a for a in FINISHED_RUNS[name]]
    assert main(arguments) == 0
    expected = capsys.readouterr()
    assert expected.out
    if name == "modes --json":
        assert len(expected.out.encode()) > 8192  # more than one buffer: the last flushed too
    command = [sys.executable, "-m", "smallpert.analysis.cli", *arguments]
    if destination == "pipe":
        process = subprocess.run(command, cwd=ROOT, env=environment(), capture_output=True,
                                 timeout=300, check=False)
        status, written, said = process.returncode, process.stdout, process.stderr
    else:
        path, errors = tmp_path / "stdout", tmp_path / "stderr"
        with path.open("wb") as file, errors.open("wb") as error_file:
            status = subprocess.run(command, cwd=ROOT, env=environment(), stdout=file,
                                    stderr=error_file, timeout=300, check=False).returncode
        written, said = path.read_bytes(), errors.read_bytes()
    assert status == 0
    assert written == expected.out.encode()
    assert said == expected.err.encode()


@pytest.mark.parametrize("name", COMMANDS)
def test_full_standard_output_is_one_line(name, tmp_path):
    with open("/dev/full", "wb") as full:
        outcome = _run(_arguments(name, tmp_path), full)
    assert_clean_error(outcome, 1, f"smallpert {name.split()[0]}: error: cannot write the "
                                   "standard output (No space left on device)")
    if name == "analyze --out":  # the report itself was written before the summary lines
        assert (tmp_path / "out" / "report.md").is_file()


def _shell(redirection: str, arguments: list[str]) -> Outcome:
    """The program under ``sh`` with a redirection of its own (``>&-``, ``2>&-``, ...)."""
    result = subprocess.run(["sh", "-c", f'exec "$@" {redirection}', "sh", sys.executable,
                             "-m", "smallpert.analysis.cli", *arguments], cwd=ROOT,
                            env=environment(),
                            capture_output=True, text=True, timeout=300, check=False)
    return Outcome(result.returncode, result.stdout, result.stderr)


@pytest.mark.parametrize("arguments", [["modes", "f104a"], ["tf", "f104a", "--input",
                                                             "delta_e", "--output", "q"]],
                         ids=["modes", "tf"])
def test_closed_standard_output_is_one_line(arguments):
    outcome = _shell(">&-", arguments)
    assert_clean_error(outcome, 1, "the standard output is closed")


STDERR_CASES = [
    ("closed", "2>&-", ["modes", "no-such-aircraft"], 2),
    ("full", "2>/dev/full", ["modes", "no-such-aircraft"], 2),
    ("full, usage error", "2>/dev/full", ["modes", "f104a", "--use", "neither"], 2),
    ("closed, usage error", "2>&-", ["tf", "f104a"], 2),
    ("full, success", "2>/dev/full", ["modes", "f104a", "--json"], 0),
]


@pytest.mark.parametrize("case, redirection, arguments, status", STDERR_CASES,
                         ids=[c[0] for c in STDERR_CASES])
def test_closed_or_full_standard_error_changes_only_the_message(case, redirection,
                                                                arguments, status):
    outcome = _shell(redirection, arguments)
    assert outcome.status == status
    assert "error" not in outcome.stdout and "Traceback" not in outcome.stdout
    assert (outcome.stdout == "") == (status != 0)


@pytest.mark.parametrize("arguments", [["modes", "f104a"], ["data", "show", "f104a"],
                                       ["tf", "f104a", "--input", "delta_e", "--output",
                                        "theta"]], ids=["modes", "data show", "tf"])
def test_ascii_only_standard_output_shows_escapes(arguments):
    outcome = run_cli(arguments, env=environment(PYTHONIOENCODING="ascii"))
    assert_no_traceback(outcome)
    assert outcome.status == 0, outcome.stderr
    assert outcome.stdout.isascii() and "\\u" in outcome.stdout
    assert not nonfinite_tokens(outcome.stdout)


# ---- Ctrl-C -------------------------------------------------------------------------------

def _cpu_seconds(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _interrupt(arguments: list[str], ready, *, cwd: Path = ROOT, tree: Path = ROOT,
               sig: int = signal.SIGINT) -> Outcome:
    """Start the program, wait until ``ready(pid)``, send ``sig``, collect the outcome."""
    if not Path("/proc/self/stat").exists():
        pytest.skip("needs /proc to see that the program is computing")
    process = subprocess.Popen([sys.executable, "-m", "smallpert.analysis.cli", *arguments],
                               cwd=cwd,
                               env=environment(tree), stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 240
        while not ready(process.pid):
            assert process.poll() is None, "finished before it could be interrupted"
            assert time.monotonic() < deadline, "never became ready"
            time.sleep(0.005)
        process.send_signal(sig)
        stdout, stderr = process.communicate(timeout=240)
    finally:
        if process.poll() is None:
            process.kill()
            process.communicate()
    return Outcome(process.returncode, stdout, stderr)


def _computing(seconds: float):
    return lambda pid: _cpu_seconds(pid) >= seconds


def _staging(directory: Path):
    return lambda _pid: any(directory.parent.glob(f".{directory.name}.smallpert-new-*"))


@pytest.fixture(scope="module")
def previous_set(tmp_path_factory) -> dict[str, bytes]:
    """A report set written earlier (F-104A, no figures): what Ctrl-C must leave."""
    out = tmp_path_factory.mktemp("previous") / "report"
    assert run_cli(["analyze", "f104a", "--no-figures", "--out", str(out)]).status == 0
    return snapshot(out)


def _with_previous(out: Path, files: dict[str, bytes]) -> Path:
    out.mkdir()
    for name, data in files.items():
        (out / name).write_bytes(data)
    return out


# When to interrupt: once the staging directory exists (writing); after so many seconds of
# the program's own CPU time (control: its imports take about 1 s); or after so many with
# no staging directory yet (before writing: analyze stages its set after about 0.85 s of
# CPU, most of it imports, and draws its figures in child processes).
INTERRUPTIONS = [
    ("analyze --out while writing figures", ["analyze", "nt33a", "--out", "OUT"], "staging"),
    ("analyze --out before writing", ["analyze", "nt33a", "--out", "OUT"], "before:0.3"),
    ("control --out while designing", ["control", "nt33a", "--out", "OUT"], "2.5"),
]


@pytest.mark.parametrize("case, arguments, when", INTERRUPTIONS,
                         ids=[c[0] for c in INTERRUPTIONS])
def test_ctrl_c_leaves_the_previous_output_set(case, arguments, when, tmp_path,
                                               previous_set):
    out = _with_previous(tmp_path / "report", previous_set)
    command = [str(out) if a == "OUT" else a for a in arguments]
    if when == "staging":
        ready = _staging(out)
    elif when.startswith("before:"):
        busy, staged = _computing(float(when[7:])), _staging(out)

        def ready(pid: int) -> bool:
            return busy(pid) and not staged(pid)
    else:
        ready = _computing(float(when))
    outcome = _interrupt(command, ready)
    line = assert_clean_error(outcome, INTERRUPTED, f"smallpert {arguments[0]}: interrupted")
    assert "left as it was" in line
    assert snapshot(out) == previous_set
    assert not any(tmp_path.glob(".report.smallpert-*")), "staging left behind"


# A Ctrl-C that arrives while Python runs the handlers of os.fork (a process pool starting
# its workers, as control does) is reported by Python as "Exception ignored" and dropped:
# once, such a run went on, replaced its output and exited 0. Made deterministic here: the
# analysis forks once while it writes its set, and SIGINT arrives inside the fork handler.
_DROPPED_INTERRUPT = """
import os, signal, sys
sent = []
def interrupt_once():
    if not sent:
        sent.append(1)
        os.kill(os.getpid(), signal.SIGINT)
        for _ in range(1000):   # the handler runs here, between bytecodes of this function
            pass
os.register_at_fork(after_in_parent=interrupt_once)
import smallpert.analysis.output
from smallpert.analysis.cli import main
write = smallpert.analysis.output.OutputSet.write_text
def forking_write(self, name, text):
    pid = os.fork()
    if pid == 0:
        os._exit(0)
    os.waitpid(pid, 0)
    return write(self, name, text)
smallpert.analysis.output.OutputSet.write_text = forking_write
sys.exit(main(sys.argv[1:]))
"""


def test_ctrl_c_dropped_by_python_in_a_fork_handler_still_stops_the_run(tmp_path,
                                                                       previous_set):
    out = _with_previous(tmp_path / "report", previous_set)
    done = subprocess.run([sys.executable, "-c", _DROPPED_INTERRUPT, "analyze", "nt33a",
                           "--no-figures", "--out", str(out)], cwd=ROOT, capture_output=True,
                          text=True, timeout=120)
    outcome = Outcome(done.returncode, done.stdout, done.stderr)
    line = assert_clean_error(outcome, INTERRUPTED, "smallpert analyze: interrupted")
    assert "left as it was" in line
    assert snapshot(out) == previous_set
    assert not any(tmp_path.glob(".report.smallpert-*")), "staging left behind"


def test_ctrl_c_during_derive_leaves_generated(tmp_path):
    tree = copy_tree(tmp_path / "tree")
    before = snapshot(tree / "generated")
    outcome = _interrupt(["derive"], _computing(0.6), cwd=tree, tree=tree)
    assert_clean_error(outcome, INTERRUPTED, "smallpert derive: interrupted")
    assert snapshot(tree / "generated") == before
    assert not any(tree.glob(".generated.smallpert-*"))


@pytest.mark.parametrize("swap", SWAPS)
def test_terminated_while_writing_leaves_the_old_set_and_the_next_run_cleans(tmp_path,
                                                                           previous_set,
                                                                           swap, monkeypatch):
    # SIGTERM is not caught: the process ends at once, like a kill; the staging directory
    # it leaves is removed by the next writer, which swaps its set in by either way.
    force_swap(monkeypatch, swap)
    out = _with_previous(tmp_path / "report", previous_set)
    outcome = _interrupt(["analyze", "nt33a", "--out", str(out)], _staging(out),
                         sig=signal.SIGTERM)
    assert outcome.status == -signal.SIGTERM
    assert snapshot(out) == previous_set
    assert run_cli(["analyze", "f104a", "--no-figures", "--out", str(out)]).status == 0
    assert snapshot(out) == previous_set
    assert not any(tmp_path.glob(".report.smallpert-*"))
