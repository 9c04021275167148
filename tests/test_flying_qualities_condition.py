"""The MIL-F-8785C rating of a loaded flight condition: context, n/α, modes, limits used.

References: NASA CR-2144 (Heffley & Jewell 1972) Table II-6 for the NT-33A's n/α and CAP
(tests/data/cr2144_nt33a.toml [handling]); MIL-F-8785C for every limit, typed here from its
pages as the Levels' edges are in tests/test_flying_qualities.py.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from aircraft_files import builtin_document, write
from reference_data import reference

from smallpert.analysis.aircraft import load_aircraft
from smallpert.analysis.aircraft.loader import builtin_path
from smallpert.analysis.errors import SmallpertError
from smallpert.analysis.flying_qualities import WORSE_THAN_LEVEL_3
from smallpert.analysis.flying_qualities.condition import rate_condition


def _deciding(result, key):
    # What the tables print: the criterion's Level, then its deciding limit (the Level it
    # belongs to, quantity, bound, value) and paragraph.
    rating = result.rating[key]
    c = rating.deciding
    return rating.level, c.level, c.quantity, c.bound, c.value, rating.paragraph


def test_nt33a_power_approach_from_its_file_with_the_limits_used():
    result = rate_condition(load_aircraft("nt33a").condition("FC1"))
    assert result.context_source == {"class": "aircraft file", "category": "aircraft file",
                                     "phase": "aircraft file"}
    assert (result.rating.aircraft_class, result.rating.category, result.rating.phase) == (
        "IV", "C", "PA")
    # CR-2144 Table II-6: n_z/α 6.37 g/rad and CAP 0.392 (θ̈(0)/Δn); 0.2 % is the rounding of
    # the printed figures plus the 0.13 % of the steady-state formula (load_factor.py).
    handling = reference("nt33a")["handling"]
    assert result.load_factor_per_alpha == pytest.approx(handling["load_factor_per_alpha"],
                                                         rel=0.002)
    assert result.pitch_acceleration_per_load_factor == pytest.approx(
        handling["control_anticipation_parameter"], rel=0.002)
    # MIL-F-8785C's CAP is ω_nsp²/(n/α): 1.5945²/6.379 = 0.3986, 1.7 % above CR-2144's.
    assert result.control_anticipation_parameter == pytest.approx(
        result.metrics.short_period_frequency**2 / result.load_factor_per_alpha, rel=1e-12)
    assert result.control_anticipation_parameter / 0.392 - 1 == pytest.approx(0.017, abs=0.002)
    # Level, deciding limit (quantity, bound, value) and paragraph of each criterion,
    # Category C, Class IV:
    assert _deciding(result, "phugoid") == (1, 1, "phugoid_damping", "min", 0.04, "3.2.1.2")
    assert _deciding(result, "short_period_frequency") == (   # Figure 3 floor, nearest limit
        1, 1, "short_period_frequency", "min", 0.86, "3.2.2.1.1")
    assert _deciding(result, "short_period_damping") == (      # Table IV: 0.35 ≤ ζ ≤ 1.30
        1, 1, "short_period_damping", "max", 1.30, "3.2.2.1.2")
    assert _deciding(result, "dutch_roll") == (                # Table VI Level 1: ζω > 0.15
        2, 1, "dutch_roll_zeta_omega", "min", 0.15, "3.3.1.1")  # missed, so Level 2
    assert result.rating["dutch_roll"].limit.value == 0.05     # Level 2's nearest: ζω > 0.05
    assert _deciding(result, "roll_mode") == (1, 1, "roll_time_constant", "max", 1.0, "3.3.1.2")
    assert _deciding(result, "spiral") == (1, 1, "spiral_time_to_double", "min", 12.0, "3.3.1.3")
    assert result.metrics.spiral_time_to_double == math.inf   # convergent spiral
    assert result.level == 2


def test_f104a_power_approach_with_class_and_category_given(tmp_path):
    # A copy of the F-104A file without class, category or phase: Class IV (fighter, 1.3),
    # Category C and phase PA (power approach, 1.4) come from the arguments, and give the
    # same rating as the built-in file, which states them.
    document = builtin_document()
    del document["class"]
    for key in ("category", "phase"):
        del document["conditions"]["FC1"][key]
    condition = load_aircraft(str(write(tmp_path, document, "f104a.toml"))).condition("FC1")
    with pytest.raises(SmallpertError, match=r"f104a.toml: condition 'FC1': no airplane "
                                             r"class: expected key 'class'"):
        rate_condition(condition)
    result = rate_condition(condition, aircraft_class="IV", category="C", phase="PA")
    assert result.context_source == {"class": "argument", "category": "argument",
                                     "phase": "argument"}
    from_file = rate_condition(load_aircraft("f104a").condition("FC1"))
    assert from_file.context_source == {"class": "aircraft file", "category": "aircraft file",
                                        "phase": "aircraft file"}
    assert from_file.level == result.level
    assert _deciding(result, "phugoid") == (1, 1, "phugoid_damping", "min", 0.04, "3.2.1.2")
    assert _deciding(result, "short_period_frequency") == (   # n/α 4.64 ≥ 2.7
        1, 1, "load_factor_per_alpha", "min", 2.7, "3.2.2.1.1")
    assert _deciding(result, "short_period_damping") == (      # ζsp 0.323 ≥ 0.25, < 0.35
        2, 1, "short_period_damping", "min", 0.35, "3.2.2.1.2")
    assert _deciding(result, "dutch_roll") == (                # ζd −0.0344: not > 0
        WORSE_THAN_LEVEL_3, 3, "dutch_roll_damping", "min", 0.0, "3.3.1.1")
    assert _deciding(result, "roll_mode") == (1, 1, "roll_time_constant", "max", 1.0, "3.3.1.2")
    assert _deciding(result, "spiral") == (1, 1, "spiral_time_to_double", "min", 12.0, "3.3.1.3")
    assert result.rating["spiral"].limit.measured == pytest.approx(850, rel=0.01)
    record = result.to_json()
    assert set(record) == {"aircraft", "condition", "specification", "class", "category",
                           "phase", "level", "criteria", "context_source", "figures", "modes"}
    assert record["level"] == WORSE_THAN_LEVEL_3
    assert [c["mode"] for c in record["criteria"]] == [
        "phugoid", "short period", "short period", "dutch roll", "roll", "spiral"]
    assert record["figures"]["load_factor_per_alpha"]["value"] == pytest.approx(4.64, abs=0.005)
    assert [m["name"] for m in record["modes"]["lateral"]] == ["roll", "dutch roll", "spiral"]


def test_arguments_override_the_file_and_lateral_only_conditions_say_why():
    nt33a = load_aircraft("nt33a").condition("FC1")
    cruise = rate_condition(nt33a, category="A")
    # The file's phase PA is a Category C phase: with Category A asked for, it is left out.
    assert cruise.context_source == {"class": "aircraft file", "category": "argument",
                                     "phase": "not given"}
    assert cruise.rating.phase is None
    assert cruise.rating["short_period_frequency"].citation.endswith("Figure 1 (p. 14)")
    with pytest.raises(SmallpertError, match="flight phase 'PA' is not in Category A"):
        rate_condition(nt33a, category="A", phase="PA")
    m08 = rate_condition(load_aircraft("f104a").condition("M0.8"), aircraft_class="IV",
                         category="A", phase="CO")
    for key in ("phugoid", "short_period_frequency", "short_period_damping"):
        assert m08.rating[key].reason == "no longitudinal model"
    assert m08.load_factor_per_alpha is None
    assert m08.to_json()["figures"]["load_factor_per_alpha"]["value"] is None


def test_coupled_longitudinal_modes_are_not_rated_as_a_short_period(tmp_path: Path):
    # The F-104A FC1 with Mq = −2.0, Xu = −0.6, Mw = −0.0005 (tests/test_modes.py): a pitch
    # subsidence, a third oscillatory mode and a speed subsidence. No figure of MIL-F-8785C
    # 3.2 applies; the rating says so rather than rating the coupled pair as a short period.
    text = builtin_path("f104a").read_text(encoding="utf-8")
    for key, old, new in (("Xu", "-0.0737", "-0.6"), ("Mw", "-0.00732", "-0.0005"),
                          ("Mq", "-0.317", "-2.0")):
        text = text.replace(f"{key} = {old}", f"{key} = {new}", 1)
    path = tmp_path / "f104a-coupled.toml"
    path.write_text(text, encoding="utf-8")
    result = rate_condition(load_aircraft(path).condition("FC1"), aircraft_class="IV",
                            category="C", phase="PA")
    assert result.longitudinal.names() == ("pitch subsidence", "third oscillatory mode",
                                           "speed subsidence")
    for key in ("short_period_frequency", "short_period_damping", "phugoid"):
        assert result.rating[key].level is None
        assert "third oscillatory mode" in result.rating[key].reason
    assert result.rating["roll_mode"].level == 1
