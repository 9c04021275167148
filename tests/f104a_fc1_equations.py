"""F-104A flight condition 1 matrices typed in from the reference equations (test helper).

An independent computation for the linear-analysis tests: the body-axis small-perturbation
equations and the dimensional derivatives of Heffley & Jewell, NASA CR-2144 (1972),
Section III, as listed in the project's reference file (section "Conventions of CR-2144"
and the FC1 tables). Nothing here uses generated/ or the aircraft loader.
"""

from __future__ import annotations

import math

import numpy as np

G = 32.174  # ft/s², standard gravity (reference file)
V = 286.9  # ft/s, true airspeed at Mach 0.257, sea level (FC1 table: 0.257 × 1116.4)
ALPHA0 = math.radians(2.3)  # rad, trim α0 = θ0 (FC1 table)
THETA0 = ALPHA0
U0 = V * math.cos(ALPHA0)
W0 = V * math.sin(ALPHA0)

LONGITUDINAL_STATES = ("u", "w", "q", "theta")
LONGITUDINAL_INPUTS = ("delta_e", "delta_T")
LATERAL_STATES = ("beta", "p", "r", "phi")
LATERAL_INPUTS = ("delta_a", "delta_r")

# Dimensional derivatives, body axes, mass/inertia normalised; CR-2144 FC1, trust [A].
Xu, Xw, Zu, Zw = -0.0737, 0.0631, -0.204, -0.570
Mu, Mw, Mwdot, Mq = 0.000294, -0.00732, -0.000304, -0.317
Xde, Zde, Mde = 1.19, -29.7, -4.79
XdT, ZdT, MdT = 0.00228, 0.994e-4, 0.0
Yv = -0.178
Lb, Nb, Lp, Np, Lr, Nr = -20.9, 2.68, -1.38, -0.0993, 1.16, -0.157
Yda_star, Lda, Nda = 0.0, 4.76, 0.266
Ydr_star, Ldr, Ndr = 0.0317, 5.35, -0.923


def longitudinal() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(M, A, B) of u̇, (1 − Zẇ)ẇ, q̇ − Mẇ·ẇ, θ̇ (reference file, body-axis equations)."""
    M = np.array([[1.0, 0, 0, 0], [0, 1.0, 0, 0], [0, -Mwdot, 1.0, 0], [0, 0, 0, 1.0]])
    A = np.array([
        [Xu, Xw, -W0, -G * math.cos(THETA0)],
        [Zu, Zw, U0, -G * math.sin(THETA0)],
        [Mu, Mw, Mq, 0.0],
        [0.0, 0.0, 1.0, 0.0],
    ])
    B = np.array([[Xde, XdT], [Zde, ZdT], [Mde, MdT], [0.0, 0.0]])
    return M, A, B


def lateral() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(M, A, B) of β̇, ṗ, ṙ, φ̇ with primed L', N' (reference file, body-axis equations)."""
    M = np.eye(4)
    A = np.array([
        [Yv, W0 / V, -U0 / V, G * math.cos(THETA0) / V],
        [Lb, Lp, Lr, 0.0],
        [Nb, Np, Nr, 0.0],
        [0.0, 1.0, math.tan(THETA0), 0.0],
    ])
    B = np.array([[Yda_star, Ydr_star], [Lda, Ldr], [Nda, Ndr], [0.0, 0.0]])
    return M, A, B


def lateral_extended() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(M, A, B) with ψ̇ = r / cos θ0 appended (Euler-angle kinematics linearised at φ = 0)."""
    _M4, A4, B4 = lateral()
    M = np.eye(5)
    A = np.zeros((5, 5))
    A[:4, :4] = A4
    A[4, 2] = 1.0 / math.cos(THETA0)
    B = np.vstack([B4, np.zeros((1, 2))])
    return M, A, B
