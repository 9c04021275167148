"""``smallpert analyze``'s report as an instructor reads it: a condition header, trust marks
defined, 1/T for real modes, mode shapes in one set of quantities per family, noise shown
as 0 with its threshold stated, DC gains of diverging channels flagged, an s-plane map with
a ζ/ω_n grid whose coincident zeros can be told apart.

Reference values come from tests/data/cr2144_f104a.toml (NASA CR-2144, Section III).
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from reference_data import fc1_condition, reference

from smallpert.analysis.aircraft import load_aircraft
from smallpert.analysis.documents import render_markdown
from smallpert.analysis.linear.condition import analyze_condition
from smallpert.analysis.linear.modes import identify_modes
from smallpert.analysis.linear.statespace import lateral_model
from smallpert.analysis.reports.linear_document import report_document
from smallpert.analysis.reports.linear_report import summary_dict
from smallpert.analysis.reports.mode_tables import mode_rows, shape_rows
from smallpert.analysis.reports.numbers import NOISE_THRESHOLD
from smallpert.analysis.reports.transfer_tables import cleaned_factors, dc_gain_text, unstable_poles


@pytest.fixture(scope="module")
def analysis():
    aircraft = load_aircraft("f104a")
    return analyze_condition(aircraft.condition("FC1"))


def markdown_report(analysis, summary, rating=None):
    return render_markdown(report_document(analysis, summary, rating)).text


@pytest.fixture(scope="module")
def report(analysis):
    return markdown_report(analysis, summary_dict(analysis, []))


def find(text: str, heading: str) -> int:
    """Where ``heading`` starts: a section title (``## 3 Lateral modes`` for "## Lateral
    modes", whatever its number) or, for anything else, the text itself."""
    match = re.match(r"(#+) (.*)", heading)
    if match:
        found = re.search(rf"^{match.group(1)} (\d+(\.\d+)* )?{re.escape(match.group(2))}",
                          text, re.MULTILINE)
        assert found, heading
        return found.start()
    return text.index(heading)


def unescaped(cell: str) -> str:
    """A cell as the reader sees it: Markdown's backslash escapes (before ASCII punctuation;
    math such as ``$\\zeta$`` keeps its commands) removed."""
    return re.sub(r"\\([!-/:-@\[-`{-~])", r"\1", cell.strip())


def table_after(text: str, heading: str) -> list[list[str]]:
    """The first pipe table after ``heading``: rows of cells as shown (header included)."""
    lines = text[find(text, heading):].split("\n")
    start = next(i for i, line in enumerate(lines) if line.startswith("|"))
    rows = []
    for line in lines[start:]:
        if not line.startswith("|"):
            break
        if not re.match(r"\|\s*:?-+", line):
            rows.append([unescaped(cell) for cell in re.split(r"(?<!\\)\|", line)[1:-1]])
    return rows


def number(cell: str) -> float:
    return float(cell.replace("\u2212", "-").split()[0])


def test_header_states_the_flight_condition(report):
    # CR-2144 Section III, FC1 (tests/data: [condition], trust A).
    condition = fc1_condition()
    header = dict(table_after(report, "# Linear analysis")[1:])
    assert header["altitude"] == f"{condition['altitude']:g} ft"
    mach, speed = header["Mach, true airspeed"].split(", ")
    assert number(mach) == condition["mach"] and number(speed) == condition["airspeed"]
    assert number(header["weight (mass)"]) == condition["weight"]
    inertias = [number(x) for x in header["inertias Ix, Iy, Iz, Ixz (body axes)"].split(",")]
    assert inertias == [condition[k] for k in ("Ix", "Iy", "Iz", "Ixz")]
    assert header["trim α0, γ0, θ0"] == (f"{condition['alpha0_deg']:g}°, "
                                          f"{condition['gamma0_deg']:g}°, "
                                          f"{condition['theta0_deg']:g}°")


def test_every_trust_mark_in_the_comparison_is_defined_before_it(report):
    section = report[find(report, "## Computed beside the published values"):]
    legend, table = section.split("| mode |", 1)
    marks = {row[5] for row in table_after(section, "| mode |")[1:]}
    assert marks == {"A", "C"}
    for mark in marks:
        assert f"**{mark}** " in legend


def test_the_spiral_difference_is_explained_and_the_explanation_holds(report):
    rows = table_after(report, "## Computed beside the published values")
    spiral = next(r for r in rows if r[0] == "spiral")
    published = reference("f104a")["published_modes"]["spiral"]["inverse_time_constant"]
    assert number(spiral[3]) == published
    (note,) = [line for line in report.split("\n")
               if unescaped(line.removeprefix("- ")).startswith(spiral[7] + " ")]
    assert "ill-conditioned" in note and "characteristic polynomial" in note
    # The note's claim, checked: the condition's dimensionless set, converted, gives
    # −0.000593 (three figures), against the dimensional table's −0.000815.
    condition = load_aircraft("f104a").condition("FC1").using("dimensionless")
    model = lateral_model(condition)
    modes = identify_modes(model.M, model.A, model.states, model.airspeed)
    assert -modes["spiral"].eigenvalues[0].real == pytest.approx(-0.000593, abs=5e-7)
    assert number(spiral[2]) == pytest.approx(-0.000815, abs=5e-7)


def test_first_order_modes_are_shown_as_inverse_time_constant_and_time_constant(report,
                                                                                analysis):
    rows = {r[0]: r for r in table_after(report, "## Lateral modes")}
    header = rows["mode"]
    roll, spiral = rows["roll"], rows["spiral"]
    column = {name: header.index(name) for name in ("$\\omega_n$ (rad/s)", "$\\zeta$",
                                                    "$1/T$ (1/s)", "$T$ (s)",
                                                    "$t_{1/2}$ (s)", "$t_2$ (s)")}
    column |= {"ω_n (rad/s)": column["$\\omega_n$ (rad/s)"], "ζ": column["$\\zeta$"],
               "1/T (1/s)": column["$1/T$ (1/s)"], "T (s)": column["$T$ (s)"],
               "t½ (s)": column["$t_{1/2}$ (s)"], "t2 (s)": column["$t_2$ (s)"]}
    for row in (roll, spiral):
        assert row[column["ω_n (rad/s)"]] == "" and row[column["ζ"]] == ""
    roll_mode = analysis.families["lateral"].modes["roll"]
    # CR-2144 Table III-8: 1/T_R = 1.86 (trust A).
    assert number(roll[column["1/T (1/s)"]]) == pytest.approx(
        reference("f104a")["published_modes"]["roll"]["inverse_time_constant"], rel=2e-3)
    assert number(roll[column["T (s)"]]) == pytest.approx(roll_mode.time_constant, rel=5e-4)
    assert number(spiral[column["T (s)"]]) < 0  # divergent: negative T, as CR-2144 prints
    assert spiral[column["t½ (s)"]] == "" and number(spiral[column["t2 (s)"]]) > 0
    dutch = rows["Dutch roll"]
    assert dutch[column["1/T (1/s)"]] == "" and number(dutch[column["ζ"]]) < 0


def test_noise_is_shown_as_zero_and_the_threshold_is_stated(report, analysis):
    longitudinal = analysis.families["longitudinal"]
    g = longitudinal.tf("delta_T", "alpha")
    raw = [f.inverse_time_constant for f in g.zeros if f.kind == "real"]
    largest_pole = max(abs(p) for p in g.all_poles)
    tiny = min(raw, key=abs)
    # The zero is rounding: below the threshold relative to the poles, and the state-space
    # DC gain −C·A⁻¹·B (an independent route) is ~1e-10 of the θ/δT one, i.e. zero.
    assert abs(tiny) < NOISE_THRESHOLD * largest_pole and tiny != 0.0
    m = longitudinal.model
    dc = -(m.C @ np.linalg.solve(m.A, m.B))
    alpha, theta = m.outputs.index("alpha"), m.outputs.index("theta")
    assert abs(dc[alpha, 1]) < 1e-8 * abs(dc[theta, 1])
    rows = {r[0]: r for r in table_after(report, "## Transfer functions")}
    row = rows["α/δT"]
    assert row[3].startswith("s;") and row[5] == "0"
    # Neither the 2.443e-9 zero nor the −2.61e-14 DC gain is printed as a value.
    assert "2.443e" not in report and "2.61e" not in report
    assert f"smaller than {NOISE_THRESHOLD:g} of the largest magnitude" in report
    assert [f.kind for f in cleaned_factors(g)[0]][0] == "s"


def test_dc_gains_of_diverging_channels_are_flagged(report, analysis):
    for fam in analysis.families.values():
        for g in fam.transfer_functions:
            text, caveat = dc_gain_text(g)
            # The verdict follows the poles: any with a positive real part flags the gain
            # (an integrator's infinite gain is marked as such instead).
            diverging = any(p.real > 0 for p in g.pole_roots())
            assert bool(unstable_poles(g)) == diverging
            assert (caveat == "not reached: unstable poles") == (diverging and text != "∞")
    longitudinal = table_after(report, "| channel |")  # the first table
    assert not any("†" in row[5] for row in longitudinal[1:])
    lateral = {row[0]: row for row in table_after(report, "| β/δa")}
    assert lateral["β/δa"][5].endswith("†")
    # The bare F-104A's lateral poles include the divergent Dutch roll and spiral.
    assert lateral["φ/δa"][5].endswith("†") and lateral["ψ/δa"][5] == "∞"
    assert "final-value theorem does not apply" in report


def test_mode_shapes_use_one_reference_per_family_and_obey_the_kinematics(report, analysis):
    lon, lat = analysis.families["longitudinal"], analysis.families["lateral"]
    lon_shapes, lat_shapes = shape_rows(lon.modes, lon.model), shape_rows(lat.modes, lat.model)
    assert {s.reference for s in lon_shapes} == {"theta"}
    assert {s.reference for s in lat_shapes} == {"phi"}
    theta0 = math.radians(fc1_condition()["theta0_deg"])
    for shape in lat_shapes:
        # φ̇ = p + tan θ0·r for every mode: λ·1 = p/φ + tan θ0·r/φ (CR-2144's φ equation).
        c = shape.components
        assert shape.eigenvalue * 1 == pytest.approx(c["p"] + math.tan(theta0) * c["r"],
                                                     rel=1e-9)
    phugoid = next(s for s in lon_shapes if s.mode == "phugoid")
    short = next(s for s in lon_shapes if s.mode == "short period")
    # Etkin & Reid §6.3: the phugoid barely changes α, the short period barely changes u.
    assert abs(phugoid.components["alpha"]) < 0.1 * abs(phugoid.components["u/V"])
    assert abs(short.components["u/V"]) < 0.1 * abs(short.components["alpha"])
    table = {r[0]: r for r in table_after(report, "| mode | root (1/s) | per unit of | $\\beta$")}
    assert table["roll"][2] == "$\\phi$" and table["roll"][4] == "1"
    assert number(table["roll"][5]) == pytest.approx(-1.86, abs=0.01)  # p/φ ≈ λ_roll


def test_mode_rows_cover_every_dynamic_mode(analysis):
    for fam in analysis.families.values():
        rows = mode_rows(fam.modes)
        assert [r.name for r in rows] == [m.name for m in fam.modes if m.status != "neutral"]
        for row, mode in zip(rows, fam.modes):
            if row.kind == "oscillatory":
                assert row.inverse_time_constants == ()
                assert row.natural_frequency == mode.natural_frequency
            else:
                assert row.natural_frequency is None and row.damping_ratio is None
                assert row.inverse_time_constants == tuple(-z.real for z in mode.eigenvalues)


def test_pole_zero_map_is_linear_with_a_damping_grid_and_separable_zeros(analysis):
    from smallpert.analysis.linear.condition import RATE_CHANNELS, SEED_CHANNELS
    from smallpert.analysis.reports.linear_figures import ZETA_GRID, pole_zero_figure

    fams = analysis.families
    groups = {f: [fams[f].tf(i, o) for g, i, o in SEED_CHANNELS + RATE_CHANNELS if g == f]
              for f in fams}
    figure = pole_zero_figure(groups)
    panels = [a for a in figure.axes if a.get_visible()]
    # Both families have modes an order of magnitude apart: a full and a near-origin view.
    assert len(panels) == 4
    for axis in panels:
        assert axis.get_xscale() == "linear" and axis.get_yscale() == "linear"
        assert axis.get_aspect() == 1.0  # equal scales: a ζ line is at its true angle
        rays = [line for line in axis.get_lines()
                if len(line.get_xdata()) == 2 and line.get_xdata()[0] == 0
                and line.get_xdata()[1] < 0 and line.get_ydata()[1] > 0]
        slopes = sorted(-line.get_xdata()[1] / math.hypot(line.get_xdata()[1],
                                                            line.get_ydata()[1])
                        for line in rays)
        assert slopes == pytest.approx(sorted(ZETA_GRID))
    lateral = panels[2]
    markers = {line.get_label(): (line.get_marker(), line.get_markersize())
               for line in lateral.get_lines() if line.get_label().startswith("zeros")}
    # φ/δa and p/δa share (nearly) a zero pair near ζ 0.1, ω 1.97: each channel has its own
    # marker and size, so the pair shows as concentric rings.
    phi, p = groups["lateral"][0], next(g for g in groups["lateral"] if g.output == "p")
    assert np.min(np.abs(phi.zero_roots()[:, None] - p.zero_roots()[None, :])) < 0.02
    assert len(set(markers.values())) == len(markers)
    assert len({size for _, size in markers.values()}) == len(markers)


def test_the_report_rates_the_condition_or_says_why_not(analysis):
    # FC1: class IV, category C, phase PA from the file; the Dutch roll (ζ −0.0344 < 0)
    # makes the condition worse than Level 3 (MIL-F-8785C 3.3.1.1).
    from smallpert.analysis.flying_qualities.condition import rate_condition

    rating = rate_condition(analysis.flight_condition)
    text = markdown_report(analysis, summary_dict(analysis, [], rating), rating)
    rows = table_after(text, "## Flying qualities (MIL-F-8785C)")
    assert rows[0] == ["criterion", "verdict", "deciding limit", "measured", "margin", "source"]
    assert [r[1] for r in rows[1:]] == [x.verdict for x in rating.rating.ratings]
    assert "worse than Level 3, from Lateral-directional oscillations" in text
    summary = summary_dict(analysis, [], None, "no airplane class: expected key 'class'")
    assert summary["flying_qualities"] == {"level": None,
                                           "reason": "no airplane class: expected key 'class'"}
    assert "Not rated: no airplane class" in markdown_report(analysis, summary)
