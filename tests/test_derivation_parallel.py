"""The derivation on two processes gives what it gives on one, and survives a lost child.

:func:`smallpert.derivation.parallel.both` runs one part in a forked child; the files of
``smallpert derive`` must not depend on which process derived what, so the two routes
(``processes=1``, everything here, and ``processes=2``) are compared byte for byte.
"""

from __future__ import annotations

import os

import pytest

from smallpert.derivation import parallel
from smallpert.derivation.derive import render
from smallpert.derivation.force_model import ForceModel

forking = pytest.mark.skipif(not hasattr(os, "fork"), reason="os.fork is POSIX-only")


@forking
def test_the_second_part_runs_in_another_process():
    here, there = parallel.both(os.getpid, os.getpid)
    assert here == os.getpid()
    assert there != os.getpid()


def test_one_process_runs_both_parts_here():
    assert parallel.both(os.getpid, os.getpid, processes=1) == (os.getpid(), os.getpid())


@forking
def test_a_part_failing_only_in_the_child_is_run_again_here():
    parent = os.getpid()

    def there() -> str:
        if os.getpid() != parent:
            raise RuntimeError("lost in the child")
        return "computed here"

    assert parallel.both(lambda: 1, there) == (1, "computed here")


def test_an_error_of_the_second_part_is_raised_here():
    def there() -> None:
        raise ValueError("bad model")

    with pytest.raises(ValueError, match="bad model"):
        parallel.both(lambda: 1, there)


@forking
def test_an_error_here_leaves_no_child_behind(monkeypatch):
    children = []
    fork = os.fork

    def recording_fork() -> int:
        pid = fork()
        if pid:
            children.append(pid)
        return pid

    monkeypatch.setattr(parallel.os, "fork", recording_fork)

    def here() -> None:
        raise KeyError("here")

    with pytest.raises(KeyError):
        parallel.both(here, lambda: 2)
    assert len(children) == 1
    with pytest.raises(ChildProcessError):  # killed and reaped: no such child any more
        os.waitpid(children[0], os.WNOHANG)


@forking
def test_two_processes_render_the_same_files_as_one(tmp_path, monkeypatch):
    # The same files; and the child's forms were derived once, in the child (a child that
    # never delivered would leave them to this process, and the files the same).
    from smallpert.derivation import derive

    log = tmp_path / "shares"
    share = derive._share

    def recorded(force_model, names, other_files):
        with log.open("a") as file:
            file.write(f"{os.getpid()} {','.join(names)}\n")
        return share(force_model, names, other_files)

    model = ForceModel(frozenset({"Mwdot", "Xq"}))
    monkeypatch.setattr(derive, "_share", recorded)
    forked = render(model, processes=2)
    runs = [line.split() for line in log.read_text().splitlines()]
    child = [pid for pid, names in runs if names == ",".join(derive.CHILD_FORMS)]
    assert len(child) == 1 and int(child[0]) != os.getpid()
    assert forked == render(model, processes=1)


@forking
def test_with_a_failing_fork_both_parts_run_here(monkeypatch):
    def no_fork() -> int:
        raise BlockingIOError(11, "Resource temporarily unavailable")

    descriptors = len(os.listdir("/proc/self/fd")) if os.path.isdir("/proc/self/fd") else None
    monkeypatch.setattr(parallel.os, "fork", no_fork)
    assert parallel.both(os.getpid, lambda: "there") == (os.getpid(), "there")
    if descriptors is not None:  # the pipe's two ends closed again
        assert len(os.listdir("/proc/self/fd")) == descriptors


def test_without_fork_both_parts_run_here_in_turn(monkeypatch):
    # A platform without os.fork (Windows): the child's part is run in this process.
    monkeypatch.delattr(parallel.os, "fork", raising=False)
    order = []
    here = parallel.both(lambda: order.append("here") or os.getpid(),
                         lambda: order.append("there") or os.getpid())
    assert here == (os.getpid(), os.getpid())
    assert order == ["here", "there"]


def test_without_fork_render_gives_the_files_of_two_processes(monkeypatch):
    model = ForceModel(frozenset({"Mwdot", "Xq"}))
    forked = render(model, processes=2)
    monkeypatch.delattr(parallel.os, "fork", raising=False)
    assert render(model, processes=2) == forked
