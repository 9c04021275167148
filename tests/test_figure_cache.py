"""The figure cache: reused files are the files drawn afresh, and the key follows the inputs."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from smallpert.analysis.aircraft import load_aircraft
from smallpert.analysis.documents import figure_cache as figure_cache_module
from smallpert.analysis.documents.figure_cache import (
    FigureCache,
    canonical_digest,
    figure_cache,
    prune,
)
from smallpert.analysis.linear.condition import analyze_condition
from smallpert.analysis.reports.linear_report import write_report


@pytest.fixture(scope="module")
def fc1():
    return analyze_condition(load_aircraft("f104a").condition("FC1"))


def _files(directory):
    return {p.name: p.read_bytes() for p in directory.iterdir()}


def test_a_report_from_the_cache_is_byte_for_byte_the_report_drawn_afresh(tmp_path, fc1):
    # Route 1: drawn without a cache. Route 2: drawn into an empty cache, then a second
    # report made from the cache alone (nothing drawn). All three sets must be equal.
    store = tmp_path / "cache"
    first = FigureCache(("analyze", fc1), directory=store)
    write_report(fc1, tmp_path / "filled", fmt="html", cache=first)
    again = FigureCache(("analyze", fc1), directory=store)
    write_report(fc1, tmp_path / "reused", fmt="html", cache=again)
    # HTML asks for each SVG twice (inline, and the file beside the page): drawn once
    assert first.drawn == 8 and first.reused == 4  # 4 figures × (PNG, SVG)
    assert again.drawn == 0 and again.reused == 12
    filled = _files(tmp_path / "filled")
    assert _files(tmp_path / "reused") == filled
    write_report(fc1, tmp_path / "fresh", fmt="html")
    assert _files(tmp_path / "fresh") == filled
    assert again.key in again.summary() and str(store) in again.summary()


def test_the_key_changes_with_the_inputs(fc1):
    other = analyze_condition(load_aircraft("f104a").condition("M0.8"))
    assert FigureCache(fc1).key != FigureCache(other).key
    assert FigureCache(fc1).key == FigureCache(fc1).key
    assert canonical_digest([1.0, 2.0]) != canonical_digest([1.0, 2.0000000000000004])
    assert canonical_digest({"a": 1}) != canonical_digest({"a": 1.0})


def test_the_handout_key_follows_data_the_linear_analysis_does_not_show(fc1):
    # The handout's nonlinear study reads the dimensionless derivatives, which a condition
    # computed from its dimensional set keeps only in its private record: a change there,
    # invisible in the linear models, must change the key (else a stale figure is reused).
    import copy

    from smallpert.analysis.handout import HandoutContext

    condition = load_aircraft("f104a").condition("FC1")
    context = HandoutContext(condition.aircraft, condition, fc1)
    changed = copy.deepcopy(condition)
    changed._record.dimensionless["Cma"] *= 1.01
    other = HandoutContext(changed.aircraft, changed, fc1)
    assert FigureCache(other.cache_inputs()).key != FigureCache(context.cache_inputs()).key
    assert FigureCache(context.cache_inputs()).key == FigureCache(
        HandoutContext(condition.aircraft, condition, fc1, date="2026-03-02").cache_inputs()).key


def test_the_key_is_the_same_under_two_hash_seeds():
    # Sets and dicts are walked in sorted order: the key must not follow PYTHONHASHSEED
    # (it did with pickle, whose bytes follow the iteration order of sets).
    script = ("from smallpert.analysis.aircraft import load_aircraft\n"
              "from smallpert.analysis.linear.condition import analyze_condition\n"
              "from smallpert.analysis.documents.figure_cache import FigureCache\n"
              "print(FigureCache(analyze_condition(load_aircraft('nt33a').condition())).key)")
    keys = {subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                           check=True, env={**os.environ, "PYTHONHASHSEED": seed}).stdout
            for seed in ("1", "2")}
    assert len(keys) == 1 and len(keys.pop().strip()) == 24


def test_no_cache_and_unhashable_inputs_give_no_cache(fc1):
    assert figure_cache(fc1, enabled=False) is None
    assert figure_cache(object()) is None  # not a kind the digest walks: drawn afresh
    assert figure_cache(fc1) is not None


def test_analyze_no_cache_draws_and_stores_nothing(tmp_path, monkeypatch):
    from smallpert.analysis.cli import main

    monkeypatch.setenv("SMALLPERT_CACHE_DIR", str(tmp_path / "cache"))
    assert main(["analyze", "nt33a", "--out", str(tmp_path / "a"), "--no-cache"]) == 0
    assert not (tmp_path / "cache").exists()
    assert main(["analyze", "nt33a", "--out", str(tmp_path / "b")]) == 0
    assert main(["analyze", "nt33a", "--out", str(tmp_path / "c")]) == 0
    assert len(list((tmp_path / "cache").iterdir())) == 1  # one key: the condition's
    assert _files(tmp_path / "a") == _files(tmp_path / "b") == _files(tmp_path / "c")


@pytest.mark.slow
def test_a_handout_from_the_cache_is_the_handout_computed_afresh(tmp_path, monkeypatch,
                                                                 capsys):
    # The handout keeps its figures and the facts printed beside them (the amplitude
    # study's table, the loops' table) by the inputs' hash. Three runs: without the cache,
    # into an empty cache, and from the cache alone; the three sets must be equal bytes.
    from smallpert.analysis.cli import main

    monkeypatch.setenv("SMALLPERT_CACHE_DIR", str(tmp_path / "cache"))
    assert main(["handout", "--format", "md", "--out", str(tmp_path / "a"), "--no-cache"]) == 0
    assert not (tmp_path / "cache").exists()
    assert main(["handout", "--format", "md", "--out", str(tmp_path / "b")]) == 0
    (folder,) = (tmp_path / "cache").iterdir()
    assert {"validity.json", "closed_loops.json"} <= {p.name for p in folder.iterdir()}
    capsys.readouterr()
    assert main(["handout", "--format", "md", "--out", str(tmp_path / "c")]) == 0
    assert ", 0 made (cache key" in capsys.readouterr().out  # nothing computed or drawn
    assert _files(tmp_path / "a") == _files(tmp_path / "b") == _files(tmp_path / "c")


def _key_folder(directory, key, size, age, now):
    folder = directory / key
    folder.mkdir(parents=True)
    (folder / "bode-0.svg").write_bytes(b"x" * size)
    os.utime(folder, (now - age, now - age))
    return folder


def test_the_cache_is_pruned_least_recently_used_first_and_only_its_own_folders(tmp_path):
    import time

    now = time.time()
    old, older, oldest, current, recent = ("a" * 24, "b" * 24, "c" * 24, "d" * 24, "e" * 24)
    for key, age in ((old, 2_000), (older, 3_000), (oldest, 4_000), (current, 5_000),
                     (recent, 10)):
        _key_folder(tmp_path, key, 1000, age, now)
    # not the cache's: a folder of another name, a file, and a link to a key folder
    (tmp_path / "notes").mkdir()
    (tmp_path / "notes" / "big.bin").write_bytes(b"y" * 10_000)
    (tmp_path / "readme.txt").write_text("mine")
    os.symlink(tmp_path / old, tmp_path / ("f" * 24))
    # 5000 bytes in key folders; 3000 allowed: the two least recently used of those that
    # may go (the current one and the one used 10 s ago may not) are removed
    assert prune(tmp_path, keep=current, limit=3000, now=now) == [oldest, older]
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        [old, current, recent, "notes", "readme.txt", "f" * 24])
    assert (tmp_path / "notes" / "big.bin").stat().st_size == 10_000
    # under the limit: nothing goes; a limit of zero leaves the current and recent ones
    assert prune(tmp_path, keep=current, limit=3000, now=now) == []
    assert prune(tmp_path, keep=current, limit=0, now=now) == [old]
    assert {p.name for p in tmp_path.iterdir()} >= {current, recent}
    assert prune(tmp_path / "missing", keep=current) == []


def test_opening_the_cache_marks_the_report_used_and_prunes_the_rest(tmp_path, monkeypatch,
                                                                     fc1):
    import time

    now = time.time()
    monkeypatch.setenv("SMALLPERT_CACHE_DIR", str(tmp_path))
    monkeypatch.setattr(figure_cache_module, "CACHE_LIMIT_BYTES", 1500)
    key = FigureCache(("smallpert analyze", fc1)).key
    mine = _key_folder(tmp_path, key, 1000, 9_000, now)  # the oldest, but this report's
    other = _key_folder(tmp_path, "0" * 24, 1000, 1_000, now)
    cache = figure_cache(("smallpert analyze", fc1))
    assert cache is not None and cache.key == key
    assert mine.is_dir() and not other.exists()
    assert now - mine.stat().st_mtime < 60  # marked as used: the next run keeps it longest
