"""Responses of an assembled linear system from one eigen-decomposition of its A.

With A = V·Λ·V⁻¹, every step response, frequency response and time-weighted error integral
of (A, b, c, d) is a sum over the modes with residues (c·v_k)(w_k·b): the design evaluates
thousands of candidate gains, and the report tens of responses, on one decomposition each.
Where V is ill-conditioned (a nearly defective A, or two identical actuator lags) the
decomposition is not trusted and the functions here fall back to the characteristic
polynomials, the matrix exponential and Lyapunov equations.

The step response of a stable A after a unit step: x(t) = (I − e^{At})·x_ss with
x_ss = −A⁻¹b, so y(t) = y_ss − Σ_k q_k e^{λ_k t}, q_k = (c v_k)(w_k x_ss) (Kailath,
*Linear Systems*, 1980, §2.1).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.linalg
from numpy.typing import NDArray

__all__ = ["CONDITION_LIMIT", "Modes", "decompose", "frequency_response", "modal_ise",
           "modal_response", "modal_step", "step_response", "time_weighted_ise", "transfer",
           "transfer_polynomials"]

#: Largest condition number of V for which the modal sums are trusted.
CONDITION_LIMIT = 1e8
FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]


@dataclass(frozen=True)
class Modes:
    """Eigenvalues λ, right eigenvectors V and W = V⁻¹ of a matrix A (and A itself)."""

    a: FloatArray
    eigenvalues: ComplexArray
    vectors: ComplexArray
    inverse: ComplexArray
    reliable: bool

    @functools.cached_property
    def abscissa(self) -> float:
        """Largest real part of the eigenvalues, 1/s."""
        return float(np.max(self.eigenvalues.real)) if self.eigenvalues.size else -math.inf


def decompose(a: FloatArray) -> Modes:
    """Eigen-decomposition of ``a``; ``reliable`` is False for an ill-conditioned V.

    Parameters
    ----------
    a : (n, n) ndarray
        The state matrix.

    Examples
    --------
    >>> m = decompose(np.array([[-1.0, 0.0], [1.0, -2.0]]))
    >>> sorted(m.eigenvalues.real.tolist()), m.reliable
    ([-2.0, -1.0], True)
    """
    a = np.asarray(a, dtype=float)
    if not np.isfinite(a).all():
        empty = np.full(a.shape[0], np.nan + 0j)
        return Modes(a, empty, np.eye(a.shape[0], dtype=complex),
                     np.eye(a.shape[0], dtype=complex), False)
    eigenvalues, vectors = np.linalg.eig(a)
    try:
        inverse = np.linalg.inv(vectors)
    except np.linalg.LinAlgError:
        inverse = np.full_like(vectors, np.nan)
    # 1-norm condition number (cheap; within a factor n of the 2-norm one): the largest
    # column sum of |V| times that of |V⁻¹|, as numpy.linalg.norm(·, 1) computes it
    condition = np.abs(vectors).sum(axis=0).max() * np.abs(inverse).sum(axis=0).max()
    reliable = bool(np.isfinite(condition) and condition < CONDITION_LIMIT)
    return Modes(a, eigenvalues.astype(complex, copy=False), vectors.astype(complex, copy=False),
                 inverse.astype(complex, copy=False), reliable)


def _residues(modes: Modes, b: FloatArray, c: FloatArray) -> ComplexArray:
    return (np.asarray(c, dtype=float).ravel() @ modes.vectors) * (
        modes.inverse @ np.asarray(b, dtype=float).ravel())


def modal_response(residues: ComplexArray, eigenvalues: ComplexArray, d: float,
                   w: FloatArray) -> ComplexArray:
    """G(jω) = Σ_k r_k/(jω − λ_k) + d from the residues r_k, on the frequencies ``w``.

    Parameters
    ----------
    residues : complex ndarray
        Residues r_k of G.
    eigenvalues : complex ndarray
        The poles λ_k.
    d : float
        Direct feedthrough.
    w : ndarray
        Angular frequencies, rad/s.
    """
    w = np.asarray(w, dtype=float)
    return np.asarray((residues / (1j * w[:, None] - eigenvalues)).sum(axis=1) + d)


def modal_step(y_ss: float, q: ComplexArray, eigenvalues: ComplexArray,
               t: FloatArray) -> FloatArray:
    """y(t) = y_ss − Σ_k q_k e^{λ_k t} of a real system, at the times ``t``.

    The terms of a conjugate pair are conjugate, so one of each, doubled, gives the real
    sum. An elementwise sum, not a matrix product: OpenBLAS threads a product of this
    size, which on busy cores costs a thousand times the arithmetic.

    Parameters
    ----------
    y_ss : float
        Final value of the step response.
    q : complex ndarray
        Coefficient of each mode's decaying term.
    eigenvalues : complex ndarray
        The eigenvalues λ_k (conjugate pairs complete).
    t : ndarray
        Times, s.
    """
    half = eigenvalues.imag >= 0.0
    weighted = q[half] * np.where(eigenvalues.imag[half] > 0.0, 2.0, 1.0)
    return np.asarray(y_ss - (_decays(np.asarray(t, dtype=float), eigenvalues[half])
                              * weighted).sum(axis=1).real)


def modal_ise(r: ComplexArray, eigenvalues: ComplexArray, power: int = 2) -> float:
    """∫₀^∞ tⁿ·e(t)² dt of e(t) = Σ_k r_k e^{λ_k t}: Σ_jk r_j r̄_k · n!/(−(λ_j + λ̄_k))ⁿ⁺¹.

    Parameters
    ----------
    r : complex ndarray
        Residues r_k of e(t).
    eigenvalues : complex ndarray
        The eigenvalues λ_k (stable).
    power : int, default 2
        The time weight's power n.
    """
    s = eigenvalues[:, None] + eigenvalues.conj()[None, :]
    total = (np.outer(r, r.conj()) * math.factorial(power) / (-s) ** (power + 1)).sum()
    return float(total.real)


def transfer(modes: Modes, b: FloatArray, c: FloatArray, d: float
             ) -> Callable[[FloatArray], ComplexArray]:
    """G(jω) as a function of ω (rad/s), with the residues computed once.

    Parameters
    ----------
    modes : Modes
        The eigen-decomposition of the state matrix A (:func:`decompose`).
    b : (n,) ndarray
        Input column.
    c : (n,) ndarray
        Output row.
    d : float
        Direct feedthrough.

    Examples
    --------
    >>> g = transfer(decompose(np.array([[-1.0]])), np.array([1.0]), np.array([1.0]), 0.0)
    >>> complex(g(np.array([1.0]))[0])
    (0.5-0.5j)
    """
    if not modes.reliable:
        return lambda w: frequency_response(modes, b, c, d, w)
    residues = _residues(modes, b, c)
    return lambda w: modal_response(residues, modes.eigenvalues, d, w)


def frequency_response(modes: Modes, b: FloatArray, c: FloatArray, d: float,
                       w: FloatArray) -> ComplexArray:
    """G(jω) = c(jωI − A)⁻¹b + d on the frequencies ``w`` (rad/s).

    Parameters
    ----------
    modes : Modes
        The eigen-decomposition of the state matrix A (:func:`decompose`).
    b : (n,) ndarray
        Input column.
    c : (n,) ndarray
        Output row.
    d : float
        Direct feedthrough.
    w : ndarray
        Angular frequencies, rad/s.

    Examples
    --------
    >>> m = decompose(np.array([[-1.0]]))
    >>> complex(frequency_response(m, np.array([1.0]), np.array([1.0]), 0.0,
    ...                            np.array([1.0]))[0])
    (0.5-0.5j)
    """
    w = np.asarray(w, dtype=float)
    if modes.reliable:
        return modal_response(_residues(modes, b, c), modes.eigenvalues, d, w)
    # polynomial form: the characteristic polynomials of A and A − b·c (eigenvalues, which
    # stay accurate where eigenvectors do not, e.g. two identical actuator lags)
    num, den = transfer_polynomials(modes.a, b, c, d)
    return np.asarray(np.polyval(num, 1j * w) / np.polyval(den, 1j * w))


def transfer_polynomials(a: FloatArray, b: FloatArray, c: FloatArray, d: float
                         ) -> tuple[FloatArray, FloatArray]:
    """Numerator and denominator coefficients (highest power first) of c(sI − A)⁻¹b + d.

    det(sI − A + b·c) = det(sI − A)·(1 + c(sI − A)⁻¹b) (the matrix determinant lemma), so
    the numerator is det(sI − A + b·c) + (d − 1)·det(sI − A); both determinants are
    characteristic polynomials, from eigenvalues (``numpy.poly``). The operations are those
    of ``scipy.signal.ss2tf``, which python-control uses (the tests compare).

    Parameters
    ----------
    a : (n, n) ndarray
        State matrix.
    b : (n,) ndarray
        Input column.
    c : (n,) ndarray
        Output row.
    d : float
        Direct feedthrough.

    Examples
    --------
    >>> num, den = transfer_polynomials(np.array([[-2.0]]), np.array([1.0]), np.array([3.0]),
    ...                                 1.0)   # 3/(s + 2) + 1 = (s + 5)/(s + 2)
    >>> num.tolist(), den.tolist()
    ([1.0, 5.0], [1.0, 2.0])
    """
    a = np.asarray(a, dtype=float)
    n = a.shape[0]
    if n == 0:
        return np.array([float(d)]), np.ones(1)
    b = np.asarray(b, dtype=float).reshape(n, 1)
    c = np.asarray(c, dtype=float).reshape(1, n)
    den = np.poly(a)
    return np.poly(a - b @ c) + (float(d) - 1.0) * den, den  # type: ignore[return-value]


def _decays(t: FloatArray, eigenvalues: ComplexArray) -> ComplexArray:
    """exp(λ_k·t_i), with the modes decayed below e^-200 (1e-87) set to exactly zero:
    products of such factors with small residues are subnormal numbers, which slow every
    operation on them a hundredfold, and they are below any double's resolution of y."""
    exponent = np.outer(t, eigenvalues)
    gone = exponent.real < -200.0
    if not gone.any():
        return np.exp(exponent)
    exponent[gone] = 0.0
    decays = np.exp(exponent)
    decays[gone] = 0.0
    return decays


def step_response(modes: Modes, b: FloatArray, c: FloatArray, d: float,
                  t: FloatArray) -> FloatArray:
    """y(t) after a unit step at t = 0 from rest, at the times ``t`` (s); A stable.

    Parameters
    ----------
    modes : Modes
        The eigen-decomposition of the state matrix A (:func:`decompose`).
    b : (n,) ndarray
        Input column.
    c : (n,) ndarray
        Output row.
    d : float
        Direct feedthrough.
    t : ndarray
        Times, s.

    Examples
    --------
    >>> m = decompose(np.array([[-1.0]]))
    >>> np.round(step_response(m, np.array([1.0]), np.array([1.0]), 0.0,
    ...                        np.array([0.0, np.log(2.0)])), 12).tolist()
    [0.0, 0.5]
    """
    t = np.asarray(t, dtype=float)
    a = modes.a
    x_ss = -np.linalg.solve(a, np.asarray(b, dtype=float).ravel())
    c = np.asarray(c, dtype=float).ravel()
    y_ss = float(c @ x_ss) + d
    if modes.reliable:
        return modal_step(y_ss, _residues(modes, x_ss, c), modes.eigenvalues, t)
    return np.array([y_ss - float(c @ scipy.linalg.expm(a * x) @ x_ss) for x in t])


def time_weighted_ise(a: FloatArray, b: FloatArray, c: FloatArray, d: FloatArray,
                      power: int = 2, modes: Modes | None = None) -> float:
    """Return ∫₀^∞ tⁿ·e(t)² dt for e = C·x + D·r after a unit step r (stable A, e(∞) = 0).

    With e(t) = Σ r_k e^{λ_k t} (residues r_k of −C·e^{At}·x_ss), the integral is
    Σ_jk r_j r̄_k · n!/(−(λ_j + λ̄_k))ⁿ⁺¹. Without a reliable decomposition: with
    x_ss = −A⁻¹·B, ∫ tⁿ·e^{Aᵀt}·CᵀC·e^{At} dt = n!·Pₙ₊₁, where AᵀP₁ + P₁A = −CᵀC and
    AᵀPₖ₊₁ + Pₖ₊₁A = −Pₖ.

    Parameters
    ----------
    a, b, c, d : ndarray
        State-space matrices of the error e = C·x + D·r (A stable).
    power : int, default 2
        The time weight's power n.
    modes : Modes, optional
        The eigen-decomposition of ``a``, when the caller has it already.

    Examples
    --------
    >>> import numpy as np   # e(t) = exp(−t): ∫ t²·exp(−2t) dt = 1/4
    >>> round(time_weighted_ise(np.array([[-1.0]]), np.array([[1.0]]), np.array([[-1.0]]),
    ...                         np.array([[1.0]])), 15)
    0.25
    """
    a = np.asarray(a, dtype=float)
    x_ss = -np.linalg.solve(a, np.asarray(b, dtype=float)[:, 0])
    c_row = np.asarray(c, dtype=float).reshape(1, -1)
    modes = decompose(a) if modes is None else modes
    if modes.reliable:
        return modal_ise(-_residues(modes, x_ss, c_row[0]), modes.eigenvalues, power)
    p = c_row.T @ c_row
    for _ in range(power + 1):
        p = scipy.linalg.solve_continuous_lyapunov(a.T, -p)
    return float(math.factorial(power) * (x_ss @ p @ x_ss))
