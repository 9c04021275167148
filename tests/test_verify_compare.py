"""`smallpert verify`: correct hand derivations pass, each classic mistake is caught.

Every mistake is made once, on a correct set, and must be reported at exactly the entries
it changes, with the hint that names it. The values are CR-2144's F-104A flight condition 1
(θ0 = α0 = 2.3°, so that W0 and the θ0 terms are not zero; Heffley & Jewell 1972).
"""

from __future__ import annotations

import copy
import json
from pathlib import Path

import pytest
import sympy as sp
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from verify_cases import (
    DEFAULT_INPUTS,
    DEFAULT_PARAMETERS,
    EXPLICIT_LONGITUDINAL,
    NELSON_ASSUMPTIONS,
    NELSON_LATERAL,
    NELSON_LONGITUDINAL,
    body_axis,
    entry,
    example_for_current_model,
    fc1_values,
    file_for_current_model,
    for_current_model,
    forms,
    level_values,
    model_additions,
    model_change_entries,
    not_passing,
    run,
)

from smallpert.derivation.verify.compare import VerifyError, complete_values, verify
from smallpert.derivation.verify.expected import expected_from_forms
from smallpert.derivation.verify.expressions import parse_expression
from smallpert.derivation.verify.report import (
    DIFFERS,
    EQUAL,
    EQUAL_AT_CONDITION,
    EQUAL_NUMERICALLY,
    PASSING,
)
from smallpert.derivation.verify.symbols import hand_symbols, symbol

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "verify" / "body_axis.toml"
MWDOT = "Mẇ coupling is missing"
THETA0 = "θ0 terms are missing"
W0 = "W0 terms are missing"
MIXED = "dimensional and dimensionless derivatives mixed"


def only(report, group, *positions):
    """The set's given entries that do not pass are exactly ``positions``."""
    assert not_passing(report, group) == set(positions)


def hint(report, group, matrix, row, column):
    return entry(report, group, matrix, row, column).hint


# --- correct derivations --------------------------------------------------------------


def test_both_routes_to_the_derived_forms_give_identical_matrices():
    emitted, derived = forms(), expected_from_forms()
    assert emitted.keys() == derived.keys()
    for name, form in derived.items():
        other = emitted[name]
        assert (other.states, other.inputs, other.parameters) == \
            (form.states, form.inputs, form.parameters)
        for key in "MAB":
            assert getattr(other, key) == getattr(form, key), (name, key)


def test_body_axis_derivation_at_theta0_passes_entry_by_entry():
    report = run(body_axis())
    assert report.passes
    for s in report.sets:
        assert {e.status for e in s.entries} == {EQUAL}
        assert s.inputs == forms()[s.form].inputs  # every column of B compared
        assert len(s.entries) == 16 + 16 + 4 * len(s.inputs)


def test_the_example_hand_file_passes_by_both_routes(tmp_path):
    for route in ("emitted", "derivation"):
        report = verify(example_for_current_model(EXAMPLE, tmp_path), fc1_values(), route=route)
        assert report.passes, route


def test_the_example_as_shipped_differs_exactly_where_a_model_change_touched_it():
    # The example is the default model's derivation, with its inputs named: in the default
    # model it passes; after a model change it does not pass at exactly the entries the
    # change touched (of B, the named inputs' columns only), by both routes.
    for route in ("emitted", "derivation"):
        report = verify(EXAMPLE, fc1_values(), route=route)
        for s in report.sets:
            touched = {(m, r, c) for m, r, c in model_change_entries(s.form)
                       if m != "B" or c in s.inputs}
            assert not_passing(report, s.name) == touched, route
            assert s.passes == (not touched)
        assert report.passes == (not any(model_change_entries(s.form) for s in report.sets))


# --- the tests' own statement of a model change --------------------------------------


def _changed_model():
    """The derived forms as if M_q̇ and a canard were added (names only: what the
    extension reads), and as the default model has them."""
    import dataclasses

    changed, default = {}, {}
    for name, form in forms().items():
        group = name.split("_")[0]
        own = tuple(p for p in form.parameters if p in DEFAULT_PARAMETERS[group])
        default[name] = dataclasses.replace(form, parameters=own,
                                            inputs=DEFAULT_INPUTS[group])
        extra = ("Mqdot", "Xdc") if group == "longitudinal" else ()
        changed[name] = dataclasses.replace(
            form, parameters=own + extra,
            inputs=DEFAULT_INPUTS[group] + (("delta_c",) if extra else ()))
    return changed, default


def test_the_extension_states_exactly_what_the_model_added():
    changed, default = _changed_model()
    sets = {**body_axis(), "longitudinal": {**EXPLICIT_LONGITUDINAL,
                                            "B": "[Xde XdT; Zde ZdT; Mde MdT; 0 0]"}}
    # The default model: nothing to state, the sets come back as they are.
    assert for_current_model(sets, default) == sets
    assert model_additions("longitudinal", default) == ((), ())
    extended = for_current_model(sets, changed)
    assert extended["lateral"] == sets["lateral"]
    longitudinal = extended["longitudinal"]
    assert longitudinal["assume"] == [*EXPLICIT_LONGITUDINAL["assume"], "Mqdot = 0", "Xdc = 0"]
    assert longitudinal["inputs"] == ["delta_e", "delta_T", "delta_c"]
    assert longitudinal["B"] == [["Xde", "XdT", 0], ["Zde", "ZdT", 0], ["Mde", "MdT", 0],
                                 ["0", "0", 0]]  # the literal's entries, as typed
    assert longitudinal["A"] == EXPLICIT_LONGITUDINAL["A"]
    # In this tree: unchanged exactly when the model is the default one.
    text = EXAMPLE.read_text(encoding="utf-8")
    additions = [model_additions(group) for group in DEFAULT_INPUTS]
    unchanged = for_current_model(body_axis()) == body_axis()
    assert unchanged is (additions == [((), ())] * 2)
    assert (file_for_current_model(text) == text) is unchanged


def test_the_extension_compares_every_entry_of_the_default_model():
    # Not vacuous after a model change: every derived entry is compared, and the
    # expected value of each is the current derived entry with only the added parameters
    # set to zero (the default model's entry), nonzero where the default model has a term.
    symbols = hand_symbols({n for f in forms().values() for n in f.parameters})
    report = run(body_axis())
    for s in report.sets:
        derived = forms()[s.form]
        parameters, inputs = model_additions(s.name)
        zero = {symbol(name): 0 for name in parameters}
        compared = {(e.matrix, e.row, e.column): e.expected for e in s.primary}
        assert len(compared) == sum(len(getattr(derived, key)) for key in "MAB")
        nonzero = 0
        for key in "MAB":
            matrix = getattr(derived, key)
            columns = derived.inputs if key == "B" else derived.states
            for i in range(matrix.rows):
                for j in range(matrix.cols):
                    default_entry = matrix[i, j].xreplace(zero)
                    given = parse_expression(compared[(key, derived.states[i], columns[j])],
                                             symbols)
                    assert sp.simplify(given - default_entry) == 0, (key, i, j)
                    assert default_entry == 0 or columns[j] not in inputs
                    nonzero += default_entry != 0
        assert nonzero >= 16  # the default model's own terms, all of them compared


def test_explicit_body_axis_form_with_its_assumptions_passes():
    report = run({"longitudinal": EXPLICIT_LONGITUDINAL})
    assert report.passes
    assert report.sets[0].explicit
    assert report.sets[0].assumptions[0] == "Xudot = 0"


def test_level_flight_textbook_matrices_pass_only_under_their_assumptions():
    # Nelson's level-flight form, declared with its assumptions: passes, with a note
    # that FC1 is not level flight (θ0 = 2.3°, W0 = V sin α0).
    assumed = run({"longitudinal": {**NELSON_LONGITUDINAL, "assume": NELSON_ASSUMPTIONS},
                   "lateral": {**NELSON_LATERAL, "assume": ["theta0 = 0", "W0 = 0"]}})
    assert assumed.passes
    notes = " ".join(assumed.sets[0].notes)
    assert "assumed theta0 = 0, but the aircraft values have theta0 = 0.04" in notes
    # Not declared, at FC1: the θ0 and W0 entries differ and say why.
    plain = run({"longitudinal": NELSON_LONGITUDINAL})
    assert not plain.passes
    assert entry(plain, "longitudinal", "A", "u", "q").status == DIFFERS
    assert W0 in hint(plain, "longitudinal", "A", "u", "q")
    assert THETA0 in hint(plain, "longitudinal", "A", "w", "theta")
    assert THETA0 in hint(plain, "longitudinal", "A", "u", "theta")
    # Not declared, at a level-flight condition: equal, but only at this condition, and
    # the condition is named; that is not a general derivation, so it does not pass.
    level = run({"longitudinal": NELSON_LONGITUDINAL}, values=level_values())
    assert not level.passes
    statuses = {e.status for e in level.sets[0].entries}
    assert statuses <= {EQUAL, EQUAL_NUMERICALLY, EQUAL_AT_CONDITION}
    q_q = entry(level, "longitudinal", "A", "q", "q")
    assert q_q.status == EQUAL_AT_CONDITION
    assert "Zq = 0" in q_q.hint and "W0 = 0" in q_q.hint
    lateral = run({"lateral": NELSON_LATERAL}, values=level_values())
    beta_r = entry(lateral, "lateral", "A", "beta", "r")
    assert beta_r.status == EQUAL_AT_CONDITION
    assert "U0 and V" in beta_r.hint


def test_lateral_set_in_v_instead_of_beta_passes_after_the_change_of_variable():
    lateral = body_axis()["lateral"]
    lateral["states"] = ["v", "p", "r", "phi"]
    lateral["A"] = [["Yv", "Yp + W0", "Yr - U0", "g*cos(theta0)"],
                    ["Lbeta/V", "Lp", "Lr", 0], ["Nbeta/V", "Np", "Nr", 0],
                    [0, 1, "tan(theta0)", 0]]
    lateral["B"] = [["Yda", "Ydr"], ["Lda", "Ldr"], ["Nda", "Ndr"], [0, 0]]
    assert run({"lateral": lateral}).passes
    lateral["A"][1][0] = "Lbeta"  # the v column not divided by V
    report = run({"lateral": lateral})
    only(report, "lateral", ("A", "p", "v"))
    assert "times V " in hint(report, "lateral", "A", "p", "v")


def test_numbers_typed_from_the_aircraft_pass_numerically():
    values = fc1_values()
    longitudinal = body_axis()["longitudinal"]
    longitudinal["A"][0] = [round(values["Xu"], 6), round(values["Xw"], 6),
                            round(-values["W0"], 4), round(-32.174 * 0.99919, 4)]
    report = run({"longitudinal": longitudinal})
    assert report.passes
    assert entry(report, "longitudinal", "A", "u", "u").status == EQUAL_NUMERICALLY
    assert entry(report, "longitudinal", "A", "u", "theta").status == EQUAL_NUMERICALLY
    longitudinal["A"][0][3] = -32.174  # cos θ0 left out: off by 8e-4 of the entry
    report = run({"longitudinal": longitudinal}, tolerance=1e-4)
    only(report, "longitudinal", ("A", "u", "theta"))
    assert THETA0 in hint(report, "longitudinal", "A", "u", "theta")


# --- the classic mistakes, one at a time ----------------------------------------------


def test_mwdot_missing_from_the_implicit_q_row():
    sets = body_axis()
    sets["longitudinal"]["M"][2][1] = 0
    report = run(sets)
    only(report, "longitudinal", ("M", "q", "w"))
    assert MWDOT in hint(report, "longitudinal", "M", "q", "w")


def test_mwdot_put_in_a_instead_of_m():
    sets = body_axis()
    sets["longitudinal"]["M"][2][1] = 0
    sets["longitudinal"]["A"][2][1] = "Mw + Mwdot"
    report = run(sets)
    only(report, "longitudinal", ("M", "q", "w"), ("A", "q", "w"))
    assert "it belongs in M (row q, column w)" in hint(report, "longitudinal", "A", "q", "w")


def test_mwdot_coupling_missing_from_the_explicit_q_row():
    longitudinal = copy.deepcopy(EXPLICIT_LONGITUDINAL)
    longitudinal["A"][2] = ["Mu", "Mw", "Mq", 0]
    longitudinal["B"][2] = ["Mde", "MdT"]
    report = run({"longitudinal": longitudinal})
    positions = [("A", "q", c) for c in ("u", "w", "q", "theta")] + \
        [("B", "q", c) for c in ("delta_e", "delta_T")]
    only(report, "longitudinal", *positions)
    for position in positions:
        assert MWDOT in hint(report, "longitudinal", *position), position


def test_explicit_q_row_without_zq_and_the_one_minus_zwdot():
    longitudinal = copy.deepcopy(EXPLICIT_LONGITUDINAL)
    longitudinal["A"][2][2] = "Mq + Mwdot*U0"
    report = run({"longitudinal": longitudinal})
    only(report, "longitudinal", ("A", "q", "q"))
    text = hint(report, "longitudinal", "A", "q", "q")
    # Zq and Zẇ are zero at FC1: equal there, not in general, and the terms are named.
    assert entry(report, "longitudinal", "A", "q", "q").status == EQUAL_AT_CONDITION
    assert "Zq = 0" in text and "Zwdot = 0" in text


@pytest.mark.parametrize(("row", "column", "given", "words"), [
    (0, 3, "-g", THETA0),
    (1, 3, 0, THETA0),
    (0, 2, "Xq", W0),
])
def test_gravity_and_w0_terms_missing_at_theta0(row, column, given, words):
    sets = body_axis()
    sets["longitudinal"]["A"][row][column] = given
    report = run(sets)
    names = ("u", "w", "q", "theta")
    only(report, "longitudinal", ("A", names[row], names[column]))
    assert words in hint(report, "longitudinal", "A", names[row], names[column])


def test_lateral_tan_theta0_and_w0_terms_missing():
    sets = body_axis()
    sets["lateral"]["A"][3][2] = 0
    sets["lateral"]["A"][0][1] = "Yp/V"
    report = run(sets)
    only(report, "lateral", ("A", "phi", "r"), ("A", "beta", "p"))
    assert THETA0 in hint(report, "lateral", "A", "phi", "r")
    assert W0 in hint(report, "lateral", "A", "beta", "p")


def test_right_hand_side_of_one_equation_negated():
    sets = body_axis()
    sets["longitudinal"]["A"][1] = ["-Zu", "-Zw", "-(U0 + Zq)", "g*sin(theta0)"]
    sets["longitudinal"]["B"][1] = ["-Zde", "-ZdT"]
    report = run(sets)
    positions = [("A", "w", c) for c in ("u", "w", "q", "theta")] + \
        [("B", "w", c) for c in ("delta_e", "delta_T")]
    only(report, "longitudinal", *positions)
    for position in positions:
        assert "right-hand side of the w equation has the opposite sign" in \
            hint(report, "longitudinal", *position)


def test_state_sign_convention_flipped():
    # w measured up instead of down: its row and column change sign, the diagonal not.
    sets = body_axis()
    lon = sets["longitudinal"]
    lon["M"][0][1], lon["M"][1][0], lon["M"][2][1] = "Xwdot", "Zudot", "Mwdot"
    lon["A"][0][1], lon["A"][2][1] = "-Xw", "-Mw"
    lon["A"][1] = ["-Zu", "Zw", "-(U0 + Zq)", "g*sin(theta0)"]
    lon["B"][1] = ["-Zde", "-ZdT"]
    report = run(sets)
    for position in (("M", "q", "w"), ("A", "u", "w"), ("A", "w", "u"), ("A", "q", "w"),
                     ("B", "w", "delta_e")):
        assert "sign convention of w" in hint(report, "longitudinal", *position), position


def test_input_sign_convention_flipped():
    sets = body_axis()
    sets["lateral"]["B"] = [["-Yda/V", "Ydr/V"], ["-Lda", "Ldr"], ["-Nda", "Ndr"], [0, 0]]
    report = run(sets)
    # Y*δa = 0 at FC1: that entry is equal at this condition; the others differ.
    assert not_passing(report, "lateral") == {("B", "beta", "delta_a"), ("B", "p", "delta_a"),
                                              ("B", "r", "delta_a")}
    assert "sign convention of delta_a" in hint(report, "lateral", "B", "p", "delta_a")


def test_dimensionless_factors_in_symbols_are_named():
    sets = body_axis()
    sets["longitudinal"]["A"][2][2] = "Mq*cbar/(2*V)"
    sets["longitudinal"]["B"][0][0] = "Xde*rho*V^2*S/(2*m)"
    report = run(sets)
    only(report, "longitudinal", ("A", "q", "q"), ("B", "u", "delta_e"))
    assert "times c̄/(2V)" in hint(report, "longitudinal", "A", "q", "q")
    text = hint(report, "longitudinal", "B", "u", "delta_e")
    assert "q̄S/m" in text and MIXED in text


def test_dimensionless_factors_in_numbers_are_named():
    values = fc1_values()
    V = (values["U0"] ** 2 + values["W0"] ** 2) ** 0.5
    sets = body_axis()
    sets["longitudinal"]["A"][0][0] = values["Xu"] * values["rho"] * V * values["S"] / (
        2 * values["m"])
    q_bar = 0.5 * values["rho"] * V**2
    sets["longitudinal"]["B"][2][0] = values["Mde"] * q_bar * values["S"] * values["cbar"] / \
        values["Iy"]
    report = run(sets)
    only(report, "longitudinal", ("A", "u", "u"), ("B", "q", "delta_e"))
    assert "times ρVS/(2m)" in hint(report, "longitudinal", "A", "u", "u")
    assert "q̄Sc̄/Iy" in hint(report, "longitudinal", "B", "q", "delta_e")


def test_unprimed_name_where_the_primed_derivative_belongs():
    sets = body_axis()
    sets["lateral"]["A"][1][0] = "Lbeta_unprimed"
    report = run(sets)
    only(report, "lateral", ("A", "p", "beta"))
    assert "primed and unprimed derivatives mixed" in hint(report, "lateral", "A", "p", "beta")


def test_primed_names_in_the_unprimed_set_with_ixz_in_m():
    lateral = body_axis()["lateral"]
    lateral["derivatives"] = "unprimed"
    lateral["M"] = [[1, 0, 0, 0], [0, 1, "-Ixz/Ix", 0], [0, "-Ixz/Iz", 1, 0], [0, 0, 0, 1]]
    report = run({"lateral": lateral})
    assert report.sets[0].form == "lateral_unprimed"
    positions = [("A", r, c) for r in ("p", "r") for c in ("beta", "p", "r")] + \
        [("B", r, c) for r in ("p", "r") for c in ("delta_a", "delta_r")]
    only(report, "lateral", *positions)
    for position in positions:
        assert "primed and unprimed derivatives mixed" in hint(report, "lateral", *position)


def test_ixz_coupling_in_m_with_primed_derivatives():
    sets = body_axis()
    sets["lateral"]["M"] = [[1, 0, 0, 0], [0, 1, "-Ixz/Ix", 0], [0, "-Ixz/Iz", 1, 0],
                            [0, 0, 0, 1]]
    report = run(sets)
    only(report, "lateral", ("M", "p", "r"), ("M", "r", "p"))
    assert "primed derivatives already fold it in" in hint(report, "lateral", "M", "p", "r")


def test_ixz_coupling_missing_with_unprimed_derivatives():
    lateral = body_axis()["lateral"]
    lateral["derivatives"] = "unprimed"
    for r in (1, 2):
        lateral["A"][r] = [f"{e}_unprimed" if e else e for e in lateral["A"][r]]
        lateral["B"][r] = [f"{e}_unprimed" for e in lateral["B"][r]]
    report = run({"lateral": lateral})
    only(report, "lateral", ("M", "p", "r"), ("M", "r", "p"))
    assert "Ixz inertia coupling is missing" in hint(report, "lateral", "M", "r", "p")


@pytest.mark.parametrize(("row", "column", "matrix", "given"), [
    (0, 0, "A", "Ybeta"),  # Yβ = V·Yv where Yv belongs
    (0, 1, "B", "Ydr"),  # Yδr where Y*δr = Yδr/V belongs
    (0, 2, "A", "(Yr - U0)/V^2"),
])
def test_unit_slips_by_v(row, column, matrix, given):
    sets = body_axis()
    sets["lateral"][matrix][row][column] = given
    report = run(sets)
    states, inputs = ("beta", "p", "r", "phi"), ("delta_a", "delta_r")
    position = (matrix, states[row], (inputs if matrix == "B" else states)[column])
    only(report, "lateral", position)
    assert "unit slip by a power of V" in hint(report, "lateral", *position)


def test_lateral_set_with_the_longitudinal_mass_matrix():
    lon_M = forms()["longitudinal"].M
    sets = body_axis()
    sets["lateral"]["M"] = [[sp.sstr(lon_M[i, j]) for j in range(4)] for i in range(4)]
    report = run({"lateral": sets["lateral"]})
    assert ("M", "r", "p") in not_passing(report, "lateral")
    assert "derived longitudinal M" in hint(report, "lateral", "M", "r", "p")
    assert any("wrong mass matrix" in note for note in report.sets[0].notes)
    # The same mistake after solving: explicit A = M_lon⁻¹·A_lat.
    lateral = forms()["lateral"]
    solved_A, solved_B = lon_M.LUsolve(lateral.A), lon_M.LUsolve(lateral.B)
    explicit = {"form": "explicit",
                "A": [[sp.sstr(solved_A[i, j]) for j in range(4)] for i in range(4)],
                "B": [[sp.sstr(solved_B[i, j]) for j in range(2)] for i in range(4)]}
    report = run({"lateral": explicit})
    assert "wrong mass matrix" in hint(report, "lateral", "A", "r", "p")


def test_states_in_another_order_than_declared():
    sets = body_axis()
    lon = sets["longitudinal"]
    order = [0, 1, 3, 2]  # written as u, w, theta, q; declared u, w, q, theta
    for key in "MA":
        lon[key] = [[lon[key][order[i]][order[j]] for j in range(4)] for i in range(4)]
    lon["B"] = [lon["B"][order[i]] for i in range(4)]
    report = run(sets)
    wrong = not_passing(report, "longitudinal")
    assert ("A", "q", "theta") in wrong and ("A", "theta", "q") in wrong
    for position in wrong:
        if entry(report, "longitudinal", *position).status == DIFFERS:
            assert "q and theta appear in the other order" in \
                hint(report, "longitudinal", *position), position
    # ...and the inputs:
    sets = body_axis()
    sets["longitudinal"]["B"] = [[r[1], r[0]] for r in sets["longitudinal"]["B"]]
    report = run(sets)
    assert "inputs delta_e and delta_T appear in the other order" in \
        hint(report, "longitudinal", "B", "u", "delta_e")


def test_a_scaled_equation_is_named_and_equivalent():
    sets = body_axis()
    sets["longitudinal"]["M"][1] = ["-2*Zudot", "2 - 2*Zwdot", 0, 0]
    sets["longitudinal"]["A"][1] = ["2*Zu", "2*Zw", "2*(U0 + Zq)", "-2*g*sin(theta0)"]
    sets["longitudinal"]["B"][1] = ["2*Zde", "2*ZdT"]
    report = run(sets)
    s = report.sets[0]
    assert s.equivalent and s.passes
    assert any(e.status == DIFFERS for e in s.primary)
    assert all(e.status in PASSING for e in s.entries if e.matrix.startswith("M^-1"))
    assert "w equation is the derived one times the constant 2" in \
        hint(report, "longitudinal", "A", "w", "w")


# --- any single change is reported where it is made, and only there -------------------

SYMBOL_POOL = ("Xu", "Zw", "Mq", "Mwdot", "U0", "W0", "g", "Yv", "Lp", "Nr", "theta0", "V")
CHANGE = st.one_of(
    st.integers(-5, 5).map(str),
    st.floats(-50, 50, allow_nan=False).filter(lambda x: x == 0 or abs(x) > 1e-6).map(
        lambda x: f"{x:.4g}"),
    st.tuples(st.sampled_from(SYMBOL_POOL), st.integers(-3, 3).filter(bool),
              st.sampled_from(SYMBOL_POOL)).map(lambda t: f"{t[1]}*{t[0]} + {t[2]}"),
    st.tuples(st.sampled_from(SYMBOL_POOL), st.sampled_from(SYMBOL_POOL)).map(
        lambda t: f"{t[0]}*{t[1]}"),
    st.sampled_from(["sin(theta0)", "cos(theta0)*g", "-Mwdot", "Xq - W0", "(Yr - U0)/V"]),
)
SYMBOLS = hand_symbols({n for f in forms().values() for n in f.parameters})
POSITION = st.tuples(st.sampled_from(["longitudinal", "lateral"]), st.sampled_from("MAB"),
                     st.integers(0, 3), st.integers(0, 3))


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(POSITION, CHANGE)
def test_a_single_changed_entry_is_reported_there_and_nowhere_else(position, change):
    group, matrix, row, column = position
    if matrix == "B":
        column %= 2
    sets = body_axis()
    original = sets[group][matrix][row][column]
    sets[group][matrix][row][column] = change
    form = forms()["longitudinal" if group == "longitudinal" else "lateral"]
    report = run(sets)
    target = next(e for e in report.sets if e.name == group)
    states = form.states
    columns = form.inputs if matrix == "B" else states
    changed = entry(report, group, matrix, states[row], columns[column])
    others = [e for s in report.sets for e in s.primary if e is not changed]
    assert all(e.status == EQUAL for e in others), [e.key for e in others
                                                     if e.status != EQUAL]
    assume(str(original) != change)
    # Reported (any status but equal) exactly when the change is another function, as
    # sympy's own simplify decides it independently.
    derived = getattr(form, matrix)[row, column]
    same = sp.simplify(parse_expression(change, SYMBOLS) - derived) == 0
    assert changed in target.primary
    assert (changed.status == EQUAL) == same, (changed.status, change)


# --- the report -----------------------------------------------------------------------


def test_report_is_strict_json_and_a_readable_table():
    sets = body_axis()
    sets["longitudinal"]["A"][0][3] = "-g"
    report = run(sets)
    data = json.loads(json.dumps(report.to_dict(), allow_nan=False))
    assert data["passes"] is False
    longitudinal = data["sets"][0]
    assert longitudinal["counts"][DIFFERS] == 1
    row = next(e for e in longitudinal["entries"] if e["status"] == DIFFERS)
    assert row["key"] == "longitudinal.A[1][4] (row u, column theta)"
    assert row["expected"] == "-g*cos(theta0)" and row["given"] == "-g"
    assert row["expected_value"] == pytest.approx(-32.174 * 0.999194, rel=1e-5)
    text = report.format()
    assert "does not pass" in text and THETA0 in text
    assert "longitudinal.A[1][4] (row u, column theta)" in text


def test_without_aircraft_values_only_the_symbolic_comparison_is_made(tmp_path):
    report = verify(example_for_current_model(EXAMPLE, tmp_path), None)
    assert report.passes
    row = report.to_dict()["sets"][0]["entries"][0]
    assert row["expected_value"] is None and row["status"] == EQUAL
    incomplete = {k: v for k, v in fc1_values().items() if k != "Xudot"}
    with pytest.raises(VerifyError, match=r"longitudinal\.M\[1\]\[1\] .*no aircraft value "
                       "for Xudot"):
        run(body_axis(), values=incomplete)


def test_values_are_completed_with_the_unprimed_derivatives_from_the_coupling():
    values = complete_values(fc1_values(), forms())
    Ix, Iz, Ixz = values["Ix"], values["Iz"], values["Ixz"]
    # L = L' − (Ixz/Ix)·N', the inverse of CR-2144's priming (reference file).
    assert values["Lbeta_unprimed"] == pytest.approx(values["Lbeta"] - Ixz / Ix * values["Nbeta"])
    assert values["Nr_unprimed"] == pytest.approx(values["Nr"] - Ixz / Iz * values["Lr"])


def test_command_line_exit_status_and_strict_json(tmp_path, capsys):
    from smallpert.analysis.cli import main

    assert main(["verify", str(example_for_current_model(EXAMPLE, tmp_path / "copy")),
                 "f104a"]) == 0
    assert "passes" in capsys.readouterr().out
    seed = ROOT / "examples" / "seed_matlab" / "seed.toml"
    assert main(["verify", str(seed), "f104a", "--json"]) == 1

    def reject(constant):
        raise AssertionError(f"non-standard JSON constant {constant}")

    data = json.loads(capsys.readouterr().out, parse_constant=reject)
    assert data["passes"] is False
    broken = tmp_path / "broken.toml"
    broken.write_text("[lateral]\nA = 1\n", encoding="utf-8")
    assert main(["verify", str(broken)]) == 2
    error = capsys.readouterr().err
    assert error.count("\n") == 1 and "lateral.M: missing" in error
    assert error.startswith("smallpert verify: error: ")


def test_an_expected_form_without_a_matrix_is_refused_when_made():
    # The matrices are parsed from text when first used: one given neither as a matrix nor
    # as text must be refused at once, not as a KeyError at its first use.
    import sympy as sp

    from smallpert.derivation.verify.expected import ExpectedForm

    with pytest.raises(ValueError, match="no B given"):
        ExpectedForm("f", ("x",), ("u",), ("a",), texts={"M": (("1",),), "A": (("-a",),)})
    form = ExpectedForm("f", ("x",), ("u",), ("a",), M=sp.Matrix([[1]]),
                        texts={"A": (("-a",),), "B": (("2*a",),)})
    assert form.A == sp.Matrix([[-sp.Symbol("a", real=True)]])
