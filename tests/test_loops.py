"""Loop building blocks and the steady-state behaviour of every designed FC1 loop."""

from __future__ import annotations

import functools
import warnings

import control as ct
import numpy as np
import pytest
from control_fixtures import fc1_loops, fc1_models, lateral_plant, longitudinal_plant

from smallpert.analysis.closed_loop.channels import ACTUATOR_LAGS, CHANNELS
from smallpert.analysis.closed_loop.evaluation import LOOP_NAMES
from smallpert.analysis.closed_loop.loops import (
    Feedback,
    Gains,
    Interconnection,
    build_loop,
    connect,
    loop_blocks,
    pid_controller,
    select_states,
    washout_controller,
)
from smallpert.analysis.closed_loop.lqr import LQR_SETS, design_lqr, lqr_blocks
from smallpert.analysis.closed_loop.metrics import dc_gain
from smallpert.analysis.closed_loop.system import to_control


def test_hand_typed_plants_match_the_project_models():
    # Two routes to the same FC1 matrices: CR-2144's body-axis equations typed in
    # tests/control_fixtures.py and smallpert.analysis.linear.statespace over generated/. Same
    # numbers, so only rounding may differ (1e-12).
    models = fc1_models()
    lon = longitudinal_plant()
    lat = select_states(models["lateral"], ["beta", "p", "r", "phi", "psi"])
    np.testing.assert_allclose(models["longitudinal"].A, lon.A, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(lat.A, lateral_plant().A, rtol=1e-12, atol=1e-15)
    # The hand-typed plants have CR-2144's inputs; a control the model has beyond them (a
    # model change) has no FC1 derivatives, so its column is zero.
    for project, hand in ((models["longitudinal"], lon), (lat, lateral_plant())):
        labels = list(project.input_labels)
        given = [labels.index(u) for u in hand.input_labels]
        np.testing.assert_allclose(project.B[:, given], hand.B, rtol=1e-12, atol=1e-15)
        assert not np.any(np.delete(project.B, given, axis=1))


def _python_control(loop: Interconnection) -> ct.StateSpace:
    # python-control's own blocks: the same matrices and names as the project's
    return ct.interconnect([to_control(b) for b in loop.blocks], inplist=list(loop.inputs),
                           outlist=list(loop.outputs), inputs=list(loop.inputs),
                           outputs=list(loop.outputs), check_unused=False, name=loop.name)


def _assert_same_system(ours: ct.StateSpace, theirs: ct.StateSpace) -> None:
    assert ours.state_labels == theirs.state_labels
    assert ours.input_labels == theirs.input_labels
    assert ours.output_labels == theirs.output_labels
    for m in "ABCD":
        mine, other = getattr(ours, m), getattr(theirs, m)
        # the same linear algebra by two routes: they agree to rounding (largest difference
        # measured 1.8e-16 of the largest entry over all 37 systems; 1e-12 leaves room for
        # another BLAS's order of summation, and a wrong connection is an O(1) error)
        scale = max(1.0, float(np.max(np.abs(other), initial=0.0)))
        np.testing.assert_allclose(mine, other, rtol=0.0, atol=1e-12 * scale, err_msg=m)


def _interconnection_names() -> list[str]:
    """Every channel's closed loop and every break point, and every LQR set's (cheap: names
    only, so that collecting the tests builds nothing)."""
    return [f"{unit.name}/{point}"
            for unit, points in [*((c, [f.name for f in c.feedbacks]) for c in CHANNELS),
                                 *((q, list(q.inputs)) for q in LQR_SETS)]
            for point in (None, *points)]


@functools.cache
def _interconnections() -> dict[str, Interconnection]:
    """The loops named by :func:`_interconnection_names`, built once per process, with gains
    of both signs and all three PID terms (so no block is left out of the comparison)."""
    models = fc1_models()
    cases = {}
    for channel in CHANNELS:
        plant = select_states(models[channel.model], channel.states)
        gains = {f.name: Gains(kp=0.8 * (k + 1), ki=-0.3, kd=0.2, tf=0.05, b=0.6, tw=1.0)
                 for k, f in enumerate(channel.feedbacks)}
        for point in (None, *(f.name for f in channel.feedbacks)):
            cases[f"{channel.name}/{point}"] = loop_blocks(
                plant, channel.feedbacks, gains, ACTUATOR_LAGS, break_at=point)
    for lqr_set in LQR_SETS:
        plant = models[lqr_set.model]
        k = design_lqr(plant, lqr_set)
        for point in (None, *lqr_set.inputs):
            cases[f"{lqr_set.name}/{point}"] = lqr_blocks(plant, lqr_set, k, break_at=point)
    return cases


def test_every_interconnection_is_compared():
    assert list(_interconnections()) == _interconnection_names()
    assert len(_interconnection_names()) == 37


@pytest.mark.parametrize("name", _interconnection_names())
def test_connect_is_python_controls_interconnect(name):
    # Two routes to every loop the project builds: connect's closed-form star product and
    # control.interconnect, on the same blocks.
    loop = _interconnections()[name]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # python-control's unused-signal notes
        theirs = _python_control(loop)
    _assert_same_system(connect(loop), theirs)


def test_connect_refuses_ambiguous_signals():
    g = ct.ss([[-1.0]], [[1.0]], [[1.0]], 0, inputs=["u"], outputs=["y"], name="g")
    h = ct.ss([[-2.0]], [[1.0]], [[1.0]], 0, inputs=["u"], outputs=["y"], name="h")
    with pytest.raises(ValueError, match="output of two blocks"):
        connect(Interconnection([g, h], ("u",), ("y",), "x"))
    with pytest.raises(ValueError, match="also a block output"):
        connect(Interconnection([g], ("y",), ("y",), "x"))
    with pytest.raises(ValueError, match="no block has"):
        connect(Interconnection([g], ("u",), ("z",), "x"))


def test_pid_frequency_response_is_the_textbook_law():
    # u = sign·(kp·(r − y) + ki/s·(r − y) − kd·s/(tf·s + 1)·y), evaluated directly.
    g = Gains(kp=1.3, ki=0.7, kd=0.4, tf=0.05)
    pid = pid_controller(g, -1.0, measured="theta", output="delta_e_cmd", name="pitch")
    for w in (0.01, 0.3, 2.0, 40.0):
        s = 1j * w
        from_ref = -(g.kp + g.ki / s)
        from_meas = -(-(g.kp + g.ki / s) - g.kd * s / (g.tf * s + 1.0))
        resp = to_control(pid)(s)
        assert resp[0, 0] == pytest.approx(from_ref, rel=1e-12)
        assert resp[0, 1] == pytest.approx(from_meas, rel=1e-12)


def test_washout_blocks_steady_rate_and_passes_fast_rate():
    # tw·s/(tw·s + 1): zero at DC, → 1 at high frequency (times sign·kp).
    yd = washout_controller(Gains(kp=1.7, tw=1.0), 1.0, measured="r", output="delta_r_cmd",
                            name="yaw_damper")
    assert abs(complex(to_control(yd)(1e-9))) < 1e-8
    assert complex(to_control(yd)(1e6j)) == pytest.approx(1.7, rel=1e-5)


def test_select_states_refuses_to_drop_a_state_that_feeds_others():
    plant = lateral_plant()
    with pytest.raises(ValueError, match="feed kept states"):
        select_states(plant, ["beta", "p", "phi", "psi"])  # r drives β̇, ṗ, φ̇, ψ̇


def test_closed_loop_signals_are_named():
    plant = select_states(longitudinal_plant(), ["u", "w", "q", "theta"])
    cl = build_loop(plant, [Feedback("pitch", "theta", "delta_e", -1.0)],
                    {"pitch": Gains(kp=1.0, ki=1.0, kd=0.5)}, {"delta_e": 0.05})
    assert {"theta_ref", "d_delta_e", "d_delta_T", "d_theta"} <= set(cl.input_labels)
    assert {"theta", "theta_error", "delta_e_cmd", "delta_e_act"} <= set(cl.output_labels)
    assert cl.nstates == 4 + 4  # plant, actuator, sensor, integrator, derivative filter


def _horizon(loop) -> float:
    # sixteen time constants of the slowest closed-loop pole: its residue has decayed by
    # e^-16 ≈ 1e-7 (a factor 16 more for a repeated pole), so the last sample is within
    # ~1e-5 of the limit relative to the response's peak
    return 16.0 / float(np.min(np.abs(loop.evaluation.poles.real)))


@pytest.mark.parametrize("name", LOOP_NAMES)
def test_integral_action_zero_error_to_command_by_final_value_theorem(name):
    # Final-value theorem: e(∞) = 1 − T(0) with T the closed loop from command to output;
    # T(0) = −C·A⁻¹·B is exactly 1 with an integrator in the loop (rounding only: 1e-9).
    loop = fc1_loops()[name]
    assert dc_gain(loop.closed, loop.command, loop.output) == pytest.approx(1.0, abs=1e-9)
    error = dc_gain(loop.closed, loop.command, f"{loop.output}_error")
    assert error == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("name", LOOP_NAMES)
def test_integral_action_rejects_plant_input_disturbance_by_final_value_theorem(name):
    loop = fc1_loops()[name]
    assert dc_gain(loop.closed, loop.disturbance, loop.output) == pytest.approx(0.0, abs=1e-9)


def _simulated(loop, inp: str) -> tuple[float, float]:
    """(last sample, peak |y|) of the output after a unit step in ``inp``."""
    t = np.linspace(0.0, _horizon(loop), 4001)
    y = np.squeeze(ct.forced_response(to_control(loop.closed[loop.output, inp]), timepts=t,
                                      inputs=np.ones_like(t)).outputs)
    return float(y[-1]), float(np.max(np.abs(y)))


@pytest.mark.parametrize("name", LOOP_NAMES)
def test_integral_action_by_simulation(name):
    # Second route: simulate a unit step for 16 slowest time constants (see _horizon); the
    # exact (matrix-exponential) discretisation of a constant input makes the step size
    # irrelevant. Tolerance 1e-4 of the peak response covers the decayed residue.
    loop = fc1_loops()[name]
    final, peak = _simulated(loop, loop.command)
    assert final == pytest.approx(1.0, abs=1e-4 * peak)
    final, peak = _simulated(loop, loop.disturbance)
    assert abs(final) <= 1e-4 * peak


def test_output_disturbance_is_rejected_at_the_measurement():
    # A constant offset d added to the measured θ: the plant settles at θ = −d, so that the
    # measurement θ + d equals the zero command (final-value theorem, exact up to rounding).
    loop = fc1_loops()["theta_elevator"]
    assert dc_gain(loop.closed, "d_theta", "theta") == pytest.approx(-1.0, abs=1e-9)


def _initial_direction(plant, measured: str, input_name: str) -> float:
    """Sign of the first nonzero Markov parameter C·A^k·B: how the output starts to move."""
    c = plant.C[list(plant.output_labels).index(measured)]
    b = plant.B[:, list(plant.input_labels).index(input_name)]
    for k in range(plant.nstates):
        m = c @ np.linalg.matrix_power(plant.A, k) @ b
        if abs(m) > 1e-12:
            return float(np.sign(m))
    raise AssertionError("no path from input to output")


def test_feedback_signs_follow_the_plant():
    # The documented sign convention (smallpert.analysis.closed_loop.channels): a positive surface
    # step
    # starts the measured output moving in the direction of the sign (CR-2144 control derivatives:
    # M_δe < 0, L'_δa > 0, N'_δr < 0, L'_δr > 0); more thrust raises θ in steady state.
    # The washout damper feeds +sign·r back (no minus, no command), so it opposes r when
    # sign is minus the initial direction of r after a rudder step.
    from smallpert.analysis.closed_loop.channels import CHANNELS

    plants = {"longitudinal": longitudinal_plant(), "lateral": lateral_plant()}
    for channel in CHANNELS:
        for f in channel.feedbacks:
            plant = plants[channel.model]
            if f.drives == "delta_T":
                sub = plant[f.measured, "delta_T"]
                assert np.sign(float(np.real(sub.dcgain()))) == f.sign, (channel.name, f.name)
            elif f.drives in plant.input_labels:
                expected = -f.sign if f.law == "washout" else f.sign
                assert _initial_direction(plant, f.measured, f.drives) == expected, \
                    (channel.name, f.name)


def _dense(loop, inp: str, step: float):
    """(t, y) of a step in ``inp`` by python-control, for 16 slowest time constants."""
    end = min(_horizon(loop), 3000.0)
    t = np.linspace(0.0, end, 300001)
    y = np.squeeze(ct.forced_response(to_control(loop.closed[loop.output, inp]), timepts=t,
                                      inputs=step * np.ones_like(t)).outputs)
    return t, y


@pytest.mark.parametrize("name", LOOP_NAMES)
def test_disturbance_peak_is_the_true_peak_in_plant_units(name):
    # The record's peak is the largest |y| over the whole response, in the unit it names
    # (rad or ft/s), not the value at the end of a plotting window: against a 300,001-point
    # simulation by python-control over 16 slowest time constants (sampling error of a
    # smooth peak below 1e-4 relative; 1e-3 allowed).
    from smallpert.analysis.closed_loop.evaluation import loop_record

    loop = fc1_loops()[name]
    record = loop_record(loop)
    t, y = _dense(loop, loop.disturbance, loop.disturbance_step)
    assert record["output_unit"] == ("ft/s" if loop.output == "u" else "rad")
    assert record["disturbance_peak"] == pytest.approx(float(np.max(np.abs(y))), rel=1e-3)
    assert record["disturbance_peak_time_s"] == pytest.approx(float(t[np.argmax(np.abs(y))]),
                                                              abs=max(0.02 * t[-1] / 1000, 0.05))
    # the peak is at least the response at the end of the figure's window
    window = np.searchsorted(t, loop.horizon)
    assert record["disturbance_peak"] >= abs(y[min(window, t.size - 1)]) * (1 - 1e-9)


@pytest.mark.parametrize("name", LOOP_NAMES)
def test_rise_and_settling_times_match_python_control(name):
    # python-control's step_info over 16 slowest time constants (100,001 samples) is the
    # second route (same 10–90 % and 2 % definitions); tolerance 2 % or 0.05 s for its
    # sampling.
    loop = fc1_loops()[name]
    poles = loop.evaluation.poles
    t = np.linspace(0.0, max(16.0 / np.min(np.abs(poles.real)), 60.0), 100001)
    info = ct.step_info(to_control(loop.closed[loop.output, loop.command]), timepts=t)
    step = loop.evaluation.step
    assert step.rise_time_s == pytest.approx(info["RiseTime"], rel=0.02, abs=0.05)
    assert step.settling_time_s == pytest.approx(info["SettlingTime"], rel=0.02, abs=0.05)


def test_an_unstable_loop_has_no_figures_and_meets_nothing():
    # Destabilising gains (a pitch loop of the wrong sign): the record says unstable, every
    # figure that needs a stable loop is null, no requirement is met, and it is strict JSON.
    import json

    from smallpert.analysis.closed_loop.evaluation import DesignedLoop, loop_record
    from smallpert.analysis.closed_loop.metrics import evaluate_loop

    channel_feedback = [Feedback("pitch", "theta", "delta_e", 1.0)]
    plant = select_states(longitudinal_plant(), ["u", "w", "q", "theta"])
    gains = {"pitch": Gains(kp=5.0, ki=5.0, kd=1.0, tf=0.05)}
    closed = build_loop(plant, channel_feedback, gains, {"delta_e": 0.05})
    opened = {"pitch": build_loop(plant, channel_feedback, gains, {"delta_e": 0.05},
                                  break_at="pitch")}
    loop = DesignedLoop("bad", "wrong sign", "seed", "longitudinal", closed, opened, "theta",
                        "d_delta_e", 0.01745, 0.01745, 20.0, {})
    loop.evaluation = evaluate_loop(closed, opened, command="theta_ref", output="theta",
                                    disturbance="d_delta_e", command_step=0.01745,
                                    disturbance_step=0.01745, horizon=20.0)
    record = loop_record(loop)
    assert not record["closed_loop_stable"]
    for key in ("gain_margin_db", "phase_margin_deg", "overshoot_percent", "rise_time_s",
                "bandwidth_rad_s", "slowest_time_constant_s", "disturbance_peak",
                "steady_state_error_command", "steady_state_error_disturbance"):
        assert record[key] is None, key
    assert not record["requirements_met"] and not record["meets_margin_requirements"]
    assert record["not_met"] == ["closed loop unstable"]
    json.dumps(record, allow_nan=False)
