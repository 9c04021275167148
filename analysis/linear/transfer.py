"""Factored transfer functions of an implicit linear model, computed soundly, and checked.

For a channel of M·ẋ = A·x + B·u, y = C·x + D·u, poles are the roots of det(sM − A), the
eigenvalues of M⁻¹A; zeros are the finite transmission zeros, the eigenvalues of the zero
dynamics (the finite generalized eigenvalues of the Rosenbrock system matrix
[[A, B], [C, D]] − s·[[M, 0], [0, 0]], Emami-Naeini & Van Dooren, Automatica 18, 1982,
found without the pencil: :func:`transmission_zeros`); the gain is the first non-zero
Markov parameter. Neither poles nor zeros come from the roots of ``ss2tf`` polynomial
coefficients, whose near-zero leading terms produce spurious large zeros. numpy only: the
path of ``smallpert analyze`` does not import scipy. The result is a
:class:`~smallpert.analysis.linear.factored.FactoredTransferFunction`, checked against the
pencil and the state space by :func:`check_channel`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from smallpert.analysis.linear.exact import exact_response
from smallpert.analysis.linear.factored import FactoredTransferFunction, factors_from_roots

if TYPE_CHECKING:
    from smallpert.analysis.linear.statespace import LinearModel

__all__ = ["Check", "balancing_scale", "check_channel", "check_frequencies",
           "check_transfer_function", "factor_channel", "implicit_poles", "markov_parameters",
           "pencil_root_error", "prune_idle_integrators",
           "relative_degree", "state_space_response", "to_control", "transfer_function",
           "transmission_zeros"]

FloatArray = npt.NDArray[np.float64]
ComplexArray = npt.NDArray[np.complex128]

# A zero closer than this (relative to the largest |eigenvalue|, floor 1) to a pole cancels it.
CANCEL_TOLERANCE = 1e-8
# Markov parameters below this fraction of ||c||·||Ã||^(k-1)·||b̃|| count as zero.
MARKOV_TOLERANCE = 1e-10


def implicit_poles(M: FloatArray, A: FloatArray) -> ComplexArray:
    """Return the poles of M·ẋ = A·x: the eigenvalues of M⁻¹A (the roots of det(sM − A)).

    The mass matrix of a small-perturbation model is well conditioned (the identity plus
    the Ẇ-derivative terms), so M⁻¹A loses nothing; LAPACK's ``geev`` balances it first.
    :func:`check_channel` checks each pole against the pencil itself.

    Parameters
    ----------
    M, A : (n, n) ndarray
        Mass and state matrices of M·ẋ = A·x + b·u (M invertible).

    Examples
    --------
    >>> implicit_poles(np.diag([1.0, 2.0]), np.diag([-1.0, -4.0])).real
    array([-1., -2.])
    """
    return np.asarray(np.linalg.eigvals(np.linalg.solve(M, A)), dtype=complex)


def balancing_scale(matrix: npt.ArrayLike) -> FloatArray:
    """Return the diagonal D (powers of two) that balances ``matrix`` as D⁻¹·matrix·D.

    The iteration of Parlett and Reinsch (Numer. Math. 13, 1969), as LAPACK's ``gebal``
    without permutations: each state is scaled by a power of two until the norms of its
    row and column, off the diagonal, are within a factor of two. Exact in floating point.

    Parameters
    ----------
    matrix : (n, n) ndarray
        The matrix to balance.

    Examples
    --------
    >>> balancing_scale(np.array([[1.0, 1024.0], [1.0 / 1024.0, 1.0]])).tolist()
    [1024.0, 1.0]
    """
    a = np.array(matrix, dtype=float)
    n = a.shape[0]
    scale = np.ones(n)
    converged = False
    while not converged:
        converged = True
        for i in range(n):
            column = float(np.sum(np.abs(a[:, i]))) - abs(a[i, i])
            row = float(np.sum(np.abs(a[i, :]))) - abs(a[i, i])
            if column == 0.0 or row == 0.0:
                continue
            factor, total = 1.0, column + row
            while column < row / 2.0:
                column, row, factor = column * 2.0, row / 2.0, factor * 2.0
            while column >= row * 2.0:
                column, row, factor = column / 2.0, row * 2.0, factor / 2.0
            if column + row < 0.95 * total:
                converged = False
                scale[i] *= factor
                a[:, i] *= factor
                a[i, :] /= factor
    return scale


def markov_parameters(
    M: FloatArray, A: FloatArray, b: FloatArray, c: FloatArray, d: float
) -> FloatArray:
    """Return h_0 = d and h_k = c·Ã^(k−1)·b̃ (k = 1..n), Ã = M⁻¹A, b̃ = M⁻¹b.

    Parameters
    ----------
    M, A : (n, n) ndarray
        Mass and state matrices of M·ẋ = A·x + b·u (M invertible).
    b : (n,) ndarray
        Input column of the channel (implicit form, before M⁻¹).
    c : (n,) ndarray
        Output row of the channel.
    d : float
        Direct feedthrough.

    Examples
    --------
    >>> markov_parameters(np.eye(1), -np.eye(1), np.ones(1), np.ones(1), 0.0)
    array([0., 1.])
    """
    a_tilde = np.linalg.solve(M, A)
    vector = np.linalg.solve(M, b)
    h = [float(d)]
    for _ in range(A.shape[0]):
        h.append(float(c @ vector))
        vector = a_tilde @ vector
    return np.array(h)


def relative_degree(
    M: FloatArray, A: FloatArray, b: FloatArray, c: FloatArray, d: float
) -> tuple[int | None, float]:
    """Return (r, K): the index of the first non-zero Markov parameter and its value.

    ``r`` is None when every Markov parameter vanishes (G ≡ 0).

    Parameters
    ----------
    M, A : (n, n) ndarray
        Mass and state matrices of M·ẋ = A·x + b·u (M invertible).
    b : (n,) ndarray
        Input column of the channel (implicit form, before M⁻¹).
    c : (n,) ndarray
        Output row of the channel.
    d : float
        Direct feedthrough.

    Examples
    --------
    >>> relative_degree(np.eye(2), np.array([[0., 1.], [-1., -1.]]),
    ...                 np.array([0., 1.]), np.array([1., 0.]), 0.0)[0]
    2
    """
    h = markov_parameters(M, A, b, c, d)
    if h[0] != 0.0:
        return 0, float(h[0])
    a_norm = np.linalg.norm(np.linalg.solve(M, A), 2)
    scale = np.linalg.norm(c) * np.linalg.norm(np.linalg.solve(M, b))
    for k in range(1, len(h)):
        if abs(h[k]) > MARKOV_TOLERANCE * scale * max(np.float64(1.0), a_norm) ** (k - 1):
            return k, float(h[k])
    return None, 0.0


def transmission_zeros(
    M: FloatArray, A: FloatArray, b: FloatArray, c: FloatArray, d: float
) -> ComplexArray:
    """Return the finite transmission zeros of a SISO channel of M·ẋ = A·x + b·u, y = c·x + d·u.

    The zeros are the eigenvalues of the zero dynamics: the motion that keeps y ≡ 0. With
    Ã = M⁻¹A, b̃ = M⁻¹b and relative degree r (first non-zero Markov parameter
    h_r = c·Ã^(r−1)·b̃), the input u = −c·Ã^r·x / h_r holds y^(r) = 0, and on the subspace
    where y, ẏ, …, y^(r−1) vanish (the null space of c, c·Ã, …, c·Ã^(r−1)) the closed loop
    Ã − b̃·c·Ã^r / h_r moves with exactly the n − r zeros (Isidori, *Nonlinear Control
    Systems*, 3rd ed., 1995, §4.3; for d ≠ 0, r = 0 and the loop is Ã − b̃·c / d). These are
    the finite generalized eigenvalues of the Rosenbrock pencil, found without it, so no
    infinite eigenvalue can leak in as a huge "zero"; the tests compare the two.

    Parameters
    ----------
    M, A : (n, n) ndarray
        Mass and state matrices of M·ẋ = A·x + b·u (M invertible).
    b : (n,) ndarray
        Input column of the channel (implicit form, before M⁻¹).
    c : (n,) ndarray
        Output row of the channel.
    d : float
        Direct feedthrough.

    Examples
    --------
    >>> A = np.array([[0., 1.], [-2., -3.]]); b = np.array([0., 1.])
    >>> transmission_zeros(np.eye(2), A, b, np.array([1., 1.]), 0.0).real
    array([-1.])
    """
    n = A.shape[0]
    r, _ = relative_degree(M, A, b, c, d)
    if r is None:
        return np.zeros(0, dtype=complex)
    # Zeros are invariant under input/output scaling and state similarity; scaling b and c
    # to unit norm and balancing the states (exact powers of two) keeps a thrust channel
    # (b ~ 1e-4) beside U0 ~ 300 ft/s from losing digits.
    b_norm, c_norm = np.linalg.norm(b), np.linalg.norm(c)
    a_tilde = np.linalg.solve(M, A)
    b_tilde = np.linalg.solve(M, b) / b_norm
    state_scale = balancing_scale(a_tilde)
    a_tilde = a_tilde * state_scale[np.newaxis, :] / state_scale[:, np.newaxis]
    b_tilde, c = b_tilde / state_scale, c / c_norm * state_scale
    if r == 0:
        closed = a_tilde - np.outer(b_tilde, c) / (float(d) / (b_norm * c_norm))
        return _conjugate_clean(np.linalg.eigvals(closed))
    if r == n:
        return np.zeros(0, dtype=complex)
    rows = [c]
    for _ in range(r):
        rows.append(rows[-1] @ a_tilde)
    h_r = float(rows[r - 1] @ b_tilde)
    closed = a_tilde - np.outer(b_tilde, rows[r]) / h_r
    # Orthonormal basis of the null space of the r output-derivative rows (Householder QR
    # of their transposes: their very different sizes do not matter to it).
    derivative_rows = np.array([row / np.linalg.norm(row) for row in rows[:r]])
    q, _ = np.linalg.qr(derivative_rows.T, mode="complete")
    basis = q[:, r:]
    return _conjugate_clean(np.linalg.eigvals(basis.T @ closed @ basis))


def _conjugate_clean(roots: ComplexArray) -> ComplexArray:
    """Make nearly real roots exactly real (they come from a real pencil)."""
    roots = np.asarray(roots, dtype=complex).copy()
    for i, z in enumerate(roots):
        if abs(z.imag) <= 1e-12 * max(1.0, abs(z)):
            roots[i] = z.real
    return roots


def factor_channel(
    M: FloatArray,
    A: FloatArray,
    b: FloatArray,
    c: FloatArray,
    d: float,
    *,
    input_name: str = "u",
    output_name: str = "y",
    input_unit: str = "",
    output_unit: str = "",
) -> FactoredTransferFunction:
    """Return the factored transfer function of one channel of an implicit model.

    Parameters
    ----------
    M, A : (n, n) ndarray
        Mass and state matrices of M·ẋ = A·x + b·u (M invertible).
    b : (n,) ndarray
        Input column of the channel (implicit form, before M⁻¹).
    c : (n,) ndarray
        Output row of the channel.
    d : float
        Direct feedthrough.
    input_name, output_name : str
        Signal names carried by the result.
    input_unit, output_unit : str
        Units of the signals, carried by the result.

    Examples
    --------
    >>> A = np.array([[0., 1.], [-4., -2.]]); b = np.array([0., 1.])
    >>> g = factor_channel(np.eye(2), A, b, np.array([1., 0.]), 0.0)
    >>> g.gain, round(g.poles[0].natural_frequency, 12), round(g.poles[0].damping_ratio, 12)
    (1.0, 2.0, 0.5)
    """
    poles = implicit_poles(M, A)
    scale = float(np.max(np.abs(poles))) if poles.size else 1.0
    _, gain = relative_degree(M, A, b, c, d)
    zeros = transmission_zeros(M, A, b, c, d) if gain != 0.0 else np.zeros(0, complex)
    remaining_poles = list(poles)
    kept_zeros, cancelled = [], []
    tolerance = CANCEL_TOLERANCE * max(1.0, scale)
    for z in zeros:
        distances = [abs(z - p) for p in remaining_poles]
        if distances and min(distances) <= tolerance:
            cancelled.append(complex(remaining_poles.pop(int(np.argmin(distances)))))
        else:
            kept_zeros.append(z)
    return FactoredTransferFunction(
        input=input_name,
        output=output_name,
        gain=float(gain),
        zeros=factors_from_roots(np.array(kept_zeros, dtype=complex), scale),
        poles=factors_from_roots(np.array(remaining_poles, dtype=complex), scale),
        cancelled=tuple(cancelled),
        input_unit=input_unit,
        output_unit=output_unit,
        all_poles=tuple(complex(p) for p in poles),
    )


def pencil_root_error(M: FloatArray, A: FloatArray, roots: ComplexArray) -> float:
    """Return how far ``roots`` are from being the n roots of det(sM − A), relative.

    Two measures, the larger returned (``inf`` when there are not n roots): the relative
    backward error of each root p, σ_min(pM − A) / (|p|·‖M‖ + ‖A‖), zero exactly when
    pM − A is singular (Higham & Higham, BIT 38, 1998), computed from the singular values of
    the pencil, not by an eigen-solver; and the error of their sum against trace(M⁻¹A),
    relative to Σ|p| (floor 1), which a lost or doubled root fails.

    Parameters
    ----------
    M, A : (n, n) ndarray
        Mass and state matrices of M·ẋ = A·x (M invertible).
    roots : complex ndarray
        The claimed poles.

    Examples
    --------
    >>> A = np.array([[0., 1.], [-4., -2.]])
    >>> float(pencil_root_error(np.eye(2), A, np.roots([1.0, 2.0, 4.0]))) < 1e-15
    True
    >>> float(pencil_root_error(np.eye(2), A, np.array([-1.0 + 1.7j, -1.0 - 1.7j]))) > 1e-3
    True
    """
    roots = np.asarray(roots, dtype=complex)
    if roots.size != A.shape[0]:
        return math.inf
    norm_m, norm_a = np.linalg.norm(M, 2), np.linalg.norm(A, 2)
    pencils = roots[:, np.newaxis, np.newaxis] * M - A
    smallest = np.linalg.svd(pencils, compute_uv=False)[:, -1]
    scale = np.abs(roots) * norm_m + norm_a
    with np.errstate(divide="ignore", invalid="ignore"):
        # a zero scale (A = 0 and p = 0) leaves the pencil zero: singular, no error
        backward = np.where(smallest == 0.0, 0.0, smallest / scale)
    trace = np.trace(np.linalg.solve(M, A))
    trace_error = abs(complex(np.sum(roots)) - trace) / max(1.0, float(np.sum(np.abs(roots))))
    return float(max(float(np.max(backward, initial=0.0)), trace_error))


@dataclass(frozen=True)
class Check:
    """One consistency check: what was compared, the worst discrepancy and its tolerance."""

    name: str
    passed: bool
    error: float | None
    tolerance: float
    detail: str = ""

    def to_dict(self) -> dict:
        """Return a JSON-ready dict."""
        return {"name": self.name, "passed": bool(self.passed), "error": self.error,
                "tolerance": self.tolerance, "detail": self.detail}


def check_channel(
    tf: FactoredTransferFunction,
    M: FloatArray,
    A: FloatArray,
    b: FloatArray,
    c: FloatArray,
    d: float,
    *,
    frequency_tolerance: float = 1e-9,
) -> tuple[Check, ...]:
    """Run the three consistency checks of a factored transfer function against its model.

    1. the poles (uncancelled plus cancelled) are the n roots of det(sM − A)
       (:func:`pencil_root_error`: the pencil itself, by singular values, not an eigen-solver);
    2. the DC gain equals −c·A⁻¹·b + d where it is finite and A is invertible;
    3. G(jω) from the factors equals c·(jωM − A)⁻¹·b + d to ``frequency_tolerance`` relative.

    Parameters
    ----------
    tf : FactoredTransferFunction
        The factored form of the channel.
    M, A : (n, n) ndarray
        Mass and state matrices of M·ẋ = A·x + b·u (M invertible).
    b : (n,) ndarray
        Input column of the channel (implicit form, before M⁻¹).
    c : (n,) ndarray
        Output row of the channel.
    d : float
        Direct feedthrough.
    frequency_tolerance : float, default 1e-9
        Relative tolerance of the frequency-response check.

    Examples
    --------
    >>> A = np.array([[0., 1.], [-4., -2.]]); b = np.array([0., 1.]); c = np.array([1., 0.])
    >>> all(k.passed for k in check_channel(factor_channel(np.eye(2), A, b, c, 0.0),
    ...                                       np.eye(2), A, b, c, 0.0))
    True
    """
    tf_poles = np.concatenate([tf.pole_roots(), np.array(tf.cancelled, dtype=complex)])
    pole_error = pencil_root_error(M, A, tf_poles)
    checks = [Check("poles are the roots of det(sM - A)", pole_error <= 1e-9, pole_error, 1e-9,
                    "largest relative backward error sigma_min(pM - A) / (|p| ||M|| + ||A||) "
                    "of a pole, and of their sum against trace(M^-1 A)")]

    omega = check_frequencies(tf_poles)
    direct, precise = state_space_response(M, A, b, c, d, omega)
    factored_dc = tf.dc_gain()
    if not math.isfinite(factored_dc):
        checks.append(Check("DC gain = -C A^-1 B + D", True, None, 1e-9,
                            "not applicable: pole at the origin (DC gain infinite)"))
    elif np.linalg.cond(A) > 1e12:
        checks.append(Check("DC gain = -C A^-1 B + D", True, None, 1e-9,
                            "not applicable: A is singular (integrator state cancelled)"))
    else:
        x_dc = np.linalg.solve(A, b)
        state_space_dc = float(-c @ x_dc + d)
        # Rounding in c·x is relative to Σ|c_i x_i| (α = (U0 w − W0 u)/V² nearly cancels for
        # thrust); a zero at the origin makes the factored DC gain exactly 0, and the state
        # space then gives rounding noise, judged against the size of G(jω) over the band.
        reference = (max(abs(state_space_dc), float(np.abs(c) @ np.abs(x_dc)))
                     if factored_dc != 0.0 else float(np.max(np.abs(direct))))
        error = abs(factored_dc - state_space_dc) / max(reference, 1e-300)
        checks.append(Check("DC gain = -C A^-1 B + D", error <= 1e-9, error, 1e-9,
                            f"factored {factored_dc:.10g}, state space {state_space_dc:.10g}"))

    factored = tf.frequency_response(omega)
    worst = float(np.max(np.abs(factored - direct) / np.maximum(np.abs(direct), 1e-300)))
    if tf.gain == 0.0:
        worst = float(np.max(np.abs(direct)))
    checks.append(Check("factored G(jw) = C (jwM - A)^-1 B + D", worst <= frequency_tolerance,
                        worst, frequency_tolerance,
                        f"largest relative difference at {omega.size} frequencies "
                        f"{omega[0]:.3g}..{omega[-1]:.3g} rad/s"
                        + (f"; {precise} of them evaluated in exact arithmetic "
                           "(jwM - A ill-conditioned there)" if precise else "")))
    return tuple(checks)


#: Beyond this, ε·cond(jωM − A) (double precision), a direct solve cannot be trusted to the
#: frequency-response check's 1e-9; those frequencies are evaluated exactly instead
#: (:mod:`smallpert.analysis.linear.exact`).
ILL_CONDITIONED = 1e-11


def state_space_response(M: FloatArray, A: FloatArray, b: FloatArray, c: FloatArray,
                         d: float, omega: FloatArray) -> tuple[ComplexArray, int]:
    """c·(jωM − A)⁻¹·b + d at each ω, accurate to rounding; and how many needed exactness.

    Where jωM − A is ill-conditioned (a double integrator at low frequency, as in the
    cross-track position y_E), the double-precision solve loses digits that the factored
    form keeps: the reference is then computed exactly (Python integers, rounded once at
    the end: :func:`~smallpert.analysis.linear.exact.exact_response`), so that the check
    compares with the true value instead of being loosened.

    Parameters
    ----------
    M, A : (n, n) ndarray
        Mass and state matrices of M·ẋ = A·x + b·u (M invertible).
    b : (n,) ndarray
        Input column of the channel (implicit form, before M⁻¹).
    c : (n,) ndarray
        Output row of the channel.
    d : float
        Direct feedthrough.
    omega : ndarray
        Angular frequencies, rad/s.

    Examples
    --------
    >>> A = np.array([[0.0, 1.0], [0.0, 0.0]])  # a double integrator
    >>> G, precise = state_space_response(np.eye(2), A, np.array([0.0, 1.0]),
    ...                                   np.array([1.0, 0.0]), 0.0, np.array([1e-6, 1.0]))
    >>> [f"{g:.12g}" for g in G.real], precise  # 1/(jw)^2 = -1/w^2
    (['-1e+12', '-1'], 1)
    """
    eps = np.finfo(float).eps
    values = np.empty(omega.size, dtype=complex)
    # Every frequency at once (one LAPACK call per matrix either way, the same numbers).
    K = (1j * np.asarray(omega, dtype=float))[:, np.newaxis, np.newaxis] * M - A
    trusted = eps * np.linalg.cond(K) <= ILL_CONDITIONED
    solved = np.linalg.solve(K[trusted], np.broadcast_to(b[:, np.newaxis],
                                                         (int(trusted.sum()), b.size, 1)))
    for k, x in zip(np.flatnonzero(trusted), solved[:, :, 0]):
        values[k] = c @ x + d
    untrusted = np.flatnonzero(~trusted)
    for k in untrusted:
        values[k] = exact_response(K[k], b, c, d)
    return values, int(untrusted.size)


def check_frequencies(poles: ComplexArray, count: int = 41) -> FloatArray:
    """Return sample frequencies (rad/s) spanning a decade either side of the poles.

    Parameters
    ----------
    poles : complex ndarray
        Poles of the transfer function (1/s).
    count : int, default 41
        Number of frequencies, logarithmically spaced.

    Examples
    --------
    >>> check_frequencies(np.array([-1.0, -10.0]), 3).round(3)
    array([  0.1  ,   3.162, 100.   ])
    """
    magnitudes = np.abs(poles[np.abs(poles) > 0]) if poles.size else np.array([1.0])
    low = float(np.min(magnitudes)) / 10 if magnitudes.size else 0.1
    high = float(np.max(magnitudes)) * 10 if magnitudes.size else 10.0
    return np.logspace(np.log10(low), np.log10(high), count)


def prune_idle_integrators(M: FloatArray, A: FloatArray, b: FloatArray, c: FloatArray
                           ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Drop states that drive nothing and are not observed (e.g. y_E for a ψ output).

    A state j whose column of A is zero, whose ẋ_j appears in no other equation and which
    the output does not read is unobservable; removing its row and column is exact, where
    cancelling its origin pole against a computed zero would leave a ~1e-13 residue.

    Parameters
    ----------
    M, A : (n, n) ndarray
        Mass and state matrices of M·ẋ = A·x + b·u (M invertible).
    b : (n,) ndarray
        Input column of the channel (implicit form, before M⁻¹).
    c : (n,) ndarray
        Output row of the channel.

    Examples
    --------
    >>> A = np.array([[-1.0, 0.0], [1.0, 0.0]])
    >>> prune_idle_integrators(np.eye(2), A, np.array([1.0, 0.0]), np.array([1.0, 0.0]))[1]
    array([[-1.]])
    """
    keep = list(range(A.shape[0]))
    changed = True
    while changed:
        changed = False
        for j in keep:
            others = [i for i in keep if i != j]
            if (c[j] == 0.0 and not np.any(A[np.ix_(keep, [j])])
                    and not np.any(M[np.ix_(others, [j])])):
                keep.remove(j)
                changed = True
                break
    index = np.ix_(keep, keep)
    return M[index], A[index], b[keep], c[keep]


def transfer_function(model: LinearModel, input_name: str, output_name: str
                      ) -> FactoredTransferFunction:
    """Return the factored transfer function output/input of a :class:`LinearModel`.

    Parameters
    ----------
    model : LinearModel
        The implicit model M·ẋ = A·x + B·u, y = C·x + D·u.
    input_name : str
        Input of the channel (one of ``model.inputs``).
    output_name : str
        Output of the channel (one of ``model.outputs``).

    Examples
    --------
    >>> from smallpert.analysis.aircraft import load_aircraft
    >>> from smallpert.analysis.linear.statespace import longitudinal_model
    >>> g = transfer_function(longitudinal_model(load_aircraft("f104a").condition()),
    ...                       "delta_e", "theta")
    >>> [f.kind for f in g.poles]
    ['quadratic', 'quadratic']
    """
    b, c, d = model.channel(input_name, output_name)
    M, A, b, c = prune_idle_integrators(model.M, model.A, b, c)
    return factor_channel(M, A, b, c, d, input_name=input_name,
                          output_name=output_name, input_unit=model.units.get(input_name, ""),
                          output_unit=model.units.get(output_name, ""))


def check_transfer_function(model: LinearModel, tf: FactoredTransferFunction
                            ) -> tuple[Check, ...]:
    """Run :func:`check_channel` for a transfer function of ``model`` (idle states pruned).

    Parameters
    ----------
    model : LinearModel
        The implicit model M·ẋ = A·x + B·u, y = C·x + D·u.
    tf : FactoredTransferFunction
        A transfer function of ``model`` (:func:`transfer_function`).

    Examples
    --------
    >>> from smallpert.analysis.aircraft import load_aircraft
    >>> from smallpert.analysis.linear.statespace import lateral_model
    >>> m = lateral_model(load_aircraft("f104a").condition())
    >>> all(k.passed for k in check_transfer_function(m, transfer_function(m, "delta_a", "phi")))
    True
    """
    b, c, d = model.channel(tf.input, tf.output)
    M, A, b, c = prune_idle_integrators(model.M, model.A, b, c)
    return check_channel(tf, M, A, b, c, d)


def to_control(tf: FactoredTransferFunction) -> Any:
    """Return a python-control ``TransferFunction`` with the signal names of ``tf``.

    Parameters
    ----------
    tf : FactoredTransferFunction
        The factored transfer function.

    Examples
    --------
    >>> from smallpert.analysis.linear.factored import Factor
    >>> g = FactoredTransferFunction("u", "y", 2.0, (), (Factor("real", 1.0),))
    >>> to_control(g).output_labels
    ['y']
    """
    import control

    return control.tf(tf.numerator(), tf.denominator(), inputs=[tf.input], outputs=[tf.output])
