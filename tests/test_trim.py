"""Trim of the nonlinear F-104A model against CR-2144 FC1 and independent force balances."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from reference_data import fc1_condition, reference

from smallpert.analysis.aircraft import load_aircraft
from smallpert.analysis.errors import SmallpertError
from smallpert.analysis.nonlinear.model import INPUTS, nonlinear_model
from smallpert.analysis.nonlinear.trim import TrimLimits, trim, trim_condition

# CR-2144 F-104A FC1 (tests/data/cr2144_f104a.toml, [condition] trust A, [dimensionless] B,
# [dimensional] A).
CONDITION = fc1_condition()
DIMENSIONLESS = reference("f104a")["dimensionless"]
DIMENSIONAL = reference("f104a")["dimensional"]


@pytest.fixture(scope="module")
def f104a():
    return load_aircraft("f104a")


@pytest.fixture(scope="module")
def fc1(f104a):
    return f104a.condition("FC1")


@pytest.fixture(scope="module")
def level(f104a, fc1):
    return trim_condition(fc1, altitude=0.0)


def _dynamic_pressure_area(result):
    return 0.5 * result.model.aero.density * result.airspeed**2 * result.model.aero.S


def test_fc1_trim_matches_cr2144(level):
    # CR-2144 FC1 (trust A): alpha0 = theta0 = 2.3 deg, CL = 0.735 at 286.9 ft/s, sea level,
    # 14,126 lb. Tolerances: 0.1 deg (CR-2144 prints alpha0 to 0.1 deg) and 1 % (the printed
    # CL is W/(q S) to 0.2 %; the thrust's lift component moves it by 0.1 %).
    assert math.degrees(level.alpha) == pytest.approx(CONDITION["alpha0_deg"], abs=0.1)
    assert level.theta == pytest.approx(level.alpha, abs=1e-12)  # level flight: gamma = 0
    assert level.CL == pytest.approx(CONDITION["CL"], rel=0.01)
    assert level.residual_norm < 1e-12


def test_fc1_trim_balances_forces_in_wind_axes(level):
    # Independent route: in level flight the lift, drag, thrust and weight balance along
    # and normal to the velocity: T cos(eps + alpha) = D, L + T sin(eps + alpha) = W.
    # Only rounding separates the two routes (1e-10).
    eps = level.model.aero.thrust_inclination
    qS = _dynamic_pressure_area(level)
    weight = level.model.weight
    assert level.thrust * math.cos(eps + level.alpha) == pytest.approx(qS * level.CD, rel=1e-10)
    assert qS * level.CL + level.thrust * math.sin(eps + level.alpha) == pytest.approx(
        weight, rel=1e-10)
    # CD on the parabolic polar through CR-2144's point: K = CDa/(2 CL CLa) = 0.0890 and
    # CD0 = CD - K CL^2, evaluated at the angle-of-attack lift CL + CLa (alpha - alpha0);
    # computed here from the published coefficients (rounding only: 1e-12).
    c = DIMENSIONLESS
    k = c["CDa"] / (2.0 * c["CL"] * c["CLa"])
    lift = c["CL"] + c["CLa"] * (level.alpha - CONDITION["alpha0"])
    assert level.CD == pytest.approx(c["CD"] - k * c["CL"] ** 2 + k * lift**2, rel=1e-12)


def test_fc1_thrust_line_comes_from_cr2144_thrust_derivatives(level):
    # CR-2144 FC1: X_dT = 0.00228 = cos(eps)/m, Z_dT = 0.994e-4 = -sin(eps)/m (ft/s^2/lbf):
    # eps = atan2(-0.994e-4, 0.00228) = -2.496 deg, computed here independently.
    assert level.model.aero.thrust_inclination == pytest.approx(
        math.atan2(-DIMENSIONAL["ZdT"], DIMENSIONAL["XdT"]), rel=1e-12)


def test_trim_is_a_steady_state_of_the_explicit_dynamics(level):
    # The explicit model (the residual solved for xdot) at the trim: zero accelerations,
    # climb rate zero, forward speed V cos(gamma). Tolerance: rounding of 1e4-lbf forces.
    xdot = level.model.update(0.0, level.x, level.u)
    assert np.max(np.abs(xdot[:9])) < 1e-12
    assert xdot[9] == pytest.approx(level.airspeed, rel=1e-12)
    assert abs(xdot[11]) < 1e-10


def test_update_is_the_casadi_call_bit_for_bit_and_a_new_array_each_time(level):
    # update evaluates state_derivative through buffers (the integrators' route); the
    # other route is casadi.Function.__call__ on the same function. Same compiled code,
    # so the same bits, at the trim and away from it; each result is its own array (the
    # integrators keep earlier ones).
    rng = np.random.default_rng(7)
    first = level.model.update(0.0, level.x, level.u)
    for _ in range(5):
        x = level.x * (1.0 + 0.05 * rng.standard_normal(level.x.size))
        u = level.u + 0.02 * rng.standard_normal(level.u.size)
        called = np.asarray(level.model.state_derivative(x, u), dtype=float).ravel()
        assert level.model.update(0.0, x, u).tobytes() == called.tobytes()
    assert first.tobytes() == level.model.update(0.0, level.x, level.u).tobytes()
    assert first is not level.model.update(0.0, level.x, level.u)


def test_stability_axes_are_the_trimmed_flights(level):
    # The lateral derivatives are stability-axis ones: after trimming, the model's
    # stability axes sit at the trimmed alpha (Etkin & Reid 1996, Sec. 4.6).
    assert level.model.aero.stability_alpha == pytest.approx(level.alpha, abs=1e-13)


def test_climb_needs_weight_times_sin_gamma_more_thrust(f104a, fc1):
    # Along the velocity: T cos(eps + alpha) - D = W sin(gamma) (steady climb).
    gamma = math.radians(3.0)
    climb = trim_condition(fc1, gamma=gamma)
    eps = climb.model.aero.thrust_inclination
    qS = _dynamic_pressure_area(climb)
    assert climb.theta == pytest.approx(climb.alpha + gamma, abs=1e-12)
    assert climb.thrust * math.cos(eps + climb.alpha) - qS * climb.CD == pytest.approx(
        climb.model.weight * math.sin(gamma), rel=1e-9)


def test_steady_sideslip_controls_solve_the_moment_balance(f104a, fc1):
    # Straight sideslip: p = q = r = 0, so Cl = Clb b + Clda da + Cldr dr = 0 and the same
    # for Cn; the 2x2 solve below is an independent route to the aileron and rudder.
    beta = math.radians(3.0)
    result = trim_condition(fc1, beta=beta)
    c = fc1.dimensionless
    controls = np.linalg.solve([[c["Clda"], c["Cldr"]], [c["Cnda"], c["Cndr"]]],
                               [-c["Clb"] * beta, -c["Cnb"] * beta])
    assert result.aileron == pytest.approx(controls[0], rel=1e-9)
    assert result.rudder == pytest.approx(controls[1], rel=1e-9)
    assert result.phi != 0.0  # the side force is held by banking
    assert result.residual_norm < 1e-12


def test_coordinated_turn(f104a, fc1):
    # A 3 deg/s level turn: bank close to atan(Omega V / g) (exact for a point mass; the
    # thrust and side-force components move it by well under 1 %), zero sideslip, and a
    # steady state of the explicit dynamics with heading rate Omega.
    omega = math.radians(3.0)
    turn = trim_condition(fc1, turn_rate=omega)
    assert turn.phi == pytest.approx(math.atan(omega * turn.airspeed / fc1.g), rel=0.01)
    xdot = turn.model.update(0.0, turn.x, turn.u)
    assert np.max(np.abs(xdot[:8])) < 1e-10
    assert xdot[8] == pytest.approx(omega, rel=1e-10)
    assert turn.x[1] == 0.0  # v = V sin(beta), beta = 0


def test_speed_below_stall_is_a_clear_error(f104a, fc1):
    # 100 ft/s at sea level needs CL = W/(q S) = 6.06: beyond any linear lift curve; the
    # best attempt sits on the alpha limit and the message says so, with the residuals.
    with pytest.raises(SmallpertError) as error:
        trim_condition(fc1, airspeed=100.0, altitude=0.0)
    message = str(error.value)
    assert "no steady flight at 100 ft/s" in message
    assert "residuals: " in message and "Z force" in message
    assert "alpha 20 deg" in message
    assert "\n" not in message


def test_thrust_limit_is_a_clear_error(f104a, fc1):
    # FC1 needs about 5,050 lbf; with 3,000 lbf available the trim cannot exist.
    with pytest.raises(SmallpertError, match=r"at a limit: thrust 3000 lbf"):
        trim_condition(fc1, limits=TrimLimits(thrust=(0.0, 3000.0)))


def test_elevator_limit_is_a_clear_error(f104a, fc1):
    # Slow flight needs nose-up (negative) elevator; forbidding it makes the trim infeasible.
    with pytest.raises(SmallpertError, match=r"delta_e"):
        trim_condition(fc1, airspeed=220.0,
                       limits=TrimLimits(elevator=(math.radians(-0.5), math.radians(30.0))))


def test_nonpositive_airspeed_is_a_clear_error(f104a, fc1):
    with pytest.raises(SmallpertError, match="airspeed"):
        trim(nonlinear_model(fc1), airspeed=-5.0)


def test_lateral_only_condition_is_a_clear_error(f104a):
    with pytest.raises(SmallpertError, match="M0.8"):
        nonlinear_model(f104a.condition("M0.8"))


def test_trim_command_json(capsys):
    import json

    from smallpert.analysis.cli import main

    assert main(["trim", "f104a", "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    # The same numbers as the API (CR-2144 FC1, tolerances as above).
    assert document["alpha_deg"] == pytest.approx(CONDITION["alpha0_deg"], abs=0.1)
    assert document["theta_deg"] == pytest.approx(document["alpha_deg"], abs=1e-9)
    assert document["thrust"]["unit"] == "lbf"
    # Thrust balances CR-2144's drag q̄·S·C_D (ρ 0.0023769, V 286.9 ft/s, S 196.1 ft²,
    # C_D 0.263): the trimmed α is 0.04° above 2.3° (C_D + 0.45·Δα) and the thrust line lies
    # within 0.2° of the flight path, together well inside 0.5 %.
    c = CONDITION
    drag = 0.5 * c["density"] * c["airspeed"] ** 2 * c["S"] * DIMENSIONLESS["CD"]
    assert document["thrust"]["value"] == pytest.approx(drag, rel=0.005)
    assert document["residual_norm"] < 1e-12
    assert "elevator_deg" in document


def test_trim_command_infeasible_exits_2_with_one_line(capsys):
    from smallpert.analysis.cli import main

    assert main(["trim", "f104a", "--airspeed", "100", "--altitude", "0"]) == 2
    error = capsys.readouterr().err
    assert error.startswith("smallpert trim: error: ") and error.count("\n") == 1
    assert "residuals" in error


@pytest.mark.parametrize("options", [
    {},
    {"turn_rate": math.radians(3.0)},
    {"beta": math.radians(3.0)},
    {"airspeed": 400.0, "altitude": 10000.0, "gamma": math.radians(2.0)},
])
def test_trim_is_a_root_of_the_model_it_returns(f104a, fc1, options):
    # The returned model has its stability axes at the trimmed alpha, exactly, and the
    # returned state, rate and input are a steady flight of that very model (its own
    # residual, not the solver's, vanishes to rounding of 1e4-lbf forces: 1e-8 lbf, ft·lbf).
    result = trim_condition(fc1, **options)
    assert result.model.aero.stability_alpha == result.alpha
    residual = np.asarray(result.model.residual(result.xdot, result.x, result.u)).ravel()
    assert np.max(np.abs(residual)) < 1e-8
    assert result.residual_norm < 1e-12


def test_drag_follows_the_polar_far_from_the_reference(f104a, fc1):
    # At 400 ft/s at sea level the angle-of-attack lift is half CR-2144's 0.735: the
    # parabolic polar through CR-2144's point (K = CDa/(2 CL CLa), computed here from the
    # published coefficients) gives the drag, 5.4 % above the straight line in alpha that
    # the data alone would extrapolate to (4 to 8 % accepted: the band only asks that the
    # polar, not the line, is what the model flies).
    c = DIMENSIONLESS
    result = trim_condition(fc1, airspeed=400.0)
    k = c["CDa"] / (2.0 * c["CL"] * c["CLa"])
    lift = c["CL"] + c["CLa"] * (result.alpha - CONDITION["alpha0"])
    polar = c["CD"] - k * c["CL"] ** 2 + k * lift**2
    linear = c["CD"] + c["CDa"] * (result.alpha - CONDITION["alpha0"])
    assert result.CD == pytest.approx(polar, rel=1e-12)
    assert 0.04 < result.CD / linear - 1.0 < 0.08
    # far on the other side of the minimum the drag still never falls below CD0
    fast = trim_condition(fc1, airspeed=700.0, altitude=0.0)
    assert math.degrees(fast.alpha) < -5.0
    assert fast.CD >= c["CD"] - k * c["CL"] ** 2


def test_polar_keeps_the_data_first_derivative_at_the_reference(f104a, fc1):
    # CD(alpha0) = CD and dCD/dalpha(alpha0) = CDa: the conversion to dimensional
    # derivatives (smallpert.analysis.aircraft.conversions) uses only these two, so it stays the
    # model's exact linearisation. The polar is quadratic in alpha, so a central difference
    # is exact up to rounding (1e-16 / 1e-6 step: 1e-9 allowed).
    model = nonlinear_model(fc1)
    V, step = fc1.airspeed, 1e-6

    def drag(alpha):
        x = np.zeros(12)
        x[0], x[2] = V * math.cos(alpha), V * math.sin(alpha)
        return float(model.outputs(x, np.zeros(12), np.zeros(len(INPUTS)))[4])

    alpha0 = fc1.alpha0
    assert drag(alpha0) == pytest.approx(DIMENSIONLESS["CD"], rel=1e-14)
    slope = (drag(alpha0 + step) - drag(alpha0 - step)) / (2 * step)
    assert slope == pytest.approx(DIMENSIONLESS["CDa"], abs=1e-9)


def test_far_trim_is_flagged_as_an_extrapolation(f104a, fc1):
    # 400 ft/s at 10,000 ft with FC1's derivatives: alpha 3.75 deg below alpha0 (limit 2)
    # and Mach 0.371 against 0.257 (speed of sound 1077.4 ft/s there; limit 0.05).
    far = trim_condition(fc1, airspeed=400.0, altitude=10000.0)
    assert far.extrapolation["extrapolated"]
    assert far.extrapolation["mach"] == pytest.approx(400.0 / 1077.39, rel=1e-4)
    assert "alpha" in far.extrapolation["warning"] and "Mach" in far.extrapolation["warning"]
    near = trim_condition(fc1)
    assert not near.extrapolation["extrapolated"] and near.extrapolation["warning"] is None
    assert abs(near.extrapolation["alpha_change_deg"]) < 0.1


def test_trim_command_states_warning_and_thrust_line(capsys):
    from smallpert.analysis.cli import main

    assert main(["trim", "f104a", "--altitude", "10000", "--airspeed", "400"]) == 0
    captured = capsys.readouterr()
    assert captured.err.startswith("smallpert trim: warning: ")
    assert "extrapolates the derivatives" in captured.err and captured.err.count("\n") == 1
    assert "thrust line: ε = −2.5°" in captured.out
    assert "rests on the sign of Zδ_T" in captured.out
    assert "parabolic polar" in captured.out


def _strict(text):
    def reject(constant):
        raise AssertionError(f"non-standard JSON constant {constant}")

    return json.loads(text, parse_constant=reject)


def test_trim_json_is_strict_and_carries_assumptions(capsys):
    from smallpert.analysis.cli import main

    assert main(["trim", "f104a", "--turn-rate", "3", "--json"]) == 0
    document = _strict(capsys.readouterr().out)
    assert set(document["assumptions"]) == {"thrust_line", "drag"}
    assert document["extrapolation"]["extrapolated"] is False


@pytest.mark.parametrize("argv, fragment", [
    (["trim", "f104a", "--gamma", "nan"], "--gamma nan: expected a finite number in (-90, 90) deg"),
    (["trim", "f104a", "--beta", "nan"], "--beta nan: expected a finite number in (-90, 90) deg"),
    (["trim", "f104a", "--turn-rate", "inf"], "--turn-rate inf: expected a finite number in "
                                              "(-90, 90) deg/s"),
    (["trim", "f104a", "--gamma=-1e300"], "--gamma -1e300: expected"),
    (["trim", "f104a", "--gamma", "90"], "--gamma 90: expected"),
    (["trim", "f104a", "--thrust-max", "-1"], "--thrust-max -1: expected a finite number in "
                                              "(0, 1e+07) lbf"),
    (["trim", "f104a", "--airspeed", "0"], "--airspeed 0: expected a finite number in "
                                           "(1, 5000) ft/s"),
    (["trim", "f104a", "--airspeed", "1e-300"], "--airspeed 1e-300: expected"),
    (["trim", "f104a", "--airspeed", "abc"], "--airspeed abc: expected"),
    (["trim", "f104a", "--altitude", "nan"], "--altitude nan: expected"),
    (["trim", "f104a", "--altitude", "300000"], "--altitude 300000: atmosphere: altitude "
                                                "300000 ft: expected between"),
    (["linearize", "f104a", "--eps", "0"], "--eps 0: expected a finite number in [1e-10, 1]"),
    (["linearize", "f104a", "--eps", "nan"], "--eps nan: expected"),
    (["linearize", "f104a", "--compare", "--eps", "10"], "--eps 10: expected"),
    (["linearize", "f104a", "--gamma", "inf"], "--gamma inf: expected"),
])
def test_hostile_numbers_are_one_line_naming_flag_value_and_range(argv, fragment, capsys):
    from smallpert.analysis.cli import main

    assert main(argv) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err == f"smallpert {argv[0]}: error: " + captured.err.split(": error: ")[1]
    assert fragment in captured.err and captured.err.count("\n") == 1
    assert "Traceback" not in captured.err and "nan deg" not in captured.err


@pytest.mark.parametrize("name, value", [("gamma", math.nan), ("beta", math.inf),
                                         ("turn_rate", -1e300), ("airspeed", math.nan)])
def test_trim_rejects_non_finite_and_out_of_range_numbers(f104a, fc1, name, value):
    with pytest.raises(SmallpertError, match=name.replace("_", " ")):
        trim(nonlinear_model(fc1), **{name: value})


def test_batched_trim_equals_one_by_one_and_flags_the_impossible(f104a, fc1):
    # One compiled Newton call over many airspeeds against trim() at each: the same
    # mathematics and the same solver, so they agree to rounding (1e-10 rad, 1e-6 lbf).
    # 100 ft/s cannot be trimmed (test_speed_below_stall_is_a_clear_error): flagged, with
    # the message trim() gives, and the other points are unaffected.
    from smallpert.analysis.nonlinear.trim import trim_many

    model = nonlinear_model(fc1)
    airspeeds = np.array([100.0, 250.0, 286.9, 350.0, 500.0])
    batch = trim_many(model, airspeeds, altitude=0.0, gamma=math.radians(1.0))
    assert batch.converged.tolist() == [False, True, True, True, True]
    assert "no steady flight at 100 ft/s" in batch.messages[0]
    for i in range(1, airspeeds.size):
        one = trim(model, airspeed=airspeeds[i], altitude=0.0, gamma=math.radians(1.0))
        assert batch.unknowns["alpha"][i] == pytest.approx(one.alpha, abs=1e-10)
        assert batch.unknowns["thrust"][i] == pytest.approx(one.thrust, abs=1e-6)
        assert batch.residual_norm[i] < 1e-12
    turning = trim_many(model, [300.0, 320.0], turn_rate=math.radians(2.0))
    one = trim(model, airspeed=320.0, turn_rate=math.radians(2.0))
    assert turning.unknowns["phi"][1] == pytest.approx(one.phi, abs=1e-10)
