"""Factored transfer functions: poles, transmission zeros, gain, and the three checks."""

from __future__ import annotations

import json
import math

import f104a_fc1_equations as fc1
import mpmath
import numpy as np
import pytest

from smallpert.analysis.errors import SmallpertError
from smallpert.analysis.linear.factored import Factor, FactoredTransferFunction, factors_from_roots
from smallpert.analysis.linear.transfer import check_channel, factor_channel, transmission_zeros


def _companion(numerator, denominator):
    """Controllable canonical form of numerator/denominator (highest power first, monic)."""
    n = len(denominator) - 1
    A = np.zeros((n, n))
    A[:-1, 1:] = np.eye(n - 1)
    A[-1, :] = -np.asarray(denominator[:0:-1], dtype=float)
    b = np.zeros(n)
    b[-1] = 1.0
    c = np.zeros(n)
    c[: len(numerator)] = numerator[::-1]  # ascending coefficients b0, b1, ...
    return A, b, c


def test_known_transfer_function_is_recovered_in_cr2144_form():
    # G(s) = 2 (s + 3) / ((s + 1)(s² + 2·0.5·2 s + 4)): factors chosen by hand.
    den = np.polymul([1.0, 1.0], [1.0, 2.0, 4.0])
    A, b, c = _companion([2.0, 6.0], den)
    g = factor_channel(np.eye(3), A, b, c, 0.0)
    assert g.gain == pytest.approx(2.0, rel=1e-12)
    assert [f.kind for f in g.zeros] == ["real"]
    assert g.zeros[0].inverse_time_constant == pytest.approx(3.0, rel=1e-10)
    kinds = {f.kind: f for f in g.poles}
    assert kinds["real"].inverse_time_constant == pytest.approx(1.0, rel=1e-10)
    assert kinds["quadratic"].damping_ratio == pytest.approx(0.5, rel=1e-10)
    assert kinds["quadratic"].natural_frequency == pytest.approx(2.0, rel=1e-10)


def test_implicit_mass_matrix_gives_the_same_factors():
    # M·ẋ = (M·A)·x + (M·b)·u is the same system as ẋ = A·x + b·u for any invertible M.
    rng = np.random.default_rng(7)
    A, b, c = _companion([2.0, 6.0], np.polymul([1.0, 1.0], [1.0, 2.0, 4.0]))
    M = np.eye(3) + 0.3 * rng.standard_normal((3, 3))
    g = factor_channel(M, M @ A, M @ b, c, 0.0)
    assert g.gain == pytest.approx(2.0, rel=1e-10)
    assert g.zeros[0].inverse_time_constant == pytest.approx(3.0, rel=1e-9)


def test_thrust_channel_zeros_match_high_precision_roots():
    # w/δT of FC1 has b ~ 1e-4 beside U0 ~ 287 ft/s; the unscaled pencil loses ~8 digits.
    # Reference: roots of G(s) found by mpmath at 40 digits (independent of the pencil).
    M, A, B = fc1.longitudinal()
    b, c = B[:, 1], np.array([0.0, 1.0, 0.0, 0.0])
    zeros = np.sort_complex(transmission_zeros(M, A, b, c, 0.0))
    mpmath.mp.dps = 40
    Mm, Am, bm = (mpmath.matrix(x.tolist()) for x in (M, A, b))

    def g(s):
        return mpmath.lu_solve(s * Mm - Am, bm)[1]

    for z in zeros:
        exact = complex(mpmath.findroot(g, z.real))
        assert abs(z - exact) <= 1e-11 * max(1.0, abs(exact))


def test_no_spurious_zeros_from_relative_degree_two():
    # θ/δe has relative degree 2 (δe moves q, θ integrates q): exactly n − 2 = 2 finite zeros.
    M, A, B = fc1.longitudinal()
    zeros = transmission_zeros(M, A, B[:, 0], np.array([0.0, 0, 0, 1]), 0.0)
    assert zeros.size == 2
    assert np.all(np.abs(zeros) < 1.0)


@pytest.mark.parametrize("family", ["longitudinal", "lateral", "lateral_extended"])
def test_every_fc1_channel_passes_the_consistency_checks(family):
    # Matrices typed from CR-2144's body-axis equations (tests/f104a_fc1_equations.py;
    # independent of generated/).
    M, A, B = getattr(fc1, family)()
    for j in range(B.shape[1]):
        for k in range(A.shape[0]):
            c = np.eye(A.shape[0])[k]
            g = factor_channel(M, A, B[:, j], c, 0.0)
            for check in check_channel(g, M, A, B[:, j], c, 0.0):
                assert check.passed, (family, j, k, check)


def test_fc1_denominator_is_the_characteristic_polynomial():
    # Independent route: np.poly of M⁻¹A expanded, compared with the expanded factors.
    M, A, B = fc1.longitudinal()
    g = factor_channel(M, A, B[:, 0], np.array([0.0, 0, 0, 1]), 0.0)
    expected = np.poly(np.linalg.solve(M, A))
    np.testing.assert_allclose(g.denominator(), expected, rtol=1e-9, atol=1e-12)
    # θ/δe high-frequency gain is Mδe + Mẇ·Zδe + M_u̇·Xδe (θ̈ = q̇ at s → ∞; CR-2144 equations).
    assert g.gain == pytest.approx(fc1.Mde + fc1.Mwdot * fc1.Zde + fc1.Mudot * fc1.Xde, rel=1e-12)


def test_integrator_pole_and_cancelled_position_state():
    # ψ/δa in the model with ψ: a pole at the origin (s factor) and an infinite DC gain.
    M, A, B = fc1.lateral_extended()
    g = factor_channel(M, A, B[:, 0], np.eye(5)[4], 0.0)
    assert sum(f.kind == "s" for f in g.poles) == 1
    assert math.isinf(g.dc_gain())
    # Append y_E (ẏ = V·ψ): unobservable from ψ, its origin pole must cancel.
    M6 = np.eye(6)
    A6 = np.zeros((6, 6))
    A6[:5, :5] = A
    A6[5, 4] = fc1.V
    B6 = np.vstack([B, np.zeros((1, 2))])
    g6 = factor_channel(M6, A6, B6[:, 0], np.eye(6)[4], 0.0)
    assert len(g6.cancelled) == 1 and abs(g6.cancelled[0]) < 1e-9
    assert g6.gain == pytest.approx(g.gain, rel=1e-12)
    assert all(k.passed for k in check_channel(g6, M6, A6, B6[:, 0], np.eye(6)[4], 0.0))


def test_a_wrong_factorisation_fails_the_frequency_check():
    # The check must be able to fail: perturb one zero by 1e-6 relative.
    M, A, B = fc1.lateral()
    b, c = B[:, 0], np.eye(4)[3]
    g = factor_channel(M, A, b, c, 0.0)
    q = g.zeros[0]
    bad_zero = Factor("quadratic", damping_ratio=q.damping_ratio,
                      natural_frequency=q.natural_frequency * (1 + 1e-6))
    bad = FactoredTransferFunction(g.input, g.output, g.gain, (bad_zero,), g.poles)
    names = {k.name: k.passed for k in check_channel(bad, M, A, b, c, 0.0)}
    assert not names["factored G(jw) = C (jwM - A)^-1 B + D"]


def test_factor_grouping_and_display():
    roots = np.array([0.0, -2.0, -1 + 1j, -1 - 1j, 0.5])
    factors = factors_from_roots(roots)
    assert [f.kind for f in factors] == ["s", "real", "quadratic", "real"]
    assert factors[1].inverse_time_constant == -0.5  # right-half-plane root: 1/T < 0
    g = FactoredTransferFunction("delta_e", "theta", -4.78, factors[1:2], factors[2:3],
                                 input_unit="rad", output_unit="rad")
    assert r"\theta" in g._repr_latex_() and r"\delta_e" in g._repr_latex_()
    assert "ζ = 0.7071" in g._repr_html_()
    record = json.loads(json.dumps(g.to_dict()))
    assert record["denominator"][0]["natural_frequency"] == pytest.approx(math.sqrt(2))


def test_every_transfer_function_the_program_builds_for_fc1_passes():
    # All 26 channels of FC1 (generated models via the loader), including the student report's
    # six and the rate versions, pass the three checks.
    from smallpert.analysis.aircraft import load_aircraft
    from smallpert.analysis.linear.condition import RATE_CHANNELS, SEED_CHANNELS, analyze_condition

    aircraft = load_aircraft("f104a")
    analysis = analyze_condition(aircraft.condition("FC1"))
    checks = [c for fam in analysis.families.values() for cs in fam.checks.values() for c in cs]
    assert len(checks) == 3 * 26
    assert all(c.passed for c in checks)
    for family, input_name, output in SEED_CHANNELS + RATE_CHANNELS:
        assert (input_name, output) in analysis.families[family].checks
    frequency = [c for c in checks if c.name.startswith("factored")]
    assert max(c.error for c in frequency) < 1e-9


def test_random_implicit_systems_pass_their_checks():
    # Seeded random systems, n = 2..6, random mass matrix, states scaled by 1e-3..1e3 (as
    # ft/s beside rad) and some b, c entries zeroed (relative degree > 1, like θ/δe).
    rng = np.random.default_rng(1)
    for _ in range(100):
        n = int(rng.integers(2, 7))
        scale = np.diag(10 ** rng.uniform(-3, 3, n))
        A = rng.standard_normal((n, n)) @ scale
        M = (np.eye(n) + 0.3 * rng.standard_normal((n, n))) @ scale
        b = rng.standard_normal(n) * 10 ** rng.uniform(-4, 0)
        c = rng.standard_normal(n)
        if rng.random() < 0.5:
            b[rng.integers(0, n)] = 0.0
            c[rng.integers(0, n)] = 0.0
        g = factor_channel(M, A, b, c, 0.0)
        assert all(k.passed for k in check_channel(g, M, A, b, c, 0.0))


def test_exact_response_agrees_with_50_digit_solves_where_double_precision_fails():
    # Two routes to c·(jωM − A)⁻¹·b + d on matrices whose condition number reaches 1e15
    # (a double integrator, and nearly dependent columns of A at ω ≈ 1e-13): exact
    # Gaussian-integer elimination against mpmath's LU at 50 digits. Both are exact to far
    # below a double's rounding, so each part must round to the same double (or differ by
    # one unit in the last place, if the 50-digit value falls within 1e-50 of a tie).
    from smallpert.analysis.linear.exact import exact_response

    rng = np.random.default_rng(3)
    cases = [(np.eye(2), np.array([[0.0, 1.0], [0.0, 0.0]]), 1e-7)]
    for _ in range(20):
        A = rng.standard_normal((5, 5))
        A[:, 0] = A[:, 1] * (1 + 1e-13)  # nearly dependent columns
        cases.append((np.eye(5) + 0.1 * rng.standard_normal((5, 5)), A,
                      10.0 ** rng.uniform(-14, -12)))
    for M, A, w in cases:
        n = A.shape[0]
        b, c, d = rng.standard_normal(n), rng.standard_normal(n), float(rng.standard_normal())
        K = 1j * w * M - A
        assert np.finfo(float).eps * np.linalg.cond(K) > 1e-11  # the ill-conditioned case
        with mpmath.workdps(50):
            x = mpmath.lu_solve(mpmath.matrix(K.tolist()), mpmath.matrix(b.tolist()))
            reference = complex(mpmath.fsum(float(c[i]) * x[i] for i in range(n)) + d)
        value = exact_response(K, b, c, d)
        for got, want in ((value.real, reference.real), (value.imag, reference.imag)):
            assert abs(got - want) <= np.spacing(abs(want)), (got, want)


def _pencil_zeros(M, A, b, c, d):
    """Second route for the zeros: scipy's QZ on the scaled Rosenbrock pencil (Emami-Naeini &
    Van Dooren 1982), keeping the n - r finite eigenvalues of smallest magnitude."""
    from scipy.linalg import eig, matrix_balance

    from smallpert.analysis.linear.transfer import relative_degree

    n = A.shape[0]
    r, _ = relative_degree(M, A, b, c, d)
    if r is None:
        return np.zeros(0, dtype=complex)
    b_norm, c_norm = np.linalg.norm(b), np.linalg.norm(c)
    b, c, d = b / b_norm, c / c_norm, float(d) / (b_norm * c_norm)
    _, (s, _) = matrix_balance(np.linalg.solve(M, A), permute=False, separate=True)
    A, M = A * s[np.newaxis, :] / s[:, np.newaxis], M * s[np.newaxis, :] / s[:, np.newaxis]
    b, c = b / s, c * s
    pencil_a = np.block([[A, b.reshape(n, 1)], [c.reshape(1, n), np.array([[d]])]])
    pencil_b = np.zeros((n + 1, n + 1))
    pencil_b[:n, :n] = M
    alpha, beta = eig(pencil_a, pencil_b, right=False, homogeneous_eigvals=True)
    keep = np.argsort(-np.abs(beta) / np.maximum(np.abs(alpha), np.finfo(float).tiny))[: n - r]
    return alpha[keep] / beta[keep]


def _built_in_channels():
    from smallpert.analysis.aircraft.loader import builtin_names, load_aircraft
    from smallpert.analysis.linear.statespace import lateral_model, longitudinal_model

    for name in builtin_names():
        for condition in load_aircraft(name).conditions.values():
            for build in (longitudinal_model, lambda c: lateral_model(c, extended=True)):
                try:
                    model = build(condition)
                except SmallpertError:  # a condition with one set only (CR-2144 gives both
                    continue  # for most; M0.8 of the F-104A is lateral only)
                for j in range(model.B.shape[1]):
                    for k in range(model.C.shape[0]):
                        yield (f"{name} {condition.name} {model.name} "
                               f"{model.outputs[k]}/{model.inputs[j]}",
                               model.M, model.A, model.B[:, j], model.C[k], float(model.D[k, j]))


def _matched(a, b):
    """Largest distance after nearest matching of two root sets, relative (floor 1)."""
    assert a.size == b.size
    remaining, worst = list(b), 0.0
    for x in sorted(a, key=lambda z: -abs(z)):
        distances = [abs(x - y) / max(1.0, abs(y)) for y in remaining]
        worst = max(worst, min(distances))
        remaining.pop(int(np.argmin(distances)))
    return worst


def test_zeros_and_poles_agree_with_scipy_qz_on_every_built_in_channel():
    # Two routes: the zero dynamics (numpy, the command's path) and QZ on the Rosenbrock
    # pencil (scipy); the eigenvalues of M^-1 A and the generalized eigenvalues of (A, M).
    # 1e-9: the frequency-response check's own tolerance; both are backward stable, the
    # differences are rounding amplified by the zeros' conditioning.
    from scipy.linalg import eigvals

    from smallpert.analysis.linear.transfer import implicit_poles

    count = 0
    for label, M, A, b, c, d in _built_in_channels():
        assert _matched(implicit_poles(M, A), eigvals(A, M)) <= 1e-9, label
        ours, theirs = transmission_zeros(M, A, b, c, d), _pencil_zeros(M, A, b, c, d)
        assert ours.size == theirs.size, label
        if ours.size:
            assert _matched(ours, theirs) <= 1e-9, (label, ours, theirs)
        count += 1
    assert count > 300  # every channel of every condition of the three aircraft


def test_the_pole_check_fails_a_wrong_or_missing_pole():
    from smallpert.analysis.linear.transfer import implicit_poles, pencil_root_error

    M, A, _ = fc1.longitudinal()
    poles = implicit_poles(M, A)
    assert pencil_root_error(M, A, poles) < 1e-13
    wrong = poles.copy()
    wrong[np.argmin(np.abs(poles))] *= 1 + 1e-6  # the phugoid, the smallest, by 1e-6
    assert pencil_root_error(M, A, wrong) > 1e-9
    doubled = poles.copy()
    doubled[0] = poles[1]  # a root twice, another lost: each still a root of det(sM - A)
    assert pencil_root_error(M, A, doubled) > 1e-9
    assert pencil_root_error(M, A, poles[:-1]) == math.inf


def test_balancing_scale_is_exact_and_balances():
    from smallpert.analysis.linear.transfer import balancing_scale

    rng = np.random.default_rng(3)
    for _ in range(20):
        skew = 2.0 ** rng.integers(-20, 20, size=5)
        A = rng.standard_normal((5, 5)) * skew[np.newaxis, :] / skew[:, np.newaxis]
        s = balancing_scale(A)
        assert np.all(np.log2(s) == np.round(np.log2(s)))  # powers of two: no rounding
        balanced = A * s[np.newaxis, :] / s[:, np.newaxis]
        off = balanced - np.diag(np.diag(balanced))
        ratio = np.sum(np.abs(off), axis=0) / np.sum(np.abs(off), axis=1)
        assert np.all((ratio > 0.2) & (ratio < 5.0))
        np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(balanced)),
                                   np.sort_complex(np.linalg.eigvals(A)), rtol=1e-8, atol=1e-8)


def test_pencil_check_of_a_zero_state_matrix_is_exact_and_quiet():
    # A = 0 (an aircraft file of zeros): every root is 0 and p·M − A is the zero matrix,
    # singular exactly; the relative backward error is 0, not 0/0 with a warning.
    import warnings

    from smallpert.analysis.linear.transfer import pencil_root_error

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert pencil_root_error(np.eye(3), np.zeros((3, 3)), np.zeros(3)) == 0.0
        # a wrong root of the same pencil is still caught: σ_min(1·I − 0) = 1
        assert pencil_root_error(np.eye(3), np.zeros((3, 3)), np.array([0, 0, 1.0])) > 0.1


def test_exact_solutions_are_shared_between_the_outputs_of_an_input():
    # The outputs of one input share K = jωM − A and b at the check's frequencies: the
    # exact solve is kept and reused; each output's value is the one computed afresh.
    from smallpert.analysis.linear.exact import _solved, exact_response

    A = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-1e-9, -2e-5, -0.3]])
    K = 1e-7j * np.eye(3) - A
    b = np.array([0.0, 0.0, 1.0])
    outputs = [np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0]), np.array([0.3, 0.0, 1.0])]
    _solved.cache_clear()
    shared = [exact_response(K, b, c, 0.25) for c in outputs]
    info = _solved.cache_info()
    assert (info.misses, info.hits) == (1, 2)
    afresh = []
    for c in outputs:
        _solved.cache_clear()
        afresh.append(exact_response(K.copy(), b.copy(), c, 0.25))
    assert shared == afresh
    # and against a 50-digit solve: correctly rounded, the shared value is exact too
    import mpmath

    with mpmath.workdps(50):
        x = mpmath.lu_solve(mpmath.matrix([[mpmath.mpc(v.real, v.imag) for v in row]
                                           for row in K]), mpmath.matrix(b.tolist()))
        for c, value in zip(outputs, shared, strict=True):
            reference = sum(c[i] * x[i] for i in range(3)) + 0.25
            assert value == complex(float(reference.real), float(reference.imag))
