"""Numbers for the comparison: vectorised evaluation of sympy trees and random test points.

:func:`evaluate` walks an expression of the parser's grammar (sums, products, numeric
powers, sin, cos, tan, sqrt) over numpy arrays, one column per test point, and returns
with each value a *magnitude*, the same expression evaluated with every sum replaced by
the sum of absolute values. Two expressions agree at a point when their difference is
small against that magnitude, which makes the test immune to cancellation between large
terms (an unexpanded hand entry that is zero in exact arithmetic evaluates to round-off,
not to zero).

:func:`random_points` draws seeded, physically plausible points (Schwartz–Zippel: two
different rational-trigonometric expressions agree at random points with probability
zero): U0 in 100..900 ft/s, \\|W0\\| < 0.2·U0, θ0 in (−0.5, 0.5) rad, inertias with
Ix·Iz > Ixz², \\|Zẇ\\|, \\|Xu̇\\|, ... < 0.5 so that 1 − Zẇ stays away from zero, the other
derivatives of either sign with magnitudes 0.2..2.
"""

from __future__ import annotations

import random
from collections.abc import Mapping

import numpy as np
import numpy.typing as npt
import sympy as sp

__all__ = ["IDENTITY_TOLERANCE", "agree", "evaluate", "evaluate_all", "random_points"]

FloatArray = npt.NDArray[np.float64]

#: Relative agreement, against the magnitude, that counts as an identity at a point.
IDENTITY_TOLERANCE = 1e-9


def evaluate(expr: sp.Expr, values: Mapping[str, FloatArray | float]
             ) -> tuple[FloatArray, FloatArray]:
    """Value and magnitude of ``expr`` at the points in ``values`` (name -> array).

    Both are broadcast to the common shape of the values. Raises KeyError with the
    symbol's name when a value is missing.

    Parameters
    ----------
    expr : sympy.Expr
        An expression in the derivation's symbols.
    values : mapping of str to ndarray or float
        Points by symbol name.

    Examples
    --------
    >>> x, y = sp.symbols("x y")
    >>> value, magnitude = evaluate(x - y, {"x": np.array([3.0]), "y": np.array([3.0])})
    >>> float(value[0]), float(magnitude[0])
    (0.0, 6.0)
    """
    with np.errstate(all="ignore"):
        value, magnitude = _walk(expr, values, {})
    shape = _common_shape(values)
    return (np.broadcast_to(np.asarray(value, dtype=float), shape),
            np.broadcast_to(np.asarray(magnitude, dtype=float), shape))


def evaluate_all(exprs: list[sp.Expr], values: Mapping[str, FloatArray | float]
                 ) -> list[tuple[FloatArray, FloatArray] | None]:
    """:func:`evaluate` for many expressions sharing subexpressions; None where a value
    is missing.

    Parameters
    ----------
    exprs : list of sympy.Expr
        Expressions in the derivation's symbols.
    values : mapping of str to ndarray or float
        Points by symbol name.
    """
    memo: dict[sp.Basic, tuple[FloatArray, FloatArray]] = {}
    shape = _common_shape(values)
    out: list[tuple[FloatArray, FloatArray] | None] = []
    with np.errstate(all="ignore"):
        for expr in exprs:
            try:
                value, magnitude = _walk(expr, values, memo)
            except KeyError:
                out.append(None)
                continue
            out.append((np.broadcast_to(np.asarray(value, dtype=float), shape),
                        np.broadcast_to(np.asarray(magnitude, dtype=float), shape)))
    return out


def _common_shape(values: Mapping[str, FloatArray | float]) -> tuple[int, ...]:
    # The distinct shapes only: the points share one shape, and broadcasting each of
    # dozens of names' arrays again would cost more than the evaluation.
    return np.broadcast_shapes(*{v.shape if isinstance(v, np.ndarray) else np.shape(v)
                                 for v in values.values()})


def _walk(expr: sp.Basic, values: Mapping[str, FloatArray | float],
          memo: dict[sp.Basic, tuple[FloatArray, FloatArray]]
          ) -> tuple[FloatArray, FloatArray]:
    if expr in memo:
        return memo[expr]
    if expr.is_Symbol:
        value = np.asarray(values[expr.name], dtype=float)
        result = (value, np.abs(value))
    elif expr.is_Number or expr.is_NumberSymbol:
        number = float(expr)
        result = (np.asarray(number), np.asarray(abs(number)))
    elif expr.is_Add:
        parts = [_walk(arg, values, memo) for arg in expr.args]
        total, magnitude = parts[0]
        for part_value, part_magnitude in parts[1:]:  # broadcast scalars against columns
            total, magnitude = total + part_value, magnitude + part_magnitude
        result = (total, magnitude)
    elif expr.is_Mul:
        parts = [_walk(arg, values, memo) for arg in expr.args]
        value, magnitude = parts[0]
        for part in parts[1:]:
            value, magnitude = value * part[0], magnitude * part[1]
        result = (value, magnitude)
    elif expr.is_Pow and expr.exp.is_Number:
        base, base_magnitude = _walk(expr.base, values, memo)
        exponent = float(expr.exp)
        value = np.power(base, exponent)
        # A quotient is as accurate as its value; a positive power amplifies the terms.
        magnitude = np.power(base_magnitude if exponent > 0 else np.abs(base), exponent)
        result = (value, magnitude)
    elif isinstance(expr, (sp.sin, sp.cos, sp.tan)):
        argument, _ = _walk(expr.args[0], values, memo)
        function = {sp.sin: np.sin, sp.cos: np.cos, sp.tan: np.tan}[type(expr)]
        value = function(argument)
        result = (value, np.maximum(np.abs(value), 1.0))
    else:
        raise ValueError(f"cannot evaluate {type(expr).__name__} numerically: {expr}")
    memo[expr] = result
    return result


def agree(a: tuple[FloatArray, FloatArray], b: tuple[FloatArray, FloatArray],
          tolerance: float = IDENTITY_TOLERANCE, floor: float = 0.0) -> npt.NDArray[np.bool_]:
    """Point by point: |a − b| <= tolerance·max(magnitudes) + floor, and both finite.

    Parameters
    ----------
    a, b : tuple of ndarray
        (value, magnitude) pairs of two expressions (:func:`evaluate`).
    tolerance : float, default 1e-9
        Relative tolerance, of the larger magnitude.
    floor : float, default 0
        Absolute tolerance added.

    Examples
    --------
    >>> one = (np.array([1.0, 2.0]), np.array([1.0, 2.0]))
    >>> agree(one, (np.array([1.0 + 1e-12, 2.1]), np.array([1.0, 2.1]))).tolist()
    [True, False]
    """
    (va, ma), (vb, mb) = a, b
    with np.errstate(all="ignore"):
        scale = np.maximum(ma, mb)
        ok = np.abs(va - vb) <= tolerance * scale + floor
    return ok & np.isfinite(va) & np.isfinite(vb)


# Ranges (low, high) of magnitudes for derivatives that sit in 1 − X: kept below 0.5.
_SMALL = {"Xudot", "Xwdot", "Zudot", "Zwdot"}
_POSITIVE = {"g": (9.0, 33.0), "m": (100.0, 5000.0), "rho": (5e-4, 2.5e-3),
             "S": (100.0, 2000.0), "b": (20.0, 100.0), "cbar": (5.0, 30.0),
             "Iy": (1e3, 1e5)}


def random_points(names: set[str] | frozenset[str], count: int, seed: int = 0
                  ) -> dict[str, FloatArray]:
    """Seeded, physically plausible values of ``names`` at ``count`` points.

    Parameters
    ----------
    names : set of str
        Symbol names to give values.
    count : int
        Number of points.
    seed : int, default 0
        Seed of the generator.

    Examples
    --------
    >>> points = random_points({"U0", "W0", "Ix", "Iz", "Ixz"}, 4)
    >>> bool(np.all(np.abs(points["W0"]) < 0.2 * points["U0"]))
    True
    >>> bool(np.all(points["Ix"] * points["Iz"] > points["Ixz"] ** 2))
    True
    """
    # The standard library's generator: numpy.random would be one more import (about
    # 20 ms, a twentieth of the command), and its stream is fixed across versions.
    rng = random.Random(seed)

    def uniform(low: float, high: float) -> FloatArray:
        return np.array([rng.uniform(low, high) for _ in range(count)])

    wanted = set(names) | ({"U0"} if "W0" in names else set()) | (
        {"Ix", "Iz"} if "Ixz" in names else set())
    points: dict[str, FloatArray] = {}
    for name in sorted(wanted - {"W0", "Ixz"}):
        if name == "U0":
            points[name] = uniform(100.0, 900.0)
        elif name == "theta0":
            points[name] = uniform(-0.5, 0.5)
        elif name in ("Ix", "Iz"):
            points[name] = np.exp(uniform(np.log(1e3), np.log(1e5)))
        elif name in _POSITIVE:
            low, high = _POSITIVE[name]
            points[name] = uniform(low, high)
        else:
            high = 0.5 if name in _SMALL else 2.0
            low = 0.05 if name in _SMALL else 0.2
            signs = np.array([rng.choice((-1.0, 1.0)) for _ in range(count)])
            points[name] = signs * uniform(low, high)
    if "W0" in wanted:
        points["W0"] = uniform(-0.2, 0.2) * points["U0"]
    if "Ixz" in wanted:
        points["Ixz"] = uniform(-0.5, 0.5) * np.sqrt(points["Ix"] * points["Iz"])
    return {name: points[name] for name in sorted(points)}
