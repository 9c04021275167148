"""The loops' own linear algebra against python-control's, on every designed FC1 loop.

The command designs and evaluates its loops without importing python-control
(smallpert.analysis.closed_loop.system); python-control, on the same matrices, is the second
route to every figure that used to come from it: the margins' crossings, the plant zeros,
the LQR gain, the transfer polynomials and the step responses of the figures.
"""

from __future__ import annotations

import subprocess
import sys
import warnings

import control as ct
import numpy as np
import pytest
from control_fixtures import fc1_loops, fc1_models

from smallpert.analysis.aircraft import load_aircraft
from smallpert.analysis.closed_loop.evaluation import LOOP_NAMES
from smallpert.analysis.closed_loop.lqr import LQR_SETS, design_lqr, design_model
from smallpert.analysis.closed_loop.metrics import crossing_frequencies
from smallpert.analysis.closed_loop.modal import transfer_polynomials
from smallpert.analysis.closed_loop.system import (
    NamedSystem,
    from_linear_model,
    named_system,
    summing_junction,
    to_control,
)
from smallpert.analysis.linear.statespace import (
    lateral_model,
    lateral_statespace,
    longitudinal_model,
    longitudinal_statespace,
)


def _loop_gains() -> list[tuple[str, str]]:
    return [(name, point) for name in LOOP_NAMES for point in fc1_loops()[name].opened]


@pytest.mark.parametrize("name", LOOP_NAMES)
def test_crossings_are_python_controls_stability_margins(name):
    # The same polynomial method, step for step: python-control's gains, phase margins and
    # crossover frequencies (returnall=True) to the last bit but for the roots' rounding
    # (1e-12 relative: numpy.roots on the same coefficients gives the same roots; a wrong
    # crossing or a lost one is an O(1) difference or a different count).
    for g in fc1_loops()[name].opened.values():
        ours = crossing_frequencies(-g)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            gm, pm, _, w_pc, w_gc, _ = ct.stability_margins(to_control(-g), returnall=True)
        for mine, theirs in zip(ours, (gm, pm, w_pc, w_gc), strict=True):
            theirs = np.atleast_1d(np.asarray(theirs, dtype=float))
            assert mine.shape == theirs.shape
            np.testing.assert_allclose(mine, theirs, rtol=1e-12, atol=0.0)


def test_margins_of_a_textbook_loop():
    # L = 4/(s + 1)³: the phase is −180° at ω = √3, where |L| = 4/8, so GM = 2 (6.02 dB);
    # |L| = 1 at ω = √(4^(2/3) − 1) (hand computation).
    a = [[-1.0, 1.0, 0.0], [0.0, -1.0, 1.0], [0.0, 0.0, -1.0]]
    loop = NamedSystem(a, [[0.0], [0.0], [4.0]], [[1.0, 0.0, 0.0]], 0, inputs=["u"],
                       outputs=["y"])
    gm, pm, w_pc, w_gc = crossing_frequencies(loop)
    assert gm.tolist() == pytest.approx([2.0], rel=1e-12)
    assert w_pc.tolist() == pytest.approx([3.0 ** 0.5], rel=1e-12)
    w = (4.0 ** (2.0 / 3.0) - 1.0) ** 0.5
    assert w_gc.tolist() == pytest.approx([w], rel=1e-12)
    assert pm.tolist() == pytest.approx([180.0 - 3.0 * np.degrees(np.arctan(w))], rel=1e-12)


def test_transfer_polynomials_are_scipys_ss2tf():
    # A two-input plant's every input/output pair: numerator and denominator as
    # scipy.signal.ss2tf gives them (the same operations: equal to rounding, 1e-12).
    import scipy.signal

    plant = fc1_models()["lateral"]
    for j in range(plant.ninputs):
        num, den = scipy.signal.ss2tf(plant.A, plant.B, plant.C, plant.D, input=j)
        for i in range(plant.noutputs):
            ours = transfer_polynomials(plant.A, plant.B[:, j], plant.C[i], plant.D[i, j])
            np.testing.assert_allclose(ours[0], num[i], rtol=1e-12, atol=1e-12)
            np.testing.assert_allclose(ours[1], den, rtol=1e-12, atol=0.0)


@pytest.mark.parametrize("path", [("phi", "delta_r"), ("psi", "delta_a"), ("theta", "delta_T"),
                                  ("theta", "delta_e"), ("alpha", "delta_e")])
def test_plant_zeros_are_python_controls_less_its_spurious_huge_ones(path):
    # The report's right-half-plane plant zeros come from the zero dynamics
    # (linear.transfer.transmission_zeros); the second route is python-control's QZ on the
    # Rosenbrock pencil of the same full plant path. QZ can leave an infinite eigenvalue as
    # a huge finite "zero" (3e17 on φ/δr): every zero of ours is one of theirs (1e-9
    # relative to it), there are n − r of them, and every one of theirs left over is beyond
    # 1e8 (the F-104A's largest true zero is below 1e2).
    from smallpert.analysis.linear.transfer import relative_degree, transmission_zeros

    output, given = path
    model = "longitudinal" if given in ("delta_e", "delta_T") else "lateral"
    sub = named_system(fc1_models()[model])[output, given]
    n = sub.nstates
    b, c, d = sub.B[:, 0], sub.C[0], float(sub.D[0, 0])
    ours = transmission_zeros(np.eye(n), sub.A, b, c, d)
    r, _ = relative_degree(np.eye(n), sub.A, b, c, d)
    assert ours.size == n - r
    left = list(np.atleast_1d(ct.zeros(fc1_models()[model][output, given])))
    for z in ours:
        distances = [abs(z - t) for t in left]
        k = int(np.argmin(distances))
        assert distances[k] <= 1e-9 * max(1.0, abs(z)), (z, left[k])
        left.pop(k)
    assert all(abs(t) > 1e8 for t in left), left
    assert np.max(np.abs(ours), initial=0.0) < 1e2


@pytest.mark.parametrize("lqr_set", LQR_SETS, ids=lambda s: s.name)
def test_lqr_gain_is_python_controls(lqr_set):
    # The Riccati equation solved by scipy.linalg here and by control.lqr: the same K
    # (1e-9 relative; both solve it with the same routine, a different weight or a
    # transposed gain is an O(1) difference).
    plant = fc1_models()[lqr_set.model]
    model = design_model(plant, lqr_set)
    q = np.diag([1.0 / lqr_set.max_state[s] ** 2 for s in model.state_labels])
    r = np.diag([1.0 / lqr_set.max_input[u] ** 2 for u in lqr_set.inputs])
    theirs, _, _ = ct.lqr(model.A, model.B, q, r)
    np.testing.assert_allclose(design_lqr(plant, lqr_set), theirs, rtol=1e-9, atol=1e-12)


def test_the_command_models_are_to_statespaces():
    # The command builds its plants without python-control: the same matrices and names
    # as linear.statespace's python-control systems (exactly: the same arithmetic).
    condition = load_aircraft("f104a").condition("FC1")
    pairs = [(from_linear_model(longitudinal_model(condition)),
              longitudinal_statespace(condition)),
             (from_linear_model(lateral_model(condition, extended=True)),
              lateral_statespace(condition, extended=True))]
    for ours, theirs in pairs:
        for m in "ABCD":
            np.testing.assert_array_equal(getattr(ours, m), getattr(theirs, m))
        assert ours.input_labels == theirs.input_labels
        assert ours.output_labels == theirs.output_labels
        assert ours.state_labels == theirs.state_labels
        assert ours.name == theirs.name


def test_indexing_dc_gain_and_summing_junction_are_python_controls():
    plant = fc1_models()["longitudinal"]
    ours = named_system(plant)["theta", "delta_e"]
    theirs = plant["theta", "delta_e"]
    np.testing.assert_array_equal(ours.B, theirs.B)
    np.testing.assert_array_equal(ours.C, theirs.C)
    assert ours.dcgain() == pytest.approx(float(theirs.dcgain()), rel=1e-12)
    junction = summing_junction(["a", "-b", "c"], "s", name="sum")
    reference = ct.summing_junction(["a", "-b", "c"], "s", name="sum")
    np.testing.assert_array_equal(junction.D, reference.D)
    assert junction.input_labels == reference.input_labels


def test_figure_responses_are_python_controls_forced_response():
    # The figures' step responses take control.forced_response's own steps (first-order
    # hold, the same block exponential and products), so the arrays are its arrays to the
    # last bit (the figures the same to the pixel); and, an independent route, the modal
    # step response of the same path (eigenvectors, no time stepping) to 1e-9 of the peak.
    from smallpert.analysis.closed_loop.modal import decompose, step_response
    from smallpert.analysis.reports.control_figures import closed_loop_response

    for name in ("theta_elevator", "phi_rudder_inner_yaw_rate", "lqr_heading"):
        loop = fc1_loops()[name]
        for case in ("command", "disturbance", "disturbance error"):
            t, y = closed_loop_response(loop, case)
            signal = f"{loop.output}_error" if case.endswith("error") else loop.output
            given = loop.disturbance if case.startswith("disturbance") else loop.command
            size = (loop.disturbance_step if case.startswith("disturbance")
                    else loop.command_step)
            path = loop.closed[signal, given]
            theirs = np.squeeze(ct.forced_response(to_control(path), timepts=t,
                                                   inputs=size * np.ones_like(t)).outputs)
            np.testing.assert_array_equal(y, theirs)
            modal = size * step_response(decompose(path.A), path.B[:, 0], path.C[0],
                                         float(path.D[0, 0]), t)
            np.testing.assert_allclose(y, modal, rtol=0.0, atol=1e-9 * np.max(np.abs(y)))


def test_the_command_imports_neither_python_control_nor_scipy_signal():
    # What the command needs of a closed loop it builds itself: a fresh interpreter that
    # runs it (text table) has not loaded python-control, scipy.signal or matplotlib.
    code = ("import sys\n"
            "from smallpert.analysis.cli import main\n"
            "status = main(['control', 'f104a', '--quiet', '--channel', 'theta_elevator'])\n"
            "print(sorted(m for m in ('control', 'scipy.signal', 'matplotlib')"
            " if m in sys.modules))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.strip().splitlines()[-1] == "[]"



def test_a_mis_shaped_matrix_is_refused_not_rearranged():
    # 3 states, 2 outputs: a 3×2 C would be read as 2×3 by a reshape, its entries scrambled.
    a = np.diag([-1.0, -2.0, -3.0])
    with pytest.raises(ValueError, match=r"C is 3×2: expected 2×3"):
        NamedSystem(a, np.ones((3, 1)), np.ones((3, 2)), 0, inputs=["u"], outputs=["y", "z"])
    with pytest.raises(ValueError, match=r"B is 1×3: expected 3×1"):
        NamedSystem(a, [1.0, 0.0, 0.0], np.eye(3)[:1], 0, inputs=["u"], outputs=["y"])
    ok = NamedSystem(a, np.ones((3, 1)), np.eye(3)[:2], [[0.0], [0.5]], inputs=["u"],
                     outputs=["y", "z"])
    assert ok.C.shape == (2, 3) and ok.D[1, 0] == 0.5
    empty = NamedSystem(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), 2.0,
                        inputs=["u"], outputs=["y"])
    assert empty.nstates == 0 and empty.D[0, 0] == 2.0
