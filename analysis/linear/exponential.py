"""The matrix exponential in numpy: scaling and squaring with the [13/13] Padé approximant.

The response of a linear model sampled at a fixed step is exact through exp(Ã·Δt) (the
discretisation of :mod:`~smallpert.analysis.linear.responses`). scipy has ``expm``, but
importing ``scipy.linalg`` costs more than every step response of a report: this is the
same algorithm, Higham's (SIAM J. Matrix Anal. Appl. 26(4), 2005, Algorithm 2.3 at degree
13), in numpy. The tests compare it with scipy's.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

__all__ = ["matrix_exponential"]

FloatArray = npt.NDArray[np.float64]

#: Coefficients b_0 … b_13 of the [13/13] Padé approximant of e^x (Higham 2005, eq. 2.12).
_PADE_13 = (64764752532480000.0, 32382376266240000.0, 7771770303897600.0,
            1187353796428800.0, 129060195264000.0, 10559470521600.0, 670442572800.0,
            33522128640.0, 1323241920.0, 40840800.0, 960960.0, 16380.0, 182.0, 1.0)
#: θ_13: below this 1-norm the degree-13 approximant is exact to double precision (Table 2.3).
_THETA_13 = 5.371920351148152


def matrix_exponential(matrix: npt.ArrayLike) -> FloatArray:
    """Return e^A of a real square matrix.

    Parameters
    ----------
    matrix : (n, n) array_like
        The matrix A.

    Examples
    --------
    >>> e = matrix_exponential([[0.0, 1.0], [-1.0, 0.0]])  # a rotation by 1 rad
    >>> bool(np.allclose(e, [[np.cos(1), np.sin(1)], [-np.sin(1), np.cos(1)]], rtol=1e-14))
    True
    """
    a = np.array(matrix, dtype=float)
    n = a.shape[0]
    norm = float(np.linalg.norm(a, 1)) if a.size else 0.0
    squarings = max(0, math.ceil(math.log2(norm / _THETA_13))) if norm > _THETA_13 else 0
    a = a / 2.0**squarings
    b = _PADE_13
    identity = np.eye(n)
    a2 = a @ a
    a4 = a2 @ a2
    a6 = a4 @ a2
    u = a @ (a6 @ (b[13] * a6 + b[11] * a4 + b[9] * a2)
             + b[7] * a6 + b[5] * a4 + b[3] * a2 + b[1] * identity)
    v = (a6 @ (b[12] * a6 + b[10] * a4 + b[8] * a2)
         + b[6] * a6 + b[4] * a4 + b[2] * a2 + b[0] * identity)
    result = np.linalg.solve(v - u, v + u)
    for _ in range(squarings):
        result = result @ result
    return result
