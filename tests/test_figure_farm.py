"""Figures drawn in child processes: the same bytes as drawn here, and errors surface here."""

from __future__ import annotations

import multiprocessing
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from smallpert.analysis.aircraft import load_aircraft
from smallpert.analysis.documents.figure_cache import FigureCache, FigureMemory
from smallpert.analysis.documents.figure_farm import FigureFarm
from smallpert.analysis.documents.figures import figure_png, figure_svg
from smallpert.analysis.linear.condition import analyze_condition
from smallpert.analysis.reports import linear_report
from smallpert.analysis.reports.linear_report import report_figures, write_report

pytestmark = pytest.mark.skipif("fork" not in multiprocessing.get_all_start_methods(),
                                reason="the farm forks; elsewhere it draws in the program")


@pytest.fixture(scope="module")
def nt33a():
    return analyze_condition(load_aircraft("nt33a").condition())


def _files(directory):
    return {p.name: p.read_bytes() for p in directory.iterdir()}


def test_a_report_drawn_by_children_is_the_report_drawn_here(tmp_path, nt33a):
    # Route 1: every figure drawn and rendered in this process, without a cache. Route 2:
    # drawn by two children of a farm, this process drawing none (it would hold the drawn
    # figure). The two output sets must be the same bytes.
    write_report(nt33a, tmp_path / "here", fmt="md")
    farm = FigureFarm(("png", "svg"), workers=2)
    memory = FigureMemory(farm)
    with farm:
        write_report(nt33a, tmp_path / "farm", fmt="md", cache=memory)
    assert farm.active and farm.delivered == 4  # figure 1 ×2, the s-plane map, Bode
    assert _files(tmp_path / "farm") == _files(tmp_path / "here")
    assert memory.drawn == 8  # 4 figures × (PNG, SVG), each rendered once
    assert multiprocessing.active_children() == []


def test_the_disk_cache_with_a_farm_stores_what_the_children_drew(tmp_path, nt33a):
    store = tmp_path / "cache"
    with FigureFarm(("png", "svg")) as farm:
        first = FigureCache(("analyze", nt33a), directory=store, farm=farm)
        write_report(nt33a, tmp_path / "filled", fmt="md", cache=first)
    assert first.drawn == 8 and first.reused == 0
    with FigureFarm(("png", "svg")) as farm:  # all found: nothing is given to a child
        again = FigureCache(("analyze", nt33a), directory=store, farm=farm)
        write_report(nt33a, tmp_path / "reused", fmt="md", cache=again)
    assert again.drawn == 0 and again.reused == 8 and farm.delivered == 0
    assert _files(tmp_path / "reused") == _files(tmp_path / "filled")


def test_a_format_the_farm_was_not_asked_for_is_rendered_here(nt33a):
    # The children render SVG only; the PNG is drawn in this process, the same bytes.
    farm = FigureFarm(("svg",), workers=2)
    with farm:
        (figure, *_) = report_figures(nt33a, cache=FigureMemory(farm))
        svg, png = figure_svg(figure.source), figure_png(figure.source)
    (direct, *_) = report_figures(nt33a)
    assert farm.delivered == 1
    assert svg == figure_svg(direct.source) and png == figure_png(direct.source)


def _plain_figure():
    from matplotlib.figure import Figure

    figure = Figure(figsize=(2, 1))
    figure.add_subplot().plot([0.0, 1.0, 0.5])
    return figure


def test_a_figure_that_fails_in_a_child_raises_here(tmp_path):
    # The child fails first (it says so in the file), then the program draws the figure
    # itself and meets the error there.
    tried = tmp_path / "tried"

    def draw():
        with tried.open("a") as file:
            file.write(f"{os.getpid()}\n")
        raise ValueError("no data for this figure")

    with FigureFarm(("svg",), workers=2) as farm:
        memory = FigureMemory(farm)
        figure = memory.figure("broken", draw)
        other = memory.figure("plain", _plain_figure)  # a second figure: children start
        with pytest.raises(ValueError, match="no data for this figure"):
            figure_svg(figure)
        assert figure_svg(other) == figure_svg(_plain_figure())
    child, here = tried.read_text().split()
    assert child != here == str(os.getpid())
    assert farm.delivered == 1  # the plain one
    assert multiprocessing.active_children() == []


def test_a_child_that_dies_leaves_the_figure_to_be_drawn_here():
    # A child ending without a word (a crash) is not waited for beyond its end: the
    # program draws the figure itself, the same bytes.
    parent = os.getpid()

    def draw():
        if os.getpid() != parent:
            os._exit(3)
        return _plain_figure()

    with FigureFarm(("svg",), workers=2) as farm:
        memory = FigureMemory(farm)
        dying, other = memory.figure("dies", draw), memory.figure("plain", _plain_figure)
        assert figure_svg(dying) == figure_svg(_plain_figure()) == figure_svg(other)
    assert farm.delivered == 1
    assert multiprocessing.active_children() == []


def _titled(title):
    figure = _plain_figure()
    figure.suptitle(title)
    return figure


def test_while_the_program_waits_for_a_figure_ended_children_make_room(tmp_path):
    # Two workers, three figures: the first is drawn only once the third has started,
    # which needs the second's child, ended, to be collected while the program waits for
    # the first (the 60 s are a bound, not a measurement: the first says if it waited out).
    started = tmp_path / "third started"

    def first():
        deadline = time.monotonic() + 60.0
        while not started.exists() and time.monotonic() < deadline:
            time.sleep(0.01)
        return _titled("after the third" if started.exists() else "waited out")

    def third():
        started.touch()
        return _titled("third")

    with FigureFarm(("svg",), workers=2) as farm:
        memory = FigureMemory(farm)
        figures = [memory.figure("first", first), memory.figure("second", _plain_figure),
                   memory.figure("third", third)]
        svg = [figure_svg(figure) for figure in figures]
    assert farm.delivered == 3
    assert svg == [figure_svg(_titled("after the third")), figure_svg(_plain_figure()),
                   figure_svg(_titled("third"))]
    assert multiprocessing.active_children() == []


def test_a_figure_alone_is_drawn_here():
    with FigureFarm(("svg",), workers=2) as farm:
        figure = FigureMemory(farm).figure("alone", _plain_figure)
        assert multiprocessing.active_children() == []
        assert figure_svg(figure) == figure_svg(_plain_figure())
    assert farm.active and farm.delivered == 0


def test_what_was_printed_comes_out_once_and_children_inherit_matplotlib(tmp_path):
    # stdout to a file is block-buffered and each child flushes what it inherits when it
    # ends: the buffer must be empty when a child is forked (multiprocessing flushes it).
    # A fresh interpreter, which has not imported matplotlib: the farm imports it before
    # the first child, so that no child imports it again. Two children share the file, so
    # each writes its line in one system call: print's two writes could interleave.
    script = (
        "import os, sys\n"
        "from test_figure_farm import _plain_figure\n"
        "from smallpert.analysis.documents.figure_cache import FigureMemory\n"
        "from smallpert.analysis.documents.figure_farm import FigureFarm\n"
        "from smallpert.analysis.documents.figures import figure_svg\n"
        "def draw():\n"
        "    found = 'matplotlib.backends.backend_svg' in sys.modules\n"
        "    line = 'found matplotlib' if found else 'imports matplotlib'\n"
        "    os.write(sys.stdout.fileno(), (line + '\\n').encode())\n"
        "    return _plain_figure()\n"
        "print('printed before the farm', 'matplotlib' in sys.modules)\n"
        "with FigureFarm(('svg',), workers=2) as farm:\n"
        "    memory = FigureMemory(farm)\n"
        "    figures = [memory.figure(f'f{i}', draw) for i in range(3)]\n"
        "    [figure_svg(f) for f in figures]\n"
        "print('delivered', farm.delivered)\n")
    out = tmp_path / "out.txt"
    with out.open("w") as stream:
        subprocess.run([sys.executable, "-c", script], stdout=stream, check=True,
                       cwd=Path(__file__).parent,
                       env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)})
    assert out.read_text().splitlines() == ["printed before the farm False",
                                            *["found matplotlib"] * 3, "delivered 3"]


def test_a_report_whose_figure_fails_in_a_child_leaves_the_previous_one(tmp_path, nt33a,
                                                                         monkeypatch):
    # The error surfaces in the program, whose output set is then not committed: the
    # folder keeps the previous report, whole.
    out = tmp_path / "report"
    write_report(nt33a, out, fmt="md")
    before = _files(out)

    def broken(*arguments, **options):
        raise RuntimeError("the Bode plot cannot be drawn")

    monkeypatch.setattr(linear_report, "bode_figure", broken)
    farm = FigureFarm(("png", "svg"), workers=2)
    with farm, pytest.raises(RuntimeError, match="the Bode plot cannot be drawn"):
        write_report(nt33a, out, fmt="md", cache=FigureMemory(farm))
    assert _files(out) == before
    assert multiprocessing.active_children() == []


def test_one_worker_draws_everything_here_and_close_ends_unasked_children(nt33a):
    serial = FigureFarm(("svg",), workers=1)
    assert not serial.active
    (figure, *_) = report_figures(nt33a, cache=FigureMemory(serial))
    assert figure_svg(figure.source) == figure_svg(report_figures(nt33a)[0].source)
    assert serial.delivered == 0
    farm = FigureFarm(("svg",), workers=2)
    report_figures(nt33a, cache=FigureMemory(farm))  # given to children, never asked for
    assert len(farm._running) == 2  # (a child that has ended is only let go by close)
    farm.close()
    assert multiprocessing.active_children() == []


def test_children_of_a_killed_program_end_and_release_its_output(tmp_path):
    # The program is killed (SIGKILL) while two children hold large figures (more than a
    # pipe's buffer, so that sending blocks until someone reads). Each child must find its
    # pipe without a reader (the program's ends of the farm's pipes are not held open by
    # its sibling) and end: the program's standard output, inherited by the children, then
    # reaches its end of file. Before, the two children waited on each other for ever.
    script = (
        "import os, signal, sys, time\n"
        "from test_figure_farm import _plain_figure\n"
        "from smallpert.analysis.documents.figure_cache import FigureMemory\n"
        "from smallpert.analysis.documents.figure_farm import FigureFarm\n"
        "def big():\n"
        "    from matplotlib.figure import Figure\n"
        "    figure = Figure(figsize=(8, 6))\n"
        "    figure.add_subplot().plot(range(20000), [i % 7 for i in range(20000)])\n"
        "    return figure\n"
        "farm = FigureFarm(('svg',), workers=2)\n"
        "memory = FigureMemory(farm)\n"
        "figures = [memory.figure(f'f{i}', big) for i in range(3)]\n"
        "print('children', len(farm._running), flush=True)\n"
        "time.sleep(0.5)\n"
        "os.kill(os.getpid(), signal.SIGKILL)\n")
    process = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True, cwd=Path(__file__).parent,
                               env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)})
    try:
        # 120 s: a bound, far beyond drawing two figures, not a measurement
        stdout, stderr = process.communicate(timeout=120)
    finally:
        process.kill()
    assert process.returncode == -9
    assert stdout.splitlines() == ["children 2"]
    assert "Traceback" not in stderr


def test_children_ignore_ctrl_c_from_their_start_and_the_program_keeps_it(tmp_path):
    # A terminal's ^C goes to every process of the group: the program blocks SIGINT while
    # it makes a child, and the child ignores it before unblocking it (no traceback from a
    # child caught before its handler); the program's own mask is as it was afterwards.
    import signal

    seen = tmp_path / "seen"

    def draw():
        blocked = signal.SIGINT in signal.pthread_sigmask(signal.SIG_BLOCK, [])
        with seen.open("a") as file:
            file.write(f"{os.getpid()} {signal.getsignal(signal.SIGINT) == signal.SIG_IGN} "
                       f"{blocked}\n")
        return _plain_figure()

    with FigureFarm(("svg",), workers=2) as farm:
        memory = FigureMemory(farm)
        figures = [memory.figure(f"f{i}", draw) for i in range(3)]
        assert signal.SIGINT not in signal.pthread_sigmask(signal.SIG_BLOCK, [])
        assert signal.getsignal(signal.SIGINT) != signal.SIG_IGN
        [figure_svg(f) for f in figures]
    children = [line.split() for line in seen.read_text().splitlines()
                if line.split()[0] != str(os.getpid())]
    assert children and all(ignored == "True" and blocked == "False"
                            for _pid, ignored, blocked in children)


@pytest.mark.slow
def test_a_handout_whose_figures_are_partly_cached_designs_its_loops_once_here(tmp_path,
                                                                               monkeypatch):
    # The HTML handout fills the cache (SVG figures); the LaTeX one then misses its PDFs
    # while the facts of the loops are cached: the loops must be designed in this process,
    # once, before the figures go to children (each child designed them for itself).
    from smallpert.analysis.cli import main
    from smallpert.analysis.closed_loop import evaluation

    monkeypatch.setenv("SMALLPERT_CACHE_DIR", str(tmp_path / "cache"))
    designs = tmp_path / "designs"
    design_loops = evaluation.design_loops

    def recorded(*arguments, **options):
        with designs.open("a") as file:
            file.write(f"{os.getpid()}\n")
        return design_loops(*arguments, **options)

    assert main(["handout", "--out", str(tmp_path / "html")]) == 0
    monkeypatch.setattr(evaluation, "design_loops", recorded)
    assert main(["handout", "--format", "tex", "--out", str(tmp_path / "tex")]) == 0
    assert designs.read_text().split() == [str(os.getpid())]
    assert multiprocessing.active_children() == []
