"""``smallpert explore``: the page's JavaScript against numpy and ``smallpert modes``.

The explorer computes in the browser, so it is tested in one: headless Chromium, driven by
the Chrome DevTools Protocol over ``--remote-debugging-pipe`` (tests/chromium_pipe.py). That
driver was chosen because it needs nothing beyond the system's ``chromium``: no websocket
package, no chromedriver whose version must match the browser's, no browser download (a
playwright install fetches one, which this project's machines cannot), and no port. It
moves a slider as a person does (mouse press, drag, release), reads the page and takes
screenshots. Skipped when Chromium is not installed, a failure instead when
``SMALLPERT_REQUIRE_BROWSER`` is set.

Second routes: numpy's ``linalg.eigvals`` of M⁻¹A from the generated numpy module (the
browser uses the generated JavaScript and its own Hessenberg-QR); ``smallpert modes --json``
(Python naming and rating) on an aircraft file carrying the values the slider reached.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from chromium_pipe import Chromium

from smallpert.analysis.aircraft import load_aircraft
from smallpert.analysis.explore import explorer_data, explorer_html
from smallpert.generated import lateral, longitudinal

ROOT = Path(__file__).resolve().parent.parent
FAMILIES = {"longitudinal": longitudinal, "lateral": lateral}
SETS = 1000
# Both codes are backward stable: each root is the exact root of a matrix within a few
# eps·‖Ã‖ of Ã, so a root λ moves by about κ(λ)·eps·‖Ã‖ (κ its condition number, from the
# left and right eigenvectors). The 1e-9 relative requirement holds wherever that bound is
# below it; a root whose bound exceeds it (two roots nearly coinciding) is held to 100 times
# the bound instead, and such roots must stay rare (under 1 %).
RELATIVE = 1e-9
EPS = np.finfo(float).eps


@pytest.fixture(scope="module")
def browser() -> str:
    path = shutil.which("chromium") or shutil.which("chromium-browser")
    if path is None:
        if os.environ.get("SMALLPERT_REQUIRE_BROWSER"):
            pytest.fail("Chromium is not installed and SMALLPERT_REQUIRE_BROWSER is set")
        pytest.skip("Chromium is not installed (apt-get install chromium; set "
                    "SMALLPERT_REQUIRE_BROWSER to make this a failure)")
    return path


@pytest.fixture(scope="module")
def f104a():
    aircraft = load_aircraft("f104a")
    return aircraft, aircraft.condition()


@pytest.fixture(scope="module")
def page_file(f104a, tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("explorer") / "explorer.html"
    path.write_text(explorer_html(*f104a), encoding="utf-8")
    return path


def random_sets(condition, rng: np.random.Generator, factors: tuple[float, float] | None = None
                ) -> dict[str, list[dict[str, float]]]:
    """SETS parameter sets per family: every slider's derivative at a uniform point of its
    range (the condition's value × [0, 2]), or the value × a uniform factor in ``factors``;
    the reference flight unchanged."""
    data = explorer_data(condition.aircraft, condition)
    out = {}
    for family, info in data["families"].items():
        sliders = [s for s in data["sliders"] if s["family"] == family]
        sets = []
        for _ in range(SETS):
            p = dict(info["parameters"])
            for s in sliders:
                p[s["name"]] = float(rng.uniform(s["min"], s["max"]) if factors is None
                                     else s["value"] * rng.uniform(*factors))
            sets.append(p)
        out[family] = sets
    return out


def numpy_roots(family: str, p: dict[str, float]) -> tuple[np.ndarray, np.ndarray]:
    """(roots, per-root error bound κ·eps·‖Ã‖) of M⁻¹A by numpy and scipy."""
    import scipy.linalg

    M, A, _ = FAMILIES[family].matrices(**p)
    a = np.linalg.solve(M, A)
    lam, left, right = scipy.linalg.eig(a, left=True, right=True)
    kappa = 1 / np.abs(np.einsum("ij,ij->j", left.conj(), right))  # vectors of unit norm
    return np.linalg.eigvals(a), kappa * EPS * np.linalg.norm(a, 2)


def test_browser_roots_equal_numpys_at_1000_random_derivative_sets(browser, f104a, page_file):
    _, condition = f104a
    sets = random_sets(condition, np.random.default_rng(20261222))
    with Chromium(browser, page_file.as_uri()) as chromium:
        chromium.wait_for("document.querySelectorAll('#modes tbody tr').length > 0")
        # One page evaluation: every set of both families, and the generated matrices.
        result = chromium.evaluate(
            "(() => { const sets = " + json.dumps(sets) + "; const out = {};"
            " for (const f of Object.keys(sets)) out[f] = {"
            " roots: explorer.rootsBatch(f, sets[f]),"
            " matrices: sets[f].slice(0, 50).map((p) => SMALLPERT[f].matrices(p)) };"
            " return out; })()")
    worst, loose = 0.0, 0
    for family, family_sets in sets.items():
        assert len(result[family]["roots"]) == SETS
        for p, (re_, im_), mats in zip(family_sets, result[family]["roots"],
                                      result[family]["matrices"] + [None] * SETS, strict=False):
            js = np.array(re_) + 1j * np.array(im_)
            reference, bound = numpy_roots(family, p)
            for lam, b in zip(reference, bound, strict=True):
                error = np.min(np.abs(js - lam))
                if b < RELATIVE * abs(lam):
                    worst = max(worst, error / abs(lam))
                    assert error <= RELATIVE * abs(lam), (family, p, lam, js)
                else:
                    loose += 1
                    assert error <= 100 * b, (family, p, lam, js, b)
            if mats is not None:  # the generated JavaScript's M, A, B are numpy's
                for js_m, np_m in zip((mats["M"], mats["A"], mats["B"]),
                                      FAMILIES[family].matrices(**p), strict=True):
                    np.testing.assert_allclose(np.array(js_m), np_m, rtol=1e-15, atol=0)
    assert loose <= 0.01 * 2 * SETS * 4
    print(f"\nbrowser vs numpy: {2 * SETS} derivative sets, {2 * SETS * 4} roots, worst "
          f"relative difference {worst:.2e} (tolerance {RELATIVE:g}); {loose} ill-conditioned "
          f"roots held to their error bound instead")


def python_rating(p_long: dict, p_lat: dict, context: dict,
                  spec) -> tuple[dict, dict, dict]:
    """Mode names per family, Level per criterion and its deciding limit ([Level,
    quantity], None when not rated), by smallpert's Python modules."""
    from smallpert.analysis.flying_qualities import rate
    from smallpert.analysis.flying_qualities.metrics import metrics_from_modes
    from smallpert.analysis.linear.load_factor import handling_figures
    from smallpert.analysis.linear.modes import modes_of
    from smallpert.analysis.linear.statespace import model_from_parameters

    modes = {"longitudinal": modes_of(model_from_parameters("longitudinal", p_long)),
             "lateral": modes_of(model_from_parameters("lateral", p_lat))}
    n_alpha, _ = handling_figures(p_long, U0=p_long["U0"], g=p_long["g"])
    metrics = metrics_from_modes(modes["longitudinal"], modes["lateral"],
                                 load_factor_per_alpha=n_alpha)
    rating = rate(metrics, context["class"], context["category"], context["phase"], spec)
    return ({f: list(m.names()) for f, m in modes.items()},
            {r.key: r.level or 0 for r in rating.ratings},
            {r.key: None if r.deciding is None else [r.deciding.level, r.deciding.quantity]
             for r in rating.ratings})


@pytest.mark.parametrize("factors", [None, (-2.0, 4.0)], ids=["slider-range", "coupled"])
def test_browser_names_and_levels_equal_pythons_at_300_random_sets(browser, f104a, page_file,
                                                                   factors):
    """Within the sliders' ranges, and beyond them (each derivative × [−2, 4]), where the
    short period and phugoid couple into a third oscillatory mode and roll and spiral into
    a lateral phugoid: every branch of the naming rule is taken."""
    from smallpert.analysis.flying_qualities import load_specification

    aircraft, condition = f104a
    data = explorer_data(aircraft, condition)
    sets = random_sets(condition, np.random.default_rng(7), factors)
    count = 300
    merged = [{**{s["name"]: sets[s["family"]][i][s["name"]] for s in data["sliders"]}}
              for i in range(count)]
    with Chromium(browser, page_file.as_uri()) as chromium:
        chromium.wait_for("document.querySelectorAll('#modes tbody tr').length > 0")
        pages = chromium.evaluate(
            "(() => " + json.dumps(merged) + ".map((v) => { const r = explorer.compute(v);"
            " return {names: Object.fromEntries(Object.entries(r.families).map(([f, x]) =>"
            " [f, x.modes.map((m) => m.name)])),"
            " levels: Object.fromEntries(r.ratings.map((x) => [x.key, x.level])),"
            " deciding: Object.fromEntries(r.ratings.map((x) => [x.key, x.deciding ?"
            " [x.deciding.level, x.deciding.quantity] : null]))}; }))()")
    spec = load_specification()
    changed, seen = set(), set()
    for i, page in enumerate(pages):
        names, levels, deciding = python_rating(sets["longitudinal"][i], sets["lateral"][i],
                                                data["context"], spec)
        assert page["names"] == names, (i, page, names)
        assert page["levels"] == levels, (i, page, levels)
        assert page["deciding"] == deciding, (i, page, deciding)
        changed.update(f"{k}:{v}" for k, v in levels.items())
        seen.update(n for family in names.values() for n in family)
    # The sets reach several Levels of several criteria (and, beyond the sliders, every mode).
    assert len(changed) >= 12, changed
    if factors is not None:
        assert seen == set(data["naming"]["order"]), seen
    print(f"\nnames and Levels agree at {count} random sets; criterion:Level pairs seen: "
          f"{sorted(changed)}; modes seen: {sorted(seen)}")


def slider_thumb(chromium: Chromium, name: str) -> tuple[float, float, float, float]:
    """(left, right, y, value fraction) of a slider on the screen."""
    box = chromium.evaluate(
        f"(() => {{ const e = document.getElementById('slider-{name}');"
        " e.scrollIntoView({block: 'center'}); const r = e.getBoundingClientRect();"
        " return [r.left, r.right, r.top + r.height / 2,"
        " (Number(e.value) - Number(e.min)) / (Number(e.max) - Number(e.min))]; })()")
    return tuple(box)


def drag_slider(chromium: Chromium, name: str, fraction: float) -> float:
    """Drag a slider's thumb to ``fraction`` of its track; return the value the page uses."""
    left, right, y, now = slider_thumb(chromium, name)
    thumb = 8  # px: half of Chromium's range thumb; the track is inset by it at each end
    x = lambda f: left + thumb + f * (right - left - 2 * thumb)  # noqa: E731
    chromium.drag(x(now), y, x(fraction))
    return chromium.evaluate(f"explorer.values['{name}']")


def page_state(chromium: Chromium) -> dict:
    """The mode table and Levels as the page shows them (cell texts)."""
    return chromium.evaluate(
        "(() => ({modes: [...document.querySelectorAll('#modes tbody tr')].map((r) =>"
        " [...r.cells].map((c) => c.textContent)),"
        " levels: [...document.querySelectorAll('#levels tbody tr')].map((r) =>"
        " [r.dataset.criterion, r.cells[1].textContent]),"
        " overall: document.getElementById('overall').textContent,"
        " changed: document.getElementById('changed').textContent,"
        " cap: document.getElementById('cap-point').getAttribute('cx'),"
        " exact: explorer.last() }))()")


def changed_pixels(first: Path, second: Path) -> int:
    """How many pixels differ between two screenshots of the same size."""
    from PIL import Image

    a = np.asarray(Image.open(first).convert("RGB"), dtype=int)
    b = np.asarray(Image.open(second).convert("RGB"), dtype=int)
    return int((np.abs(a - b).sum(axis=2) > 60).sum())


def modes_json(values: dict[str, float], tmp_path: Path) -> dict:
    """``smallpert modes --json`` on the F-104A file with FC1's dimensional values replaced."""
    text = (ROOT / "analysis" / "aircraft" / "data" / "f104a.toml").read_text(encoding="utf-8")
    head, rest = text.split("[conditions.FC1.dimensional]", 1)
    block, tail = rest.split("\n[", 1)
    for name, value in values.items():
        block, count = re.subn(rf"(?m)^{name} = [^#\n]*", f"{name} = {value!r} ", block)
        assert count == 1, name
    path = tmp_path / "f104a-moved.toml"
    path.write_text(head + "[conditions.FC1.dimensional]" + block + "\n[" + tail,
                    encoding="utf-8")
    return modes_cli(str(path), "--condition", "FC1")


def modes_cli(*arguments: str) -> dict:
    """``smallpert modes ARGUMENTS --json``."""
    out = subprocess.run([sys.executable, "-m", "smallpert.analysis.cli", "modes", *arguments,
                          "--json"], capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


LEVEL_TEXT = {1: "Level 1", 2: "Level 2", 3: "Level 3", 4: "worse than Level 3",
              None: "not rated"}


def agree_with_modes(state: dict, python: dict) -> None:
    """The page's mode names, figures and Levels are ``smallpert modes``'s."""
    families = [f for f in ("longitudinal", "lateral") if f in python]
    shown = [(row[0], row[1]) for row in state["modes"]]
    expected = [(family, m["name"]) for family in families for m in python[family]]
    assert shown == expected
    exact = [m for family in families for m in state["exact"]["families"][family]["modes"]]
    for js, py in zip(exact, [m for f in families for m in python[f]], strict=True):
        for key, pykey in (("omega", "natural_frequency"), ("zeta", "damping_ratio"),
                           ("timeConstant", "time_constant")):
            if py[pykey] is None:
                assert js[key] is None
            else:  # the same roots to 1e-9 (test above): the figures to 1e-8
                assert js[key] == pytest.approx(py[pykey], rel=1e-8, abs=1e-12), (py, key)
    if python["flying_qualities"]["level"] is None:  # not rated, and the page says why
        assert state["levels"] == [] and python["flying_qualities"]["reason"] in state["overall"]
        return
    criteria = python["flying_qualities"]["criteria"]
    levels = {c["criterion"]: LEVEL_TEXT[c["level"]] for c in criteria}
    assert dict(state["levels"]) == levels
    # The deciding limit shown is the one `smallpert modes` prints for each criterion.
    for rating, c in zip(state["exact"]["ratings"], criteria, strict=True):
        if c["deciding"] is not None:
            assert (rating["deciding"]["quantity"], rating["deciding"]["level"]) == (
                c["deciding"]["quantity"], c["deciding"]["level"]), (rating, c)
            assert rating["deciding"]["value"] == pytest.approx(c["deciding"]["value"],
                                                                rel=1e-12)
    assert LEVEL_TEXT[python["flying_qualities"]["level"]] in state["overall"]


def test_a_dragged_slider_updates_the_page_as_smallpert_modes_says(browser, page_file,
                                                                   tmp_path):
    with Chromium(browser, page_file.as_uri()) as chromium:
        chromium.wait_for("document.querySelectorAll('#modes tbody tr').length > 0")
        before = page_state(chromium)
        chromium.evaluate("window.scrollTo(0, 0)")
        first = chromium.screenshot(tmp_path / "explorer-before.png")
        # More pitch damping (Mq toward its range's negative end) and more yaw damping (Nr).
        mq = drag_slider(chromium, "Mq", 0.2)
        nr = drag_slider(chromium, "Nr", 0.05)
        after = page_state(chromium)
        chromium.evaluate("window.scrollTo(0, 0)")
        second = chromium.screenshot(tmp_path / "explorer-after.png")
    print(f"\nscreenshots: {first} (before), {second} (after moving Mq and Nr)")
    assert first.stat().st_size > 20000 and second.stat().st_size > 20000
    assert changed_pixels(first, second) > 2000  # the roots, the points, the curves moved
    # The CAP–ζsp point moved right (more short-period damping).
    assert float(after["cap"]) > float(before["cap"])
    assert mq < -0.317 * 1.4 and nr < -0.157 * 1.7       # the drags moved the values
    assert "Mq" not in before["changed"] and "M_q" in after["changed"]
    assert after["modes"] != before["modes"]
    # The page at the start is the F-104A's FC1 as `smallpert modes` rates it ...
    agree_with_modes(before, modes_json({}, tmp_path))
    assert dict(before["levels"])["short_period_damping"] == "Level 2"
    # ... and after the drags, at the values the page reached.
    python = modes_json({"Mq": mq, "Nr": nr}, tmp_path)
    agree_with_modes(after, python)
    assert dict(after["levels"])["short_period_damping"] == "Level 1"


@pytest.mark.parametrize("arguments", [["nt33a"], ["f104a", "--condition", "M1.1"],
                                       ["f104a", "--condition", "M1.1", "--category", "B"]],
                         ids=["nt33a", "lateral-only-unrated", "lateral-only-category-B"])
def test_other_conditions_open_as_smallpert_modes_says(browser, tmp_path, arguments):
    page = tmp_path / "page.html"
    subprocess.run([sys.executable, "-m", "smallpert.analysis.cli", "explore", *arguments,
                    "--out", str(page)], capture_output=True, check=True)
    with Chromium(browser, page.as_uri()) as chromium:
        chromium.wait_for("document.querySelectorAll('#modes tbody tr').length > 0")
        state = chromium.evaluate(
            "(() => ({modes: [...document.querySelectorAll('#modes tbody tr')].map((r) =>"
            " [...r.cells].map((c) => c.textContent)),"
            " levels: [...document.querySelectorAll('#levels tbody tr')].map((r) =>"
            " [r.dataset.criterion, r.cells[1].textContent]),"
            " overall: document.getElementById('overall').textContent,"
            " exact: explorer.last() }))()")
    agree_with_modes(state, modes_cli(*arguments))


def test_reset_restores_the_conditions_values(browser, page_file):
    with Chromium(browser, page_file.as_uri()) as chromium:
        chromium.wait_for("document.querySelectorAll('#modes tbody tr').length > 0")
        before = page_state(chromium)
        drag_slider(chromium, "Lp", 0.9)
        moved = page_state(chromium)
        chromium.evaluate("document.getElementById('reset').click()")
        after = page_state(chromium)
    assert moved["modes"] != before["modes"]
    assert after["modes"] == before["modes"] and after["levels"] == before["levels"]
    assert "none" in after["changed"]


def test_explore_writes_one_offline_page(tmp_path):
    out = tmp_path / "page.html"
    run = subprocess.run([sys.executable, "-m", "smallpert.analysis.cli", "explore", "f104a",
                          "--out", str(out)], capture_output=True, text=True, check=False)
    assert run.returncode == 0, run.stderr
    assert run.stdout.startswith(f"wrote {out}")
    page = out.read_text(encoding="utf-8")
    # No server, no network, no CDN: nothing is loaded from anywhere.
    assert not re.search(r"""(src|href)\s*=|https?://|import\s*\(|fetch\(""", page)
    # The generated JavaScript is in the page as `smallpert derive` wrote it.
    generated = (ROOT / "generated" / "js" / "longitudinal.js").read_text(encoding="utf-8")
    assert generated in page
    data = json.loads(re.search(r'id="explorer-data">(.*?)</script>', page, re.S).group(1))
    names = {s["name"] for s in data["sliders"]} | {s["name"] for s in data["held"]}
    assert names == ({*longitudinal.PARAMETERS, *lateral.PARAMETERS}
                     - {"U0", "W0", "theta0", "g"})


def test_explore_bad_input_is_one_line_and_status_2(tmp_path):
    run = subprocess.run([sys.executable, "-m", "smallpert.analysis.cli", "explore", "f104a",
                          "--condition", "FC9", "--out", str(tmp_path / "x.html")],
                         capture_output=True, text=True, check=False)
    assert run.returncode == 2
    assert run.stderr.count("\n") == 1 and "FC9" in run.stderr and "FC1" in run.stderr
    assert not (tmp_path / "x.html").exists()


def test_every_generated_javascript_form_equals_the_numpy_module(browser, tmp_path):
    """generated/js/<form>.js run in Chromium against generated/<form>.py (M, A, B and C)."""
    import importlib

    forms = sorted(p.stem for p in (ROOT / "generated" / "js").glob("*.js"))
    # One script per form of the derivation (the numpy modules of generated/).
    assert forms == sorted(p.stem for p in (ROOT / "generated").glob("*.py")
                           if hasattr(importlib.import_module(f"smallpert.generated.{p.stem}"),
                                      "matrices"))
    page = tmp_path / "forms.html"
    page.write_text("<!DOCTYPE html><html><body>" + "".join(
        "<script>" + (ROOT / "generated" / "js" / f"{form}.js").read_text(encoding="utf-8")
        + "</script>" for form in forms) + "</body></html>", encoding="utf-8")
    rng = np.random.default_rng(5)
    cases = []
    for form in forms:
        module = importlib.import_module(f"smallpert.generated.{form}")
        for _ in range(20):
            # Any real values; inertias positive with Ixz² < Ix·Iz, speeds of an airplane.
            p = {name: float(rng.normal()) for name in module.PARAMETERS}
            p.update(U0=float(rng.uniform(100, 900)), W0=float(rng.uniform(-50, 50)),
                     theta0=float(rng.uniform(-0.5, 0.5)), g=32.174)
            if "Ix" in p:
                p.update(Ix=float(rng.uniform(1e3, 1e5)), Iz=float(rng.uniform(1e4, 1e5)),
                         Ixz=float(rng.uniform(-900, 900)))
            cases.append((form, module, p))
    with Chromium(browser, page.as_uri()) as chromium:
        results = chromium.evaluate(
            "(" + json.dumps([[form, p] for form, _, p in cases]) + ").map(([f, p]) =>"
            " Object.assign(SMALLPERT[f].matrices(p), {C: SMALLPERT[f].outputMatrix(p),"
            " names: [SMALLPERT[f].states, SMALLPERT[f].inputs, SMALLPERT[f].outputs,"
            " SMALLPERT[f].parameters]}))")
    for (form, module, p), js in zip(cases, results, strict=True):
        assert js["names"] == [list(module.STATES), list(module.INPUTS), list(module.OUTPUTS),
                               list(module.PARAMETERS)]
        for label, expected in zip("MABC", (*module.matrices(**p), module.output_matrix(**p)),
                                   strict=True):
            # The same expressions, printed for two languages: equal to rounding (a power
            # or a cosine may round differently in the two math libraries).
            np.testing.assert_allclose(np.array(js[label]), expected, rtol=1e-13, atol=1e-300,
                                       err_msg=f"{form}.{label}")


def test_a_damping_ratio_just_short_of_its_limit_is_not_printed_as_the_limit(browser,
                                                                             page_file):
    # Mq bisected (the page's own model) until ζ_sp sits just under Level 1's 0.35 of
    # Category C: four figures would print it as 0.35 beside the limit it misses.
    with Chromium(browser, page_file.as_uri()) as chromium:
        chromium.wait_for("document.querySelectorAll('#levels tbody tr').length > 0")
        found = chromium.evaluate("""(() => {
          const v = explorer.values;
          const zeta = (mq) => { v.Mq = mq; return explorer.compute(v).ratings
            .find((r) => r.key === "short_period_damping").deciding.measured; };
          let lo = v.Mq, hi = 1.4 * v.Mq;
          if (!(zeta(lo) < 0.35 && zeta(hi) > 0.35)) return null;
          for (let i = 0; i < 80; i++) {
            const mid = (lo + hi) / 2;
            if (zeta(mid) < 0.35) lo = mid; else hi = mid;
          }
          const measured = zeta(lo);
          explorer.render();
          const row = document.querySelector('#levels tr[data-criterion="short_period_damping"]');
          return { measured, verdict: row.cells[1].textContent, detail: row.cells[2].textContent };
        })()""")
    assert found is not None  # FC1's ζ_sp (0.323) and 1.4 Mq's straddle the limit
    assert 0.35 - 1e-9 < found["measured"] < 0.35, found  # would print as 0.35 at 4 figures
    assert found["verdict"] == "Level 2", found
    head, printed = found["detail"].rsplit(": ", 1)
    assert head == "short_period_damping ≥ 0.35 (Level 1)", found
    assert float(printed) < 0.35, found
