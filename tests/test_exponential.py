"""The numpy matrix exponential against scipy's expm and against the eigen-decomposition."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

from smallpert.analysis.aircraft import load_aircraft
from smallpert.analysis.linear.exponential import matrix_exponential
from smallpert.analysis.linear.statespace import lateral_model, longitudinal_model


@pytest.mark.parametrize("scale", [1e-6, 0.1, 1.0, 5.0, 30.0])
def test_agrees_with_scipy_expm(scale):
    # scipy's expm is the same family (scaling and squaring, Padé; Al-Mohy & Higham 2009,
    # which may pick a lower degree): the two differ by rounding only. 1e-12 relative to
    # ||e^A||: a few hundred ulps, what squaring up to 2^4 times amplifies (a step response
    # needs ||Ã·Δt|| < 1; at ||A|| ~ 400 e^A reaches 1e80 and its own conditioning rules).
    rng = np.random.default_rng(11)
    for _ in range(10):
        a = scale * rng.standard_normal((6, 6)) / 6
        ours, theirs = matrix_exponential(a), scipy.linalg.expm(a)
        assert np.max(np.abs(ours - theirs)) <= 1e-12 * np.max(np.abs(theirs))


def test_agrees_with_the_eigen_decomposition_of_a_flight_model():
    # Third route: e^(Ã t) = V·diag(e^(λt))·V⁻¹ for the diagonalizable Ã of F-104A FC1,
    # and e^(Ã t)·e^(−Ã t) = I; t = 2 s spans the short period and the roll mode.
    condition = load_aircraft("f104a").condition()
    for model in (longitudinal_model(condition), lateral_model(condition)):
        a = model.state_matrix() * 2.0
        values, vectors = np.linalg.eig(a)
        reference = (vectors @ np.diag(np.exp(values)) @ np.linalg.inv(vectors)).real
        ours = matrix_exponential(a)
        assert np.max(np.abs(ours - reference)) <= 1e-10 * np.max(np.abs(reference))
        np.testing.assert_allclose(ours @ matrix_exponential(-a), np.eye(a.shape[0]),
                                   atol=1e-12)


def test_zero_and_nilpotent():
    np.testing.assert_allclose(matrix_exponential(np.zeros((3, 3))), np.eye(3), rtol=0,
                               atol=1e-15)
    # e^N for nilpotent N = [[0, t], [0, 0]] is exactly [[1, t], [0, 1]]: the series stops.
    np.testing.assert_allclose(matrix_exponential([[0.0, 50.0], [0.0, 0.0]]),
                               [[1.0, 50.0], [0.0, 1.0]], rtol=1e-14)
