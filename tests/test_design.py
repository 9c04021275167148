"""Designed FC1 loops: every requirement of every loop, checked by independent routes;
margins against an independent sweep; reproducibility, in one process and in several."""

from __future__ import annotations

import math
import warnings

import control as ct
import numpy as np
import pytest
from control_fixtures import fc1_loops, fc1_models, lateral_plant
from reference_data import reference

from smallpert.analysis.closed_loop.channels import ACTUATOR_LAGS, CHANNELS, get_channel
from smallpert.analysis.closed_loop.criterion import break_signals, sweep_margins
from smallpert.analysis.closed_loop.design import (
    DUTCH_ROLL_DAMPING,
    _loop_models,
    design_channel,
    design_problem,
    gain_names,
)
from smallpert.analysis.closed_loop.evaluation import (
    LOOP_NAMES,
    design_loops,
    lateral_stabilization,
    loop_record,
    stabilization_statement,
)
from smallpert.analysis.closed_loop.loops import Gains, build_loop, select_states
from smallpert.analysis.closed_loop.modal import decompose, time_weighted_ise
from smallpert.analysis.closed_loop.requirements import ROLES
from smallpert.analysis.closed_loop.system import to_control

# The student report's single loops that no gains of their structure make meet the requirements
# (their physical reasons are in analysis/closed_loop/channels.py), with the requirements
# each must be reported as missing; every other loop must meet all of its requirements.
NOT_MEETING = {
    "theta_thrust": {"slowest_time_constant"},
    "psi_aileron": {"phase_margin", "slowest_time_constant"},
    "phi_rudder": {"slowest_time_constant", "bandwidth"},
}
ALTERNATIVES = {"psi_aileron": "psi_aileron_inner_roll", "phi_rudder": "phi_rudder_inner_yaw_rate"}
MINUS_3_DB = 20.0 * math.log10(math.sqrt(0.5))  # the −3 dB of |T(0)|/√2, exactly


def _independent_sweep(g):
    """Margins of L = −G from a dense frequency grid, crossings interpolated linearly.

    Written here without python-control's margin code: L(jω) from (jωI − A)⁻¹ directly.
    Returns (list of (ω, PM deg) at |L| = 1, list of (ω, GM dB) at phase −180°).
    """
    a, b, c, d = g.A, g.B, g.C, g.D
    w = np.logspace(-4.0, 3.0, 40000)
    s = 1j * w[:, None, None] * np.eye(a.shape[0]) - a
    loop = -((c @ np.linalg.solve(s, np.broadcast_to(b, s.shape[:2] + (1,))))[:, 0, 0] + d[0, 0])
    mag, im = np.log(np.abs(loop)), loop.imag
    pms, gms = [], []
    for i in np.flatnonzero(np.sign(mag[:-1]) != np.sign(mag[1:])):
        f = mag[i] / (mag[i] - mag[i + 1])
        phase = np.angle(loop[i]) + f * np.angle(loop[i + 1] / loop[i])
        pms.append((w[i], abs(180.0 - abs(np.degrees(phase)))))
    for i in np.flatnonzero(np.sign(im[:-1]) != np.sign(im[1:])):
        f = im[i] / (im[i] - im[i + 1])
        re = loop[i].real + f * (loop[i + 1].real - loop[i].real)
        if re < 0.0:
            gms.append((w[i], -20.0 * np.log10(-re)))
    return pms, gms


def _independent_figures(loop):
    """Each requirement's figure by a route that shares no code with the evaluation:
    eigenvalues, python-control's step_info and bandwidth, the dense sweep above."""
    closed = loop.closed
    poles = np.linalg.eigvals(closed.A)
    # 100,001 samples over 16 slowest time constants (at least 60 s)
    t = np.linspace(0.0, max(16.0 / np.min(np.abs(poles.real)), 60.0), 100001)
    sub = to_control(closed[loop.output, loop.command])
    info = ct.step_info(sub, timepts=t)
    upward, downward, phase = [], [], []
    for g in loop.opened.values():
        pms, gms = _independent_sweep(g)
        phase += [p for _, p in pms]
        upward += [gm for _, gm in gms if 0.0 < gm < 120.0]
        downward += [gm for _, gm in gms if -120.0 < gm < 0.0]
    return {
        "slowest_time_constant": 1.0 / np.min(np.abs(poles.real)),
        "overshoot": info["Overshoot"],
        "bandwidth": float(ct.bandwidth(sub, dbdrop=MINUS_3_DB)),
        "phase_margin": min(phase) if phase else math.inf,
        "gain_margin": min(upward) if upward else math.inf,
        "lower_gain_margin": max(downward) if downward else -math.inf,
    }


@pytest.mark.parametrize("name", LOOP_NAMES)
def test_every_loop_meets_its_requirements_or_is_reported_as_not_meeting_them(name):
    # The verdict in the record must follow from the numbers, and the numbers must be
    # right: each figure is recomputed independently (tolerances: 2 % for the figures read
    # off a 100,001-sample step response, 0.05° / 0.05 dB for the 40,000-point sweep, which
    # is also why a requirement within those of its limit is not judged here).
    loop = fc1_loops()[name]
    record = loop_record(loop)
    req = ROLES[loop.role]
    figures = _independent_figures(loop)
    assert record["closed_loop_stable"]
    assert record["slowest_time_constant_s"] == pytest.approx(figures["slowest_time_constant"],
                                                              rel=1e-9)
    assert record["overshoot_percent"] == pytest.approx(figures["overshoot"], rel=0.02, abs=0.02)
    assert record["bandwidth_rad_s"] == pytest.approx(figures["bandwidth"], rel=2e-3)
    assert record["phase_margin_deg"] == pytest.approx(figures["phase_margin"], abs=0.05)
    limits = {"slowest_time_constant": (figures["slowest_time_constant"],
                                        req.slowest_time_constant_s, "max"),
              "overshoot": (figures["overshoot"], req.overshoot_percent, "max"),
              "bandwidth": (figures["bandwidth"], req.bandwidth_rad_s, "min"),
              "phase_margin": (figures["phase_margin"], req.phase_margin_deg, "min"),
              "gain_margin": (figures["gain_margin"], req.gain_margin_db, "min"),
              "lower_gain_margin": (figures["lower_gain_margin"], -req.gain_margin_db, "max")}
    failing = {key for key, (value, limit, kind) in limits.items()
               if (value > limit if kind == "max" else value < limit)}
    for key, check in record["requirements"].items():
        if key in limits:
            value, limit, _ = limits[key]
            if abs(value - limit) > 0.05 * max(1.0, abs(limit)):
                assert check["met"] == (key not in failing), (key, value, limit)
    if name in NOT_MEETING:
        assert not record["requirements_met"]
        assert NOT_MEETING[name] <= failing
        assert NOT_MEETING[name] <= {k for k, c in record["requirements"].items() if not c["met"]}
        assert record["limitation"]
    else:
        assert record["requirements_met"], record["not_met"]
        assert not failing
    # steady state: zero errors to the command and the input disturbance (integral action)
    assert abs(record["steady_state_error_command"]) <= 1e-9 * loop.command_step
    assert abs(record["steady_state_error_disturbance"]) <= 1e-9 * loop.disturbance_step


@pytest.mark.parametrize("seed, alternative", sorted(ALTERNATIVES.items()))
def test_the_structure_beside_a_failing_seed_loop_meets_every_requirement(seed, alternative):
    # ψ by aileron with an inner bank-angle loop; φ by rudder with an inner yaw-rate loop:
    # same command, same surface, and every requirement met where the single PID fails.
    loops = fc1_loops()
    record = loop_record(loops[alternative])
    assert record["alternative_to"] == seed
    assert record["requirements_met"], record["not_met"]
    assert loops[alternative].output == loops[seed].output
    assert loops[alternative].disturbance == loops[seed].disturbance


def test_bank_by_rudder_path_has_the_right_half_plane_zero_the_report_names():
    # Independent route: the zeros of φ/δr of CR-2144's hand-typed lateral equations
    # (tests/control_fixtures.py) against the zeros the record reports (1e-6 relative,
    # rounding of the root finders).
    zeros = ct.zeros(lateral_plant()["phi", "delta_r"])
    rhp = [z for z in zeros if z.real > 1e-9]
    reported = loop_record(fc1_loops()["phi_rudder"])["plant_zeros_rhp"]
    assert len(rhp) == 1 and len(reported) == 1
    assert reported[0][0] == pytest.approx(rhp[0].real, rel=1e-6)
    # the requirement for bank by rudder sits below half that zero (the bandwidth bound)
    assert ROLES["rudder_roll"].bandwidth_rad_s < rhp[0].real / 2.0


@pytest.mark.parametrize("name", LOOP_NAMES)
def test_margins_match_independent_frequency_sweep(name):
    # 40,000 log-spaced points over 1e-4..1e3 rad/s: spacing 0.04 %, so linear interpolation
    # of a crossing is good to ~0.01° and ~0.01 dB; tolerance 0.05 (° and dB). Crossings
    # outside the grid are not compared.
    loop = fc1_loops()[name]
    for point, g in loop.opened.items():
        m = loop.evaluation.margins[point]
        pms, gms = _independent_sweep(g)
        if 1e-4 < m.gain_crossover_rad_s < 1e3:
            assert m.phase_margin_deg == pytest.approx(min(p for _, p in pms), abs=0.05)
        else:
            assert not pms and m.phase_margin_deg == np.inf
        upward = [gm for _, gm in gms if gm > 0]
        if 1e-4 < m.phase_crossover_rad_s < 1e3:
            assert m.gain_margin_db == pytest.approx(min(upward), abs=0.05)
        elif np.isinf(m.gain_margin_db):
            assert not [gm for gm in upward if gm < 120.0]


def _stable_with_scaled_loop(g, k):
    """Eigenvalues of the loop L = −G closed with its gain times k (negative feedback)."""
    a, b, c, d = (np.asarray(m) for m in (g.A, g.B, g.C, g.D))
    closed = a + k * (b @ c) / (1.0 - k * d[0, 0])  # u = k·y with y = G u: L = −G
    return bool(np.all(np.linalg.eigvals(closed).real < 0.0))


@pytest.mark.parametrize("name", LOOP_NAMES)
def test_every_reported_gain_margin_is_a_stability_boundary(name):
    # A margin is where stability is lost: the loop scaled by 0.99 and 1.01 times the
    # margin lies on either side of it; a loop with no lower margin (null) stays stable
    # when its gain is cut to 1 % and to 0.1 % (the LQR loops' former "−339 dB" was the
    # ω → 0 asymptote of an integrating loop, not a boundary).
    loop = fc1_loops()[name]
    for point, g in loop.opened.items():
        m = loop.evaluation.margins[point]
        assert _stable_with_scaled_loop(g, 1.0)
        for margin in (m.gain_margin_db, m.lower_gain_margin_db):
            if math.isfinite(margin):
                k = 10.0 ** (margin / 20.0)
                assert _stable_with_scaled_loop(g, k * (0.99 if margin > 0 else 1.01))
                assert not _stable_with_scaled_loop(g, k * (1.01 if margin > 0 else 0.99))
        if not math.isfinite(m.lower_gain_margin_db) and name.startswith("lqr"):
            assert _stable_with_scaled_loop(g, 1e-2) and _stable_with_scaled_loop(g, 1e-3)


@pytest.mark.parametrize("name", ["theta_elevator", "roll_hold"])
def test_design_is_reproducible(name):
    # Deterministic method (fixed grid, Nelder–Mead, seeded evolution): identical gains.
    channel = get_channel(name)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        again = design_channel(fc1_models()[channel.model], channel)
    assert again == fc1_loops()[name].design


def test_parallel_and_serial_designs_are_identical():
    # The groups are designed independently, so the number of worker processes changes
    # nothing: the same gains and the same records, bit for bit.
    names = ["theta_elevator", "pitch_hold", "phi_aileron", "lqr_heading"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        serial = design_loops(fc1_models(), names, workers=1)
        parallel = design_loops(fc1_models(), names, workers=2)
    for a, b in zip(serial, parallel, strict=True):
        assert a.gains == b.gains
        assert loop_record(a) == loop_record(b)


def test_design_on_hand_typed_plant_gives_the_same_gains():
    # The hand-typed plant equals the project's model (test_loops), so the design must too.
    channel = get_channel("phi_aileron")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        gains = design_channel(lateral_plant(), channel)
    for k, g in gains.items():
        ref = fc1_loops()["phi_aileron"].design[k]
        assert (g.kp, g.ki, g.kd, g.b) == pytest.approx((ref.kp, ref.ki, ref.kd, ref.b),
                                                        rel=1e-5, abs=1e-9)


def test_time_weighted_ise_matches_quadrature_and_lyapunov():
    # Three routes to ∫ t²·e² dt of the pitch loop's error: the modal sum, the Lyapunov
    # equations (a reliable decomposition forced off), and the trapezoidal rule on a
    # simulated error (1e-3 relative covers the 0.01 s step and the truncated tail).
    from dataclasses import replace

    loop = fc1_loops()["theta_elevator"]
    sub = loop.closed["theta_error", "theta_ref"]
    modal = time_weighted_ise(sub.A, sub.B, sub.C, sub.D)
    lyapunov = time_weighted_ise(sub.A, sub.B, sub.C, sub.D,
                                 modes=replace(decompose(sub.A), reliable=False))
    assert modal == pytest.approx(lyapunov, rel=1e-9)
    t = np.linspace(0.0, 150.0, 15001)
    e = np.squeeze(ct.forced_response(to_control(sub), timepts=t, inputs=np.ones_like(t)).outputs)
    assert modal == pytest.approx(np.trapezoid(t**2 * e**2, t), rel=1e-3)


def test_fast_sweep_margins_agree_with_reported_margins():
    # The grid estimate (700 points) against loop_margins: 0.3° / 0.1 dB.
    loop = fc1_loops()["roll_hold"]
    g = loop.opened["roll"]
    upper, _lower, pm = sweep_margins(g.A, g.B, -g.C, -g.D)
    m = loop.evaluation.margins["roll"]
    assert pm == pytest.approx(m.phase_margin_deg, abs=0.3)
    assert upper == pytest.approx(m.gain_margin_db, abs=0.1)


@pytest.mark.parametrize("name", ["roll_hold", "heading_hold", "phi_rudder_inner_yaw_rate"])
def test_loop_gain_from_the_closed_loop_equals_the_opened_loop(name):
    # The design reads each loop gain off the closed loop, L = −H/(1 + H) with H the
    # transfer from the break point's disturbance to its signal; the opened loop built by
    # interconnection is the second route (1e-9 relative over the loop's frequencies).
    loop = fc1_loops()[name]
    channel = get_channel(name)
    plant_inputs = select_states(fc1_models()[channel.model], channel.states).input_labels
    for f in channel.feedbacks:
        inp, out = break_signals(plant_inputs, f)
        h = to_control(loop.closed[out, inp])
        for w in (0.05, 0.5, 2.0, 8.0):
            hw = complex(np.squeeze(h(1j * w)))
            direct = -complex(np.squeeze(to_control(loop.opened[f.name])(1j * w)))
            assert -hw / (1.0 + hw) == pytest.approx(direct, rel=1e-9), (f.name, w)


def test_set_point_weight_shapes_only_the_command_response():
    # A two-degree-of-freedom PID: b enters only through the command, so the closed-loop
    # poles, the loop gains and the disturbance response are those of b = 1, while the
    # command's overshoot changes (Åström & Hägglund 1995, §4.4).
    from dataclasses import replace

    loop = fc1_loops()["theta_elevator"]
    channel = get_channel("theta_elevator")
    plant = select_states(fc1_models()["longitudinal"], channel.states)
    designed = loop.design
    assert 0.0 <= designed["pitch"].b < 1.0
    unit = {"pitch": replace(designed["pitch"], b=1.0)}
    a = to_control(build_loop(plant, channel.feedbacks, designed, ACTUATOR_LAGS))
    b = to_control(build_loop(plant, channel.feedbacks, unit, ACTUATOR_LAGS))
    np.testing.assert_array_equal(a.A, b.A)
    for w in (0.1, 1.0, 10.0):
        assert complex(np.squeeze(a["theta", "d_delta_e"](1j * w))) == pytest.approx(
            complex(np.squeeze(b["theta", "d_delta_e"](1j * w))), rel=1e-12)
    overshoot = [ct.step_info(s["theta", "theta_ref"])["Overshoot"] for s in (a, b)]
    assert overshoot[0] < overshoot[1]


@pytest.mark.parametrize(("name", "index"), [
    ("theta_elevator", 0), ("theta_thrust", 0), ("pitch_hold", 1), ("roll_hold", 1),
    ("heading_hold", 2), ("phi_rudder_inner_yaw_rate", 1), ("psi_rudder", 0)])
def test_what_the_optimizer_weighs_is_the_same_by_the_general_route(name, index, monkeypatch):
    # Two routes to one candidate's figures (criterion, margins at every break point,
    # overshoot, bandwidth floor) at the designed gains: the residues of one
    # eigen-decomposition, as the design computes them, and modal's general functions with
    # the decomposition declared untrusted (characteristic polynomials, the matrix
    # exponential, Lyapunov equations). Measured: criterion within 5e-12 relative, margins
    # within 1.1e-10 dB or degree; the tolerances are a hundred times that.
    from dataclasses import replace

    from smallpert.analysis.closed_loop import criterion

    channel, loop = get_channel(name), fc1_loops()[name]
    plant = select_states(fc1_models()[channel.model], channel.states)
    f = channel.feedbacks[index]
    names = gain_names(f, plant)
    problem = design_problem(plant, channel, index,
                             {x.name: loop.design[x.name] for x in channel.feedbacks[:index]},
                             names)
    gain = loop.design[f.name]
    values = {"kp": gain.kp, "ki": gain.ki, "kd": gain.kd, "kb": gain.kp * gain.b}
    g = np.array([values[n] for n in names])
    fast = criterion.measures(g, problem)
    monkeypatch.setattr(criterion, "decompose",
                        lambda a: replace(decompose(a), reliable=False))
    general = criterion.measures(g, problem)
    assert fast is not None and general is not None
    assert fast.criterion == pytest.approx(general.criterion, rel=1e-9)
    assert len(fast.margins) == len(general.margins) == len(channel.feedbacks[:index + 1])
    for mine, other in zip(fast.margins, general.margins, strict=True):
        for x, y in zip(mine, other, strict=True):
            assert x == y if math.isinf(y) else x == pytest.approx(y, abs=1e-8)
    assert fast.overshoot == pytest.approx(general.overshoot, abs=1e-9)
    assert fast.floor == pytest.approx(general.floor, abs=1e-10)
    # the abscissa both routes share, against the poles of the designed loop as built
    # (connect over the blocks, not the design's affine matrices)
    built = float(np.max(np.linalg.eigvals(loop.closed.A).real))
    assert fast.abscissa == general.abscissa == pytest.approx(built, rel=1e-9, abs=1e-12)


def test_affine_model_equals_rebuilt_interconnection():
    # The optimizer assembles matrices affinely in the gains; rebuilding the
    # interconnection at random gains (seeded) must give the same closed loop.
    rng = np.random.default_rng(6)
    channel = get_channel("roll_hold")
    plant = select_states(fc1_models()["lateral"], channel.states)
    designed = {"yaw_damper": fc1_loops()["roll_hold"].design["yaw_damper"]}
    closed, _ = _loop_models(plant, channel, 1, designed, ("kp", "ki", "kd", "kb"))
    for _ in range(3):
        kp, ki, kd = rng.uniform(-3.0, 3.0, 3)
        b = rng.uniform(0.0, 1.0)
        a_matrix, b_matrix = closed.at(np.array([kp, ki, kd, kp * b]))[:2]
        gains = dict(designed, roll=Gains(kp=kp, ki=ki, kd=kd, tf=0.05, b=b))
        direct = build_loop(plant, channel.feedbacks, gains, ACTUATOR_LAGS)
        np.testing.assert_allclose(a_matrix, direct.A, rtol=1e-12, atol=1e-10)
        np.testing.assert_allclose(b_matrix, direct.B, rtol=1e-12, atol=1e-10)


def test_bare_airframe_dutch_roll_and_spiral_diverge():
    # CR-2144 Table III-8 (trust A, tests/data/cr2144_f104a.toml): Dutch roll ζ = −0.0345,
    # ω = 2.10 rad/s; spiral 1/T_S = −0.000594 1/s (both divergent). Tolerances: 1 % on ζ·ω
    # and ω; the spiral root is ill-conditioned (recomputed it agrees only to ±50 %), so only
    # its sign is gated.
    published = reference("f104a")["published_modes"]
    poles = np.linalg.eigvals(lateral_plant().A[:4, :4])
    dr = poles[np.argmax(poles.imag)]
    assert abs(dr) == pytest.approx(published["dutch_roll"]["natural_frequency"], rel=0.01)
    assert -dr.real / abs(dr) == pytest.approx(published["dutch_roll"]["damping_ratio"],
                                               rel=0.02)
    spiral = poles[np.argmin(np.abs(poles))]
    assert spiral.imag == 0.0 and spiral.real > 0.0


def test_which_loop_stabilises_dutch_roll_and_spiral():
    rows = {r["loops"]: r for r in lateral_stabilization(
        fc1_models()["lateral"], fc1_loops()["roll_hold"].design)}
    assert not rows["bare airframe"]["dutch_roll_stable"]
    assert not rows["bare airframe"]["spiral_stable"]
    # the yaw damper places the Dutch roll at ζ = 0.3 (bisection to 1e-10 in gain) but
    # cannot touch the spiral; the roll-attitude loop stabilises the spiral
    assert rows["yaw_damper only"]["dutch_roll_damping"] == pytest.approx(DUTCH_ROLL_DAMPING,
                                                                          abs=1e-6)
    assert not rows["yaw_damper only"]["spiral_stable"]
    assert rows["roll only"]["spiral_stable"]
    assert rows["yaw_damper + roll"]["all_stable"]
    statement = stabilization_statement(list(rows.values()))
    assert "the spiral is stabilised by `roll`;" in statement
    assert "Dutch roll is stabilised by `yaw_damper`" in statement


def test_every_channel_has_requirements_and_every_loop_is_covered():
    # The tests above cover every loop name; each channel's commanded loop has a role.
    assert set(fc1_loops()) == set(LOOP_NAMES)
    for channel in CHANNELS:
        assert channel.role in ROLES


def test_a_requirement_missed_by_a_hair_is_not_printed_as_met():
    # 3 significant figures would print GM 5.9996 dB as "6 dB < 6 dB" and an overshoot of
    # 20.0004 % as "20 % > 20 %"; a value printed beside its limit keeps the figures it needs.
    from smallpert.analysis.beside import digits_beside
    from smallpert.analysis.closed_loop.requirements import ATTITUDE, assess

    record = {"closed_loop_stable": True, "gain_margin_db": 5.9996,
              "lower_gain_margin_db": None, "phase_margin_deg": 50.0,
              "overshoot_percent": 20.0004, "slowest_time_constant_s": 3.0,
              "bandwidth_rad_s": 2.0, "steady_state_error_command": 0.0,
              "steady_state_error_disturbance": 0.0, "command_step": 0.01745,
              "disturbance_step": 0.01745}
    reasons = [c.reason for c in assess(record, ATTITUDE) if not c.met]
    assert reasons == ["GM 5.9996 dB < 6 dB", "overshoot 20.0004 % > 20 %"]
    record.update(gain_margin_db=6.2, overshoot_percent=19.7)
    assert all(c.met for c in assess(record, ATTITUDE))
    # the rule: the fewest figures from 3 that print the value strictly on its own side
    rng = np.random.default_rng(3)
    for limit in (6.0, 45.0, 0.35, 1e-3, -6.0):
        for gap in rng.choice([-1, 1], 200) * 10.0 ** rng.uniform(-9, 0, 200):
            value = limit * (1 + gap)
            n = digits_beside(value, limit)
            shown = float(f"{value:.{n}g}")
            assert shown != limit and (shown > limit) == (value > limit), (value, limit, n)
            assert n == 3 or float(f"{value:.{n - 1}g}") == limit or (
                (float(f"{value:.{n - 1}g}") > limit) != (value > limit)), (value, limit, n)
