"""A value printed beside the limit it is judged against: never as the limit, nor past it.

Three or four significant figures suit a table, but a value just short of its limit rounds
onto it ("GM 6 dB < 6 dB", a Level 2 damping ratio shown as 0.35 beside the ζ ≥ 0.35 of
Level 1 that it misses). :func:`digits_beside` gives the figures a value needs so that,
printed, it stands on the same side of its limit as it does itself.

Examples
--------
>>> digits_beside(5.9996, 6.0), f"{5.9996:.{digits_beside(5.9996, 6.0)}g}"
(5, '5.9996')
>>> digits_beside(6.2, 6.0)
3
"""

from __future__ import annotations

import math

__all__ = ["digits_beside"]


def digits_beside(value: float, limit: float, digits: int = 3) -> int:
    """Significant figures to print ``value`` with: ``digits``, or more where fewer would
    print it equal to ``limit`` or on the other side of it.

    A value equal to the limit, or either of them not finite, keeps ``digits``.

    Parameters
    ----------
    value : float
        The measured value.
    limit : float
        The limit it is compared with.
    digits : int
        The figures wanted where they suffice.
    """
    if not (math.isfinite(value) and math.isfinite(limit)) or value == limit:
        return digits
    above = value > limit
    for figures in range(digits, 18):
        shown = float(f"{value:.{figures}g}")
        if shown != limit and (shown > limit) == above:
            return figures
    return 17
