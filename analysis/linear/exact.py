"""c·(jωM − A)⁻¹·b + d solved exactly, for the frequencies where double precision fails.

Every double is a dyadic rational, so the matrix a direct solve is given has an exact
solution: the entries are scaled by one power of two to Gaussian integers (a + b·i with
integer a, b), eliminated fraction-free (Bareiss, 1968: every division is exact, the
intermediate entries are minors of the matrix and stay as short as its determinant), and
the result c·x + d is rounded once, to the nearest double of each part. It is the
correctly rounded value for the rounded matrix: no digit is lost however ill-conditioned
the matrix is, and Python's integers keep it free of any library import.

Examples
--------
>>> import numpy as np
>>> A = np.array([[0.0, 1.0], [0.0, 0.0]])  # a double integrator: 1/(jω)² at ω = 2⁻²⁰
>>> exact_response(2.0**-20 * 1j * np.eye(2) - A, np.array([0.0, 1.0]),
...                np.array([1.0, 0.0]), 0.0) == -2.0**40
True
"""

from __future__ import annotations

from fractions import Fraction
from functools import lru_cache

import numpy as np

from smallpert.analysis.linear.factored import ComplexArray, FloatArray

__all__ = ["exact_response"]

GaussianInteger = tuple[int, int]


def _scaled(values: list[float]) -> tuple[list[int], int]:
    """(integers, k) with values[i] = integers[i] / 2**k exactly (doubles are dyadic)."""
    ratios = [float(v).as_integer_ratio() for v in values]
    shift = max(denominator.bit_length() - 1 for _, denominator in ratios)
    return [numerator << (shift - (denominator.bit_length() - 1))
            for numerator, denominator in ratios], shift


def _multiply(p: GaussianInteger, q: GaussianInteger) -> GaussianInteger:
    return (p[0] * q[0] - p[1] * q[1], p[0] * q[1] + p[1] * q[0])


def _divide_exactly(p: GaussianInteger, q: GaussianInteger) -> GaussianInteger:
    """p / q for Gaussian integers where q divides p (Bareiss guarantees it)."""
    norm = q[0] * q[0] + q[1] * q[1]
    real, imaginary = p[0] * q[0] + p[1] * q[1], p[1] * q[0] - p[0] * q[1]
    return (real // norm, imaginary // norm)


def _cramer_numerators(
    rows: list[list[GaussianInteger]],
) -> tuple[list[GaussianInteger], GaussianInteger]:
    """(y, det) with x = y / det solving the augmented system ``rows`` = [K | b].

    Bareiss's fraction-free elimination with row exchanges (a zero pivot swapped for a
    row below; ``det`` is then the determinant of the exchanged rows, which is all the
    back substitution needs), then back substitution on det·x, whose entries are Gaussian
    integers by Cramer's rule.
    """
    n = len(rows)
    previous: GaussianInteger = (1, 0)
    for k in range(n):
        pivot_row = next((i for i in range(k, n) if rows[i][k] != (0, 0)), None)
        if pivot_row is None:
            raise ZeroDivisionError("the matrix is singular")
        if pivot_row != k:
            rows[k], rows[pivot_row] = rows[pivot_row], rows[k]
        pivot = rows[k][k]
        for i in range(k + 1, n):
            lead = rows[i][k]
            rows[i] = rows[i][:k + 1] + [
                _divide_exactly(_subtract(_multiply(pivot, rows[i][j]),
                                          _multiply(lead, rows[k][j])), previous)
                for j in range(k + 1, n + 1)]
        previous = pivot
    determinant = rows[n - 1][n - 1]
    y: list[GaussianInteger] = [(0, 0)] * n
    for i in reversed(range(n)):
        total = _multiply(determinant, rows[i][n])
        for j in range(i + 1, n):
            total = _subtract(total, _multiply(rows[i][j], y[j]))
        y[i] = _divide_exactly(total, rows[i][i])
    return y, determinant


def _subtract(p: GaussianInteger, q: GaussianInteger) -> GaussianInteger:
    return (p[0] - q[0], p[1] - q[1])


@lru_cache(maxsize=1024)
def _solved(n: int, matrix: bytes, column: bytes
            ) -> tuple[tuple[GaussianInteger, ...], GaussianInteger]:
    """(y, det) with K⁻¹·b = y / det exactly, K and b given by their bytes.

    Kept: the channels of one set share their frequencies, so the same K and b come back
    for every output of an input (a report's checks solve 158 distinct systems for 518
    channel-frequency pairs); each is solved once, bit for bit the same.
    """
    K = np.frombuffer(matrix, dtype=complex).reshape(n, n)
    b = np.frombuffer(column, dtype=float)
    entries, _ = _scaled([*K.real.ravel(), *K.imag.ravel(), *b])
    real, imaginary, scaled_b = entries[:n * n], entries[n * n:2 * n * n], entries[2 * n * n:]
    # K·x = b and (2^s K)·x = 2^s b have the same solution: one shift for both.
    rows = [[(real[i * n + j], imaginary[i * n + j]) for j in range(n)] + [(scaled_b[i], 0)]
            for i in range(n)]
    y, determinant = _cramer_numerators(rows)
    return tuple(y), determinant


def exact_response(K: ComplexArray, b: FloatArray, c: FloatArray, d: float) -> complex:
    """Return c·K⁻¹·b + d computed exactly, each part rounded once to the nearest double.

    Parameters
    ----------
    K : (n, n) complex ndarray
        The matrix jωM − A at one frequency (invertible).
    b : (n,) ndarray
        Input column of the channel.
    c : (n,) ndarray
        Output row of the channel.
    d : float
        Direct feedthrough.

    Examples
    --------
    >>> import numpy as np
    >>> K = np.array([[2.0 + 1.0j, 1.0], [0.0, 4.0]])
    >>> exact_response(K, np.array([1.0, 2.0]), np.array([1.0, 1.0]), 0.5)
    (1.2-0.1j)
    """
    K = np.ascontiguousarray(K, dtype=complex)
    b = np.ascontiguousarray(b, dtype=float)
    y, determinant = _solved(K.shape[0], K.tobytes(), b.tobytes())
    c_integers, c_shift = _scaled(list(np.asarray(c, float)))
    numerator = (sum(ci * yi[0] for ci, yi in zip(c_integers, y)),
                 sum(ci * yi[1] for ci, yi in zip(c_integers, y)))
    # c·x = numerator / (2^c_shift · det) = numerator·conj(det) / (2^c_shift · |det|²).
    norm = (determinant[0] ** 2 + determinant[1] ** 2) << c_shift
    conjugate = (determinant[0], -determinant[1])
    value = _multiply(numerator, conjugate)
    return complex(float(Fraction(value[0], norm) + Fraction(d)),
                   float(Fraction(value[1], norm)))
