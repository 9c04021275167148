"""Flying-qualities Levels per MIL-F-8785C: limit edges, two aircraft, scalar == batched.

References: MIL-F-8785C (5 November 1980) for every limit (the edge table below is typed
from its pages, independently of the data file, and a test proves it covers every limit the
data file holds); NASA CR-2144 for the NT-33A (tests/data/flying_qualities_cr2144.toml) and
the F-104A (tests/f104a_fc1_equations.py, CR-2144's body-axis equations, and
tests/data/cr2144_f104a.toml).
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from types import SimpleNamespace

import f104a_fc1_equations as fc1
import numpy as np
import pytest
from reference_data import reference

from smallpert.analysis.errors import SmallpertError
from smallpert.analysis.flying_qualities import (
    NOT_RATED,
    WORSE_THAN_LEVEL_3,
    FlyingQualityMetrics,
    load_factor_per_alpha,
    load_factor_per_alpha_from_derivatives,
    load_factor_per_alpha_from_lift,
    load_specification,
    metrics_from_modes,
    pitch_acceleration_per_load_factor,
    rate,
    rate_levels,
    worst_level,
)
from smallpert.analysis.flying_qualities.tables import DATA_FILE

DATA = Path(__file__).resolve().parent / "data" / "flying_qualities_cr2144.toml"
ALL_CLASSES = ("I", "II-C", "II-L", "III", "IV")
W = WORSE_THAN_LEVEL_3


@dataclass(frozen=True)
class Edge:
    """One limit of MIL-F-8785C: Levels just below, at and just above ``value``."""

    criterion: str
    categories: str
    classes: tuple[str, ...]
    quantity: str
    value: float
    below: int
    at: int
    above: int
    fixed: dict = field(default_factory=dict)
    phase: str | None = None
    covers: tuple[str, float] | None = None  # the limit exercised when not (quantity, value)


I_IV, II_III = ("I", "IV"), ("II-C", "II-L", "III")
I_IIC_IV, IIL_III = ("I", "II-C", "IV"), ("II-L", "III")
SP = "short_period_frequency"
NA = "load_factor_per_alpha"
CAP = "control_anticipation_parameter"
DRZ, DRW = "dutch_roll_damping", "dutch_roll_frequency"


def _dutch_roll_edges() -> list[Edge]:
    # Table VI (p. 22); 3.3.1.1 "shall exceed": every bound exclusive. ζ edges at ω = 10
    # (ζω clear); ω edges at ζ = 0.9 (ζω = 0.36 > 0.35 at ω = 0.4); ζω edges vary ω at a
    # power-of-two ζ, so that ζ·ω equals the limit exactly.
    edges = []
    rows = [("A", I_IV, 0.19, 0.35, 1.0, None), ("A", II_III, 0.19, 0.35, 0.4, None),
            ("A", ("IV",), 0.4, None, 1.0, "CO"), ("A", ("IV",), 0.4, None, 1.0, "GA"),
            ("B", ALL_CLASSES, 0.08, 0.15, 0.4, None), ("C", I_IIC_IV, 0.08, 0.15, 1.0, None),
            ("C", IIL_III, 0.08, 0.10, 0.4, None)]
    for category, classes, zeta1, zeta_omega1, omega1, phase in rows:
        ctx = {"categories": category, "classes": classes, "phase": phase}
        edges += [Edge("dutch_roll", quantity=DRZ, value=zeta1, below=2, at=2, above=1,
                       fixed={DRW: 10.0}, **ctx),
                  Edge("dutch_roll", quantity=DRZ, value=0.02, below=3, at=3, above=2,
                       fixed={DRW: 10.0}, **ctx),
                  Edge("dutch_roll", quantity=DRZ, value=0.0, below=W, at=W, above=3,
                       fixed={DRW: 10.0}, **ctx),
                  Edge("dutch_roll", quantity=DRW, value=0.4, below=W, at=W,
                       above=1 if omega1 == 0.4 else 2, fixed={DRZ: 0.9}, **ctx)]
        if omega1 == 1.0:
            edges.append(Edge("dutch_roll", quantity=DRW, value=1.0, below=2, at=2, above=1,
                              fixed={DRZ: 0.9}, **ctx))
        if zeta_omega1 is not None:
            zeta = 0.25 if zeta1 > 0.125 else 0.125
            edges.append(Edge("dutch_roll", quantity=DRW, value=zeta_omega1 / zeta, below=2,
                              at=2, above=1, fixed={DRZ: zeta}, **ctx,
                              covers=("dutch_roll_zeta_omega", zeta_omega1)))
        edges.append(Edge("dutch_roll", quantity=DRW, value=0.05 / 0.0625, below=3, at=3,
                          above=2, fixed={DRZ: 0.0625}, **ctx,
                          covers=("dutch_roll_zeta_omega", 0.05)))
    return edges


def _roll_edges() -> list[Edge]:
    # Table VII (p. 23), "no greater than": inclusive maxima; τR > 0 (stable, 6.2.6).
    edges = []
    for category, classes, l1, l2 in [("A", I_IV, 1.0, 1.4), ("A", II_III, 1.4, 3.0),
                                      ("B", ALL_CLASSES, 1.4, 3.0), ("C", I_IIC_IV, 1.0, 1.4),
                                      ("C", IIL_III, 1.4, 3.0)]:
        q, c = "roll_time_constant", {"categories": category, "classes": classes}
        edges += [Edge("roll_mode", quantity=q, value=0.0, below=W, at=W, above=1, **c),
                  Edge("roll_mode", quantity=q, value=l1, below=1, at=1, above=2, **c),
                  Edge("roll_mode", quantity=q, value=l2, below=2, at=2, above=3, **c),
                  Edge("roll_mode", quantity=q, value=10.0, below=3, at=3, above=W, **c)]
    return edges


def _short_period_frequency_edges() -> list[Edge]:
    # Figures 1-3 (pp. 14-16): CAP lines printed on the figures; frequency floors and n/α
    # minimums read off them. CAP edges at ω = 6 (floors and n/α minimums clear); floor
    # edges at an n/α where the floor, not the CAP line, bounds; n/α edges at ω = 2.
    e, A, B, C = "short_period_frequency", "A", "B", "C"
    edges = []
    for category, classes, low3, low1 in [(A, ALL_CLASSES, 0.16, 0.28),
                                          (B, ALL_CLASSES, 0.038, 0.085),
                                          (C, I_IIC_IV, 0.096, 0.16), (C, IIL_III, 0.096, 0.16)]:
        c = {"categories": category, "classes": classes, "fixed": {SP: 6.0}}
        edges += [Edge(e, quantity=CAP, value=low3, below=W, at=2, above=2, **c),
                  Edge(e, quantity=CAP, value=low1, below=2, at=1, above=1, **c),
                  Edge(e, quantity=CAP, value=3.6, below=1, at=1, above=2, **c),
                  Edge(e, quantity=CAP, value=10.0, below=2, at=2, above=3, **c)]
    edges += [
        Edge(e, A, ALL_CLASSES, SP, 1.0, below=2, at=1, above=1, fixed={NA: 2.5}),
        Edge(e, A, ALL_CLASSES, SP, 0.6, below=3, at=2, above=2, fixed={NA: 1.5}),
        Edge(e, C, I_IIC_IV, SP, 0.86, below=2, at=1, above=1, fixed={NA: 3.0}),
        Edge(e, C, I_IIC_IV, SP, 0.6, below=W, at=2, above=2, fixed={NA: 3.0}),
        Edge(e, C, I_IIC_IV, SP, 0.6, below=W, at=W, above=3, fixed={NA: 1.5}),  # "greater than"
        Edge(e, C, I_IIC_IV, NA, 2.7, below=2, at=1, above=1, fixed={SP: 2.0}),
        Edge(e, C, I_IIC_IV, NA, 1.7, below=3, at=2, above=2, fixed={SP: 2.0}),
        Edge(e, C, IIL_III, SP, 0.7, below=2, at=1, above=1, fixed={NA: 2.5}),
        Edge(e, C, IIL_III, SP, 0.4, below=3, at=2, above=2, fixed={NA: 1.2}),
        Edge(e, C, IIL_III, NA, 2.0, below=2, at=1, above=1, fixed={SP: 2.0}),
        Edge(e, C, IIL_III, NA, 1.0, below=3, at=2, above=2, fixed={SP: 2.0}),
    ]
    return edges


EDGES: list[Edge] = [
    # Table IV (p. 13), "within the limits": inclusive.
    *[Edge("short_period_damping", cat, ALL_CLASSES, "short_period_damping", v, b, a, u)
      for cat in ("A", "C")
      for v, b, a, u in [(0.15, W, 3, 3), (0.25, 3, 2, 2), (0.35, 2, 1, 1), (1.30, 1, 1, 2),
                         (2.00, 2, 2, 3)]],
    *[Edge("short_period_damping", "B", ALL_CLASSES, "short_period_damping", v, b, a, u)
      for v, b, a, u in [(0.15, W, 3, 3), (0.20, 3, 2, 2), (0.30, 2, 1, 1), (2.00, 1, 1, 3)]],
    # 3.2.1.2 (p. 12), "at least": inclusive; Level 3 by the time to double.
    *[Edge("phugoid", cat, ALL_CLASSES, q, v, b, a, u, fixed)
      for cat in "ABC"
      for q, v, b, a, u, fixed in [
          ("phugoid_damping", 0.04, 2, 1, 1, {"phugoid_frequency": 0.2}),
          ("phugoid_damping", 0.0, 3, 2, 2, {"phugoid_frequency": 0.2}),
          ("phugoid_time_to_double", 55.0, W, 3, 3, {"phugoid_damping": -0.1})]],
    # Table VIII (p. 23), "greater than": exclusive.
    *[Edge("spiral", cat, ALL_CLASSES, "spiral_time_to_double", v, b, a, u)
      for cat, l1 in (("A", 12.0), ("B", 20.0), ("C", 12.0))
      for v, b, a, u in [(4.0, W, W, 3), (8.0, 3, 3, 2), (l1, 2, 2, 1)]],
    *_dutch_roll_edges(),
    *_roll_edges(),
    *_short_period_frequency_edges(),
]


def _edge_cases():
    for edge in EDGES:
        for cls in edge.classes:
            yield pytest.param(edge, cls, id=f"{edge.criterion}-{edge.categories}-{cls}-"
                                              f"{edge.phase or ''}-{edge.quantity}={edge.value:g}")


def _code(metrics: FlyingQualityMetrics, cls: str, category: str, phase=None) -> dict:
    return {r.key: r.code for r in rate(metrics, cls, category, phase).ratings}


@pytest.mark.parametrize(("edge", "cls"), list(_edge_cases()))
def test_every_limit_edge_gives_the_adjacent_level(edge, cls):
    values = [np.nextafter(edge.value, -np.inf), edge.value, np.nextafter(edge.value, np.inf)]
    expected = [edge.below, edge.at, edge.above]
    scalar = [_code(FlyingQualityMetrics(**edge.fixed, **{edge.quantity: x}), cls,
                    edge.categories, edge.phase)[edge.criterion] for x in values]
    assert scalar == expected
    arrays = {k: np.full(3, v) for k, v in edge.fixed.items()} | {edge.quantity: np.array(values)}
    batched = rate_levels(arrays, cls, edge.categories, edge.phase)[edge.criterion]
    assert batched.tolist() == expected


def _limits_in_data():
    spec = load_specification()
    found = set()
    for key, criterion in spec.criteria.items():
        for category, phases in spec.categories.items():
            for cls in ALL_CLASSES:
                for phase in (None, *phases):
                    for row in criterion.select(cls, category, phase):
                        for limit in row.limits:
                            found.add((key, category, cls, phase if row.phases else None,
                                       limit.quantity, limit.value))
    return found


def test_edge_table_covers_every_limit_of_the_data_file():
    # The data file and this test's table are two transcriptions of the specification: a
    # limit in the data that the table does not test (or tests at another value) fails here.
    covered = set()
    for edge in EDGES:
        quantity, value = edge.covers or (edge.quantity, edge.value)
        for cls in edge.classes:
            covered.add((edge.criterion, edge.categories, cls, edge.phase, quantity, value))
    # ζ_d·ω_nd > 0 (Table VI, Level 3 and CO/GA "-") is the ζ_d > 0 edge: ζ·ω > 0 iff ζ > 0.
    missing = {c for c in _limits_in_data() - covered
               if not (c[4] == "dutch_roll_zeta_omega" and c[5] == 0.0)}
    assert missing == set()


def test_table_vi_increase_with_roll_to_sideslip_ratio():
    # Table VI note: min ζdωnd += k(ωnd²|φ/β|d − 20) above 20 (rad/s)², k = .014/.009/.005.
    # ζ 0.5, ω 2 (ζω 1.0), |φ/β| 50: x = 200, minima 0.15+2.52, 0.05+1.62, 0+0.90 → Level 3.
    base = {"dutch_roll_damping": 0.5, "dutch_roll_frequency": 2.0}
    plain = rate(FlyingQualityMetrics(**base), "I", "B")["dutch_roll"]
    raised = rate(FlyingQualityMetrics(**base, dutch_roll_phi_beta=50.0), "I", "B")["dutch_roll"]
    at20 = rate(FlyingQualityMetrics(**base, dutch_roll_phi_beta=5.0), "I", "B")["dutch_roll"]
    assert (plain.level, raised.level, at20.level) == (1, 3, 1)
    assert raised.missed.quantity == "dutch_roll_zeta_omega"
    assert raised.missed.value == pytest.approx(0.05 + 0.009 * 180.0, abs=1e-12)
    assert raised.limit.value == pytest.approx(0.005 * 180.0, abs=1e-12)
    assert "not applied" in plain.notes[0] and "not needed" in at20.notes[0]
    codes = rate_levels({**{k: np.full(3, v) for k, v in base.items()},
                         "dutch_roll_phi_beta": np.array([np.nan, 50.0, 5.0])}, "I", "B")
    assert codes["dutch_roll"].tolist() == [1, 3, 1]


def test_table_vi_class_iii_needs_no_more_than_zeta_07():
    # Table VI footnote *: ζd 0.7 "is the maximum required for Class III". At ω 0.45 the
    # ζω = 0.315 misses Category A's 0.35; ζ = 0.7 still gives Class III Level 1.
    def level(zeta, cls):
        return rate(FlyingQualityMetrics(dutch_roll_damping=zeta, dutch_roll_frequency=0.45),
                    cls, "A")["dutch_roll"].level
    assert (level(0.7, "III"), level(0.6999, "III"), level(0.7, "II-L")) == (1, 2, 2)
    codes = rate_levels({DRZ: [0.7, 0.6999], DRW: 0.45}, "III", "A")["dutch_roll"]
    assert codes.tolist() == [1, 2]


def _random_metrics(rng: np.random.Generator, n: int, with_cap: bool) -> dict[str, np.ndarray]:
    """Random figures spanning every limit, a quarter of each set exactly on a limit value."""
    spec = load_specification()
    values: dict[str, set] = {}
    for criterion in spec.criteria.values():
        for row in criterion.rows:
            for limit in row.limits:
                values.setdefault(limit.quantity, set()).add(limit.value)
    spans = {"short_period_damping": (-0.3, 2.5), SP: (0.0, 7.0), NA: (0.5, 30.0),
             CAP: (0.0, 12.0), "phugoid_damping": (-0.2, 0.3), "phugoid_frequency": (0.05, 0.4),
             "phugoid_time_to_double": (20.0, 90.0), DRZ: (-0.1, 0.8), DRW: (0.2, 3.0),
             "dutch_roll_phi_beta": (0.0, 30.0), "roll_time_constant": (-1.0, 12.0),
             "spiral_time_to_double": (0.0, 30.0)}
    out = {}
    for name, (low, high) in spans.items():
        if name == (NA if with_cap else CAP):
            continue
        x = rng.uniform(low, high, n)
        exact = sorted(values.get(name, ()))
        if exact:
            pick = rng.random(n) < 0.25
            x[pick] = rng.choice(exact, pick.sum())
        x[rng.random(n) < 0.05] = np.nan
        out[name] = x
    for name in ("phugoid_time_to_double", "spiral_time_to_double"):
        out[name][rng.random(n) < 0.1] = np.inf
    out["phugoid_time_to_double"][rng.random(n) < 0.5] = np.nan   # derived from ζ, ω instead
    out["dutch_roll_phi_beta"][rng.random(n) < 0.5] = np.nan
    # ζ_d·ω_nd exactly on its limits: power-of-two ζ times limit/ζ.
    on = rng.random(n) < 0.2
    zeta = rng.choice([0.0625, 0.125, 0.25], on.sum())
    out[DRZ][on] = zeta
    out[DRW][on] = rng.choice([0.05, 0.10, 0.15, 0.35], on.sum()) / zeta
    return out


def _contexts():
    for category, phases in (("A", (None, "CO")), ("B", (None,)), ("C", (None, "PA"))):
        for cls in ALL_CLASSES:
            for phase in phases:
                yield cls, category, phase


def test_batched_equals_scalar_on_random_and_exact_limit_inputs():
    rng = np.random.default_rng(8785)
    disagreements = []
    for with_cap in (False, True):
        arrays = _random_metrics(rng, 1500, with_cap)
        for cls, category, phase in _contexts():
            batched = rate_levels(arrays, cls, category, phase)
            for i in range(1500):
                metrics = FlyingQualityMetrics(**{k: float(v[i]) for k, v in arrays.items()})
                for key, code in _code(metrics, cls, category, phase).items():
                    if batched[key][i] != code:
                        disagreements.append((cls, category, phase, key, i))
        spread = {k: np.bincount(v, minlength=5) for k, v in batched.items()}
        assert all((counts[1:] > 0).sum() >= 3 for counts in spread.values()), spread
    assert disagreements == []


def test_batched_input_errors_and_worst_level():
    with pytest.raises(SmallpertError, match="not both"):
        rate_levels({NA: [5.0], CAP: [0.3]}, "IV", "A")
    with pytest.raises(SmallpertError, match="unknown quantity 'dutch_roll_zeta'"):
        rate_levels({"dutch_roll_zeta": [0.1]}, "IV", "A")
    with pytest.raises(SmallpertError, match="derived"):
        rate_levels({"dutch_roll_zeta_omega": [0.1]}, "IV", "A")
    codes = rate_levels({"roll_time_constant": [0.5, 2.0], "spiral_time_to_double": [30.0, 5.0]},
                        "IV", "C")
    assert worst_level(codes).tolist() == [1, 3]


@pytest.mark.parametrize(("cls", "category", "phase", "message"), [
    ("V", "A", None, "airplane class 'V' unknown"),
    ("IV", "D", None, "category 'D' unknown"),
    ("IV", "C", "CO", "flight phase 'CO' is not in Category C"),
    ("II", "C", None, "give aircraft class II-C or II-L"),
])
def test_bad_context_raises_one_line_error(cls, category, phase, message):
    with pytest.raises(SmallpertError, match=message):
        rate(FlyingQualityMetrics(), cls, category, phase)


def test_class_ii_accepted_where_no_table_splits_it_and_suffixes_ignored():
    m = FlyingQualityMetrics(roll_time_constant=1.2, dutch_roll_damping=0.1,
                             dutch_roll_frequency=0.5)
    assert _code(m, "II", "B") == _code(m, "II-L", "B") == _code(m, "II-C", "B")
    assert _code(m, "IV-C", "C") == _code(m, "IV", "C")


def test_data_file_cites_every_row_and_states_what_it_leaves_out():
    spec = load_specification()
    assert spec.source["designation"] == "MIL-F-8785C" and spec.source["date"] == "1980-11-05"
    for criterion in spec.criteria.values():
        assert criterion.paragraph.startswith("3.") and criterion.omitted
        for row in criterion.rows:
            assert row.reference and 12 <= row.page <= 23
    read_off = [limit.note for c in spec.criteria.values() for row in c.rows
                for limit in row.limits if limit.note and "read off the grid" in limit.note]
    assert len(read_off) == 3   # Figure 3: 0.86 rad/s, n/α 2.7 and 1.7 (not on grid lines)


def test_bad_data_file_names_file_and_key(tmp_path):
    text = DATA_FILE.read_text(encoding="utf-8")
    bad = tmp_path / "limits.toml"
    bad.write_text(text.replace('quantity = "spiral_time_to_double", min = 12.0',
                                'quantity = "spiral_time", min = 12.0', 1), encoding="utf-8")
    with pytest.raises(SmallpertError, match=r"limits.toml: key 'criteria.spiral.rows\[0\]"
                                             r".limits\[0\].quantity'"):
        load_specification(bad)


def test_missing_modes_are_not_rated_with_their_reason():
    def mode(name, roots, omega=None, zeta=None, tau=None, status="convergent"):
        return SimpleNamespace(name=name, eigenvalues=roots, natural_frequency=omega,
                               damping_ratio=zeta, time_constant=tau, time_to_double=None,
                               status=status)
    longitudinal = [mode("short period", (complex(-1, 1), complex(-1, -1)), 1.414, 0.707),
                    mode("phugoid", (-0.02, -0.3), 0.077, 2.07)]
    lateral = [mode("lateral phugoid", (complex(-0.3, 0.4), complex(-0.3, -0.4)), 0.5, 0.6),
               mode("dutch roll", (complex(-0.2, 2), complex(-0.2, -2)), 2.01, 0.0995)]
    result = rate(metrics_from_modes(longitudinal, lateral), "IV", "B")
    assert result["phugoid"].verdict == ("not rated: phugoid is two real roots (-0.02, -0.3), "
                                         "not an oscillation")
    for key in ("roll_mode", "spiral"):
        assert result[key].level is None and "lateral phugoid" in result[key].reason
    assert result["short_period_frequency"].reason == "load_factor_per_alpha not given"
    assert result["short_period_damping"].level == 1 and result["dutch_roll"].level == 1
    no_lateral = rate(metrics_from_modes(longitudinal, None), "IV", "B")
    assert no_lateral["dutch_roll"].reason == "no lateral model"


# ---------------------------------------------------------------------------------------
# NT-33A (CR-2144 Section II), from its published roots.

def _nt33a() -> dict:
    return tomllib.loads(DATA.read_text(encoding="utf-8"))["nt33a"]


def _nt33a_u0(nt) -> float:
    return nt["airspeed"] * math.cos(math.radians(nt["alpha0_deg"]))


def test_nt33a_load_factor_per_alpha_and_cap_against_cr2144():
    # Table II-6: n_z/α 6.37 g/rad, CAP 0.392. The steady state at constant speed (6.2.5's
    # definition) reproduces 6.37 to 0.13 % (6.373 with g = 32.2: within print rounding);
    # tolerance 0.2 %. CR-2144's CAP is θ̈(0)/Δn_ss: 0.3915, same tolerance. The simpler
    # formulas are 0.6 % to 4 % off and must stay so (they omit the elevator's lift).
    nt, g = _nt33a(), 32.174
    d, u0 = nt["dimensional"], _nt33a_u0(nt)
    n_alpha = load_factor_per_alpha_from_derivatives(d, U0=u0, g=g)
    assert n_alpha == pytest.approx(nt["published"]["load_factor_per_alpha"], rel=0.002)
    cap = pitch_acceleration_per_load_factor(Zw=d["Zw"], Mw=d["Mw"], Mwdot=d["Mwdot"],
                                             Mq=d["Mq"], Zde=d["Zde"], Mde=d["Mde"], U0=u0, g=g)
    assert cap == pytest.approx(nt["published"]["control_anticipation"], rel=0.002)
    simple = -d["Zw"] * u0 / g
    lift = load_factor_per_alpha_from_lift(dynamic_pressure=nt["dynamic_pressure"],
                                           S=nt["wing_area"], CL_alpha=nt["CL_alpha"],
                                           weight=nt["weight"])
    assert simple / 6.37 - 1 == pytest.approx(0.041, abs=0.002)
    assert lift / 6.37 - 1 == pytest.approx(0.006, abs=0.001)
    no_elevator_lift = load_factor_per_alpha(Zw=d["Zw"], Mw=d["Mw"], Mq=d["Mq"], Zde=0.0,
                                             Mde=d["Mde"], U0=u0, g=g)
    assert no_elevator_lift == pytest.approx(simple, rel=1e-12)


def _nt33a_dutch_roll_phi_beta(nt) -> tuple[float, float]:
    """ω_nd and |φ/β|_d of the NT-33A's lateral equations (CR-2144 body axes, primed)."""
    d, v, a0, g = nt["dimensional"], nt["airspeed"], math.radians(nt["alpha0_deg"]), 32.174
    A = np.array([[d["Yv"], math.sin(a0), -math.cos(a0), g * math.cos(a0) / v],
                  [d["Lbeta"], d["Lp"], d["Lr"], 0.0], [d["Nbeta"], d["Np"], d["Nr"], 0.0],
                  [0.0, 1.0, math.tan(a0), 0.0]])
    eigenvalues, vectors = np.linalg.eig(A)
    k = int(np.argmax(eigenvalues.imag))
    return abs(eigenvalues[k]), abs(vectors[3, k] / vectors[0, k])


def test_nt33a_power_approach_rating():
    # Class: the T-33 is the jet trainer of fighter pilots, "Trainer for Class IV" in 1.3's
    # Class IV list (not a "primary trainer" of Class I). In Category C every table encoded
    # here groups Class I with IV, so the choice cannot change the rating (asserted below).
    # Category C: CR-2144's condition is a power approach (PA, 1.4).
    nt = _nt33a()
    p = nt["published"]
    omega_d, phi_beta = _nt33a_dutch_roll_phi_beta(nt)
    assert omega_d == pytest.approx(p["dutch_roll_frequency"], rel=0.005)
    assert omega_d**2 * phi_beta == pytest.approx(2.74, abs=0.01)   # < 20: no Table VI increase
    metrics = FlyingQualityMetrics(
        short_period_damping=p["short_period_damping"],
        short_period_frequency=p["short_period_frequency"],
        load_factor_per_alpha=p["load_factor_per_alpha"],
        phugoid_damping=p["phugoid_damping"], phugoid_frequency=p["phugoid_frequency"],
        dutch_roll_damping=p["dutch_roll_damping"], dutch_roll_frequency=p["dutch_roll_frequency"],
        dutch_roll_phi_beta=phi_beta,
        roll_time_constant=1.0 / p["roll_inverse_time_constant"],
        spiral_time_to_double=math.inf)   # 1/T_S = +0.0318: convergent
    result = rate(metrics, "IV", "C", "PA")
    levels = {r.key: r.level for r in result.ratings}
    assert levels == {
        "phugoid": 1,                  # ζp 0.0948 ≥ 0.04 (3.2.1.2 a)
        "short_period_frequency": 1,   # CAP 1.59²/6.37 = 0.397 in 0.16..3.6; ω 1.59 ≥ 0.86;
                                       # n/α 6.37 ≥ 2.7 (Figure 3, Classes I, II-C, IV)
        "short_period_damping": 1,     # ζsp 0.622 in 0.35..1.30 (Table IV, Category C)
        "dutch_roll": 2,               # ζd 0.0609 > 0.02, ζdωnd 0.0688 > 0.05, ωnd 1.13 > 0.4
                                       # (Level 2); misses Level 1's ζd > 0.08, ζdωnd > 0.15
        "roll_mode": 1,                # τR 0.455 s ≤ 1.0 (Table VII, C, Classes I, II-C, IV)
        "spiral": 1,                   # convergent: no time to double (Table VIII)
    }
    assert result.level == 2
    dutch = result["dutch_roll"]
    assert dutch.missed.quantity == "dutch_roll_zeta_omega" and dutch.missed.value == 0.15
    assert dutch.limit.quantity == "dutch_roll_zeta_omega" and dutch.limit.value == 0.05
    assert dutch.limit.margin == pytest.approx(0.0609 * 1.13 - 0.05, abs=1e-12)
    assert "not needed" in dutch.notes[0]
    assert result["short_period_frequency"].citation == "MIL-F-8785C 3.2.2.1.1, Figure 3 (p. 16)"
    class_i = rate(metrics, "I", "C", "PA")
    assert [r.to_json() for r in class_i.ratings] == [r.to_json() for r in result.ratings]


# ---------------------------------------------------------------------------------------
# F-104A FC1 (CR-2144 Section III), from the modes smallpert computes for it.

def _f104a_metrics() -> FlyingQualityMetrics:
    """The one place this test touches the mode objects of the linear analysis."""
    from smallpert.analysis.linear.modes import identify_modes

    longitudinal = identify_modes(*fc1.longitudinal()[:2], fc1.LONGITUDINAL_STATES, fc1.V)
    lateral = identify_modes(*fc1.lateral()[:2], fc1.LATERAL_STATES, fc1.V)
    n_alpha = load_factor_per_alpha(Zw=fc1.Zw, Mw=fc1.Mw, Mq=fc1.Mq, Zde=fc1.Zde, Mde=fc1.Mde,
                                    U0=fc1.U0, g=fc1.G)
    return metrics_from_modes(longitudinal, lateral, load_factor_per_alpha=n_alpha)


def test_f104a_fc1_power_approach_rating():
    # Class IV (fighter/interceptor, 1.3), Category C (power approach, PA). The figures are
    # those the CR-2144 dimensional table gives (tests/data/cr2144_f104a.toml
    # [recomputed_modes], an independent computation): the published Table III-4
    # longitudinal ones are trust C and not used.
    recomputed = reference("f104a")["recomputed_modes"]
    short, phugoid = recomputed["short_period"], recomputed["phugoid"]
    dutch_roll = recomputed["dutch_roll"]
    m = _f104a_metrics()
    assert m.short_period_damping == pytest.approx(short["damping_ratio"], abs=0.0005)
    assert m.short_period_frequency == pytest.approx(short["natural_frequency"], abs=0.0005)
    assert m.phugoid_damping == pytest.approx(phugoid["damping_ratio"], abs=0.0005)
    assert m.dutch_roll_damping == pytest.approx(dutch_roll["damping_ratio"], abs=0.00005)
    assert m.dutch_roll_frequency == pytest.approx(dutch_roll["natural_frequency"], abs=0.0005)
    assert m.roll_time_constant == pytest.approx(
        1 / recomputed["roll"]["inverse_time_constant"], rel=0.001)
    assert m.spiral_time_to_double == pytest.approx(
        math.log(2) / -recomputed["spiral"]["inverse_time_constant"], rel=0.01)
    # Change indicators, not references: CR-2144 gives no F-104A n/α or |φ/β|, and 4.64 g/rad
    # and 17.3 are what smallpert.analysis.flying_qualities computed from the table when this test
    # was
    # written (its n/α formula is checked against the NT-33A's published Table II-6 above).
    assert m.load_factor_per_alpha == pytest.approx(4.64, abs=0.005)
    assert m.dutch_roll_frequency**2 * m.dutch_roll_phi_beta == pytest.approx(17.3, abs=0.05)
    result = rate(m, "IV", "C", "PA")
    levels = {r.key: r.level for r in result.ratings}
    assert levels == {
        "phugoid": 1,                  # ζp 0.239 ≥ 0.04
        "short_period_frequency": 1,   # CAP 1.508²/4.64 = 0.49 in 0.16..3.6; ω ≥ 0.86; n/α ≥ 2.7
        "short_period_damping": 2,     # ζsp 0.323 < 0.35 (Level 1), in 0.25..2.00 (Level 2)
        "dutch_roll": W,               # ζd −0.0344: Level 3 requires ζd > 0 (Table VI)
        "roll_mode": 1,                # τR 0.538 s ≤ 1.0
        "spiral": 1,                   # divergent, T2 ≈ 850 s > 12 s (Table VIII)
    }
    assert result.level == W
    dutch = result["dutch_roll"]
    assert (dutch.limit.quantity, dutch.limit.value, dutch.limit.met) == (DRZ, 0.0, False)
    assert dutch.verdict == "worse than Level 3"
    damping = result["short_period_damping"]
    assert (damping.missed.value, damping.limit.value) == (0.35, 0.25)
    assert damping.limit.margin == pytest.approx(m.short_period_damping - 0.25, abs=1e-15)
    batched = rate_levels({k: np.array([v]) for k, v in vars(m).items()
                           if k != "reasons" and v is not None}, "IV", "C", "PA")
    assert {k: int(v[0]) for k, v in batched.items()} == levels


def test_rating_reports_are_computed_from_the_same_numbers():
    result = rate(_f104a_metrics(), "IV", "C", "PA")
    record = result.to_json()
    assert record["level"] == W and record["class"] == "IV"
    text = result.to_markdown()
    assert "| Lateral-directional oscillations (Dutch roll) | worse than Level 3 |" in text
    # The row as the report prints it (format check); −0.0344 is [recomputed_modes] ζ_d.
    assert "dutch_roll_damping > 0 (Level 3) | -0.0344 | -0.0344 |" in text
    assert NOT_RATED not in {r["level"] for r in record["criteria"]}


def test_every_printed_row_has_a_margin_that_agrees_with_its_verdict():
    # The printed row explains its verdict: at Level 1 the deciding limit holds (margin ≥ 0),
    # below Level 1 it is a limit missed (margin < 0, or 0 on a strict bound), named with its
    # Level. Every condition of the built-in aircraft, for every class and category: the
    # Boeing 747's FC9 Dutch roll (ζ_d·ω_nd 0.033 under Level 2's 0.05) once printed "Level 3"
    # beside the Level 3 ω_nd limit it met, +0.547 rad/s.
    from smallpert.analysis.aircraft import load_aircraft
    from smallpert.analysis.flying_qualities.condition import rate_condition

    levels_seen = set()
    for name in ("f104a", "nt33a", "b747"):
        aircraft = load_aircraft(name)
        for condition in aircraft.conditions.values():
            for cls in ("I", "II-L", "III", "IV"):
                for category in "ABC":
                    rating = rate_condition(condition, aircraft_class=cls, category=category,
                                            phase=None).rating
                    for r, row in zip(rating.ratings, rating.table_rows(), strict=True):
                        if r.level is None:
                            assert row[2:5] == ("", "", ""), row
                            continue
                        levels_seen.add(r.level)
                        limit, measured, margin = row[2], row[3], row[4]
                        first = margin.replace("\u2212", "-")[:1]
                        c = r.deciding
                        if not (measured.startswith("infinite")
                                or (c.note or "").startswith("met through")):
                            # the value as printed holds or misses its limit as it does
                            shown = float(measured.replace("\u2212", "-"))
                            holds = ((shown > c.value if c.exclusive else shown >= c.value)
                                     if c.bound == "min" else
                                     (shown < c.value if c.exclusive else shown <= c.value))
                            assert holds == c.met, row
                        if r.level == 1:
                            assert first == "+" or margin.startswith("infinite"), row
                            assert "(Level" not in limit, row
                        else:
                            shown = 3 if r.level == W else r.level - 1
                            assert first == "-" or (margin.startswith("+0") and
                                                    r.deciding.exclusive), row
                            assert limit.endswith(f" (Level {shown})"), row
                            assert r.deciding.level == shown and not r.deciding.met, row
    assert levels_seen == {1, 2, 3, W}, levels_seen


def test_package_map_example_runs():
    # tests/test_docs.py skips __init__ modules; the package's own example is documentation.
    import doctest

    import smallpert.analysis.flying_qualities as package

    assert doctest.testmod(package).failed == 0


def test_a_value_just_short_of_its_limit_is_not_printed_as_the_limit():
    # ζ_sp 0.349996 misses Level 1's 0.35 (Category C, Class IV) by 4e-6: at four figures it
    # would print 0.35 beside "short_period_damping ≥ 0.35 (Level 1)" and Level 2.
    from smallpert.analysis.flying_qualities.metrics import FlyingQualityMetrics

    result = rate(FlyingQualityMetrics(short_period_damping=0.349996), "IV", "C")
    rows = dict((row[0], row) for row in result.table_rows())
    row = rows[result["short_period_damping"].title]
    assert row[1:4] == ("Level 2", "short_period_damping ≥ 0.35 (Level 1)", "0.349996"), row
    assert row[4].startswith("-4e-06"), row
    # met by as little: printed above the limit, not on it
    result = rate(FlyingQualityMetrics(short_period_damping=0.350004), "IV", "C")
    row = dict((row[0], row) for row in result.table_rows())[result["short_period_damping"].title]
    assert row[1] == "Level 1" and float(row[3]) > 0.35, row
