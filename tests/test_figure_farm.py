"""Figures drawn in child processes: the same bytes as drawn here, and errors surface here."""

from __future__ import annotations

import multiprocessing

import pytest

from smallpert.analysis.aircraft import load_aircraft
from smallpert.analysis.documents.figure_cache import FigureCache, FigureMemory
from smallpert.analysis.documents.figure_farm import FigureFarm
from smallpert.analysis.documents.figures import figure_png, figure_svg
from smallpert.analysis.linear.condition import analyze_condition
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


def test_a_figure_that_fails_in_a_child_raises_here():
    def draw():
        raise ValueError("no data for this figure")

    with FigureFarm(("svg",), workers=2) as farm:
        figure = FigureMemory(farm).figure("broken", draw)
        with pytest.raises(ValueError, match="no data for this figure"):
            figure_svg(figure)
    assert farm.delivered == 0


def test_one_worker_draws_everything_here_and_close_ends_unasked_children(nt33a):
    serial = FigureFarm(("svg",), workers=1)
    assert not serial.active
    (figure, *_) = report_figures(nt33a, cache=FigureMemory(serial))
    assert figure_svg(figure.source) == figure_svg(report_figures(nt33a)[0].source)
    assert serial.delivered == 0
    farm = FigureFarm(("svg",), workers=2)
    report_figures(nt33a, cache=FigureMemory(farm))  # given to children, never asked for
    assert len(multiprocessing.active_children()) == 2
    farm.close()
    assert multiprocessing.active_children() == []
