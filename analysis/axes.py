"""Axis and inertia bookkeeping of dimensional derivatives: stability <-> body, primed <-> unprimed.

Stability axes are the body axes rotated about y by the reference angle of attack α0, so
that x_s lies along the reference velocity. A vector in the x-z plane (forces, moments,
velocity perturbations (u, w), body rates (p, r)) transforms as

    v_body = R(α0) · v_stability,   R(α) = [[cos α, -sin α], [sin α, cos α]]

(Etkin & Reid, *Dynamics of Flight*, 3rd ed. 1996, transformation of body to stability
axes; Stevens & Lewis, *Aircraft Control and Simulation*, 2003, the same; CR-2144 and this
project write it as p_s = p cos α0 + r sin α0, r_s = -p sin α0 + r cos α0). A derivative
matrix ∂F/∂v therefore rotates as R·D·Rᵀ, a column of control derivatives as R·d, and a row
of moment derivatives (M per u, w) as m·Rᵀ.

Primed lateral derivatives are angular accelerations, (ṗ, ṙ) = J⁻¹·(L, N) for the x-z block
of the inertia tensor: L' = (L/Ix + (Ixz/Ix)·N/Iz)·G, N' = (N/Iz + (Ixz/Iz)·L/Ix)·G,
G = 1/(1 − Ixz²/(Ix·Iz)) (CR-2144 Section II; Etkin & Reid 1996 define the same primed
derivatives). Being accelerations, they rotate between axes as vectors, without the
inertias.

Examples
--------
>>> import math
>>> Ix, Iz, Ixz = stability_from_body_inertia(3582.0, 56669.0, 2658.0, math.radians(2.3))
>>> round(Ix, 1), round(Iz, 1), round(Ixz, 1)
(3454.3, 56796.7, 520.7)
"""

from __future__ import annotations

import math

from analysis.derivative_names import (
    LATERAL_DIMENSIONAL,
    LONGITUDINAL_DIMENSIONAL,
    UDOT_DIMENSIONAL,
)

# Pairs (L-like, N-like) of lateral moment derivatives, one per perturbation variable.
LATERAL_MOMENT_PAIRS: tuple[tuple[str, str], ...] = (
    ("Lbeta", "Nbeta"), ("Lp", "Np"), ("Lr", "Nr"), ("Lda", "Nda"), ("Ldr", "Ndr"),
)


def stability_from_body_inertia(
    Ix: float, Iz: float, Ixz: float, alpha0: float
) -> tuple[float, float, float]:
    """Return (Ix, Iz, Ixz) in stability axes from body-axis inertias (slug·ft²).

    The inertia tensor J = [[Ix, 0, -Ixz], [0, Iy, 0], [-Ixz, 0, Iz]] transforms as
    J_s = Rᵀ·J_b·R (the tensor rotation, with R as in the module docstring); Iy is the same in
    both axis systems.

    Parameters
    ----------
    Ix, Iz, Ixz : float
        Body-axis moments and product of inertia, slug·ft² (Ixz = ∫xz dm).
    alpha0 : float
        Reference angle of attack, rad.

    Examples
    --------
    >>> stability_from_body_inertia(1.0, 2.0, 0.0, 0.0)
    (1.0, 2.0, 0.0)
    """
    c, s = math.cos(alpha0), math.sin(alpha0)
    return (
        c * c * Ix + s * s * Iz - 2.0 * c * s * Ixz,
        s * s * Ix + c * c * Iz + 2.0 * c * s * Ixz,
        c * s * (Ix - Iz) + (c * c - s * s) * Ixz,
    )


def body_from_stability_inertia(
    Ix: float, Iz: float, Ixz: float, alpha0: float
) -> tuple[float, float, float]:
    """Return body-axis (Ix, Iz, Ixz) from stability-axis inertias: the inverse rotation.

    Examples
    --------
    >>> import math
    >>> a = math.radians(2.3)
    >>> [round(v, 6) for v in body_from_stability_inertia(
    ...     *stability_from_body_inertia(3582.0, 56669.0, 2658.0, a), a)]
    [3582.0, 56669.0, 2658.0]
    """
    return stability_from_body_inertia(Ix, Iz, Ixz, -alpha0)


def _rotate_column(x: float, z: float, c: float, s: float) -> tuple[float, float]:
    return c * x - s * z, s * x + c * z


def _rotate_block(
    a: float, b: float, d: float, e: float, c: float, s: float
) -> tuple[float, float, float, float]:
    """R·[[a, b], [d, e]]·Rᵀ, returned row by row."""
    ra, rb = c * a - s * d, c * b - s * e
    rd, re_ = s * a + c * d, s * b + c * e
    return ra * c - rb * s, ra * s + rb * c, rd * c - re_ * s, rd * s + re_ * c


def _rotate_row(a: float, b: float, c: float, s: float) -> tuple[float, float]:
    """[a, b]·Rᵀ."""
    return a * c - b * s, a * s + b * c


def _rotated(derivatives: dict[str, float], angle: float) -> dict[str, float]:
    c, s = math.cos(angle), math.sin(angle)
    d = dict(derivatives)
    out = dict(derivatives)
    if any(name in d for name in LONGITUDINAL_DIMENSIONAL):
        missing = [n for n in LONGITUDINAL_DIMENSIONAL if n not in d]
        if missing:
            raise ValueError(f"longitudinal derivatives incomplete, missing {missing}")
        for name in UDOT_DIMENSIONAL:
            d.setdefault(name, 0.0)
        # ∂(X, Z)/∂(u, w) and ∂(X, Z)/∂(u̇, ẇ) rotate as tensors.
        out["Xu"], out["Xw"], out["Zu"], out["Zw"] = _rotate_block(
            d["Xu"], d["Xw"], d["Zu"], d["Zw"], c, s)
        out["Xudot"], out["Xwdot"], out["Zudot"], out["Zwdot"] = _rotate_block(
            d["Xudot"], d["Xwdot"], d["Zudot"], d["Zwdot"], c, s)
        # q, δe and δT are the same in both axes: their force columns rotate as vectors.
        for x_name, z_name in (("Xq", "Zq"), ("Xde", "Zde"), ("XdT", "ZdT")):
            out[x_name], out[z_name] = _rotate_column(d[x_name], d[z_name], c, s)
        # M about y is unchanged; its (u, w) and (u̇, ẇ) rows rotate with the velocity.
        out["Mu"], out["Mw"] = _rotate_row(d["Mu"], d["Mw"], c, s)
        out["Mudot"], out["Mwdot"] = _rotate_row(d["Mudot"], d["Mwdot"], c, s)
    if any(name in d for name in LATERAL_DIMENSIONAL):
        missing = [n for n in LATERAL_DIMENSIONAL if n not in d]
        if missing:
            raise ValueError(f"lateral derivatives incomplete, missing {missing}")
        # Y is along y in both axes; its (p, r) row rotates with the rates.
        out["Yp"], out["Yr"] = _rotate_row(d["Yp"], d["Yr"], c, s)
        out["Lp"], out["Lr"], out["Np"], out["Nr"] = _rotate_block(
            d["Lp"], d["Lr"], d["Np"], d["Nr"], c, s)
        for l_name, n_name in (("Lbeta", "Nbeta"), ("Lda", "Nda"), ("Ldr", "Ndr")):
            out[l_name], out[n_name] = _rotate_column(d[l_name], d[n_name], c, s)
    return out


def body_from_stability(derivatives: dict[str, float], alpha0: float) -> dict[str, float]:
    """Rotate dimensional derivatives from stability axes to body axes at α0.

    Parameters
    ----------
    derivatives : dict
        Canonical dimensional derivatives in stability axes: the complete longitudinal set
        (optionally with ``Xudot``, ``Zudot``, ``Mudot``, default 0) and/or the complete
        lateral set with L, N primed (angular accelerations, see the module docstring).
    alpha0 : float
        Reference angle of attack, rad (body x-axis above the stability x-axis).

    Returns
    -------
    dict
        The same names in body axes; longitudinal sets gain the u̇ derivatives, which a
        stability-axis ẇ derivative produces in body axes (ẇ_s = ẇ cos α0 − u̇ sin α0).

    Examples
    --------
    >>> import math
    >>> lat = dict.fromkeys(("Yv", "Yp", "Yr", "Yda", "Ydr", "Lbeta", "Lp", "Lr", "Lda",
    ...                      "Ldr", "Nbeta", "Np", "Nr", "Nda", "Ndr"), 0.0)
    >>> lat["Lda"] = 1.0
    >>> body = body_from_stability(lat, math.radians(90.0))
    >>> round(body["Lda"], 12), round(body["Nda"], 12)
    (0.0, 1.0)
    """
    return _rotated(derivatives, alpha0)


def stability_from_body(derivatives: dict[str, float], alpha0: float) -> dict[str, float]:
    """Rotate dimensional derivatives from body axes to stability axes at α0.

    The inverse of :func:`body_from_stability` (rotation by −α0).

    Examples
    --------
    >>> lat = dict.fromkeys(("Yv", "Yp", "Yr", "Yda", "Ydr", "Lbeta", "Lp", "Lr", "Lda",
    ...                      "Ldr", "Nbeta", "Np", "Nr", "Nda", "Ndr"), 1.0)
    >>> stability_from_body(lat, 0.0) == lat
    True
    """
    return _rotated(derivatives, -alpha0)


def primed_from_unprimed(
    lateral: dict[str, float], Ix: float, Iz: float, Ixz: float
) -> dict[str, float]:
    """Fold the product of inertia into lateral moment derivatives (CR-2144 Section II).

    L' = (L + (Ixz/Ix)·N)·G, N' = (N + (Ixz/Iz)·L)·G, G = 1/(1 − Ixz²/(Ix·Iz)), where L and
    N are the unprimed derivatives divided by Ix and Iz. Y entries are passed through.

    Parameters
    ----------
    lateral : dict
        Canonical lateral names, L and N unprimed (L/Ix, N/Iz) in the axes of the inertias.
    Ix, Iz, Ixz : float
        Inertias of the same axis system, slug·ft².

    Examples
    --------
    >>> primed_from_unprimed({"Lbeta": 1.0, "Nbeta": 0.0}, 2.0, 2.0, 1.0)
    {'Lbeta': 1.3333333333333333, 'Nbeta': 0.6666666666666666}
    """
    a, b = Ixz / Ix, Ixz / Iz
    gain = 1.0 / (1.0 - a * b)
    out = dict(lateral)
    for l_name, n_name in LATERAL_MOMENT_PAIRS:
        if l_name in lateral or n_name in lateral:
            L, N = lateral.get(l_name, 0.0), lateral.get(n_name, 0.0)
            out[l_name], out[n_name] = (L + a * N) * gain, (N + b * L) * gain
    return out


def unprimed_from_primed(
    lateral: dict[str, float], Ix: float, Iz: float, Ixz: float
) -> dict[str, float]:
    """Undo :func:`primed_from_unprimed`: L = L' − (Ixz/Ix)·N', N = N' − (Ixz/Iz)·L'.

    Examples
    --------
    >>> unprimed_from_primed({"Lbeta": 4 / 3, "Nbeta": 2 / 3}, 2.0, 2.0, 1.0)
    {'Lbeta': 1.0, 'Nbeta': 0.0}
    """
    a, b = Ixz / Ix, Ixz / Iz
    out = dict(lateral)
    for l_name, n_name in LATERAL_MOMENT_PAIRS:
        if l_name in lateral or n_name in lateral:
            Lp, Np = lateral.get(l_name, 0.0), lateral.get(n_name, 0.0)
            out[l_name], out[n_name] = Lp - a * Np, Np - b * Lp
    return out


def yv_from_ybeta(Ybeta: float, airspeed: float) -> float:
    """Return Yv (1/s) from CR-2144's Yβ = V·Yv (ft/s² per rad), since v = V·β.

    Examples
    --------
    >>> round(yv_from_ybeta(-51.1, 286.9), 4)
    -0.1781
    """
    return Ybeta / airspeed


def ybeta_from_yv(Yv: float, airspeed: float) -> float:
    """Return Yβ = V·Yv (ft/s² per rad) from Yv (1/s).

    Examples
    --------
    >>> ybeta_from_yv(-0.178, 286.9)  # doctest: +ELLIPSIS
    -51.06...
    """
    return Yv * airspeed


def ydelta_from_ydelta_star(Ydelta_star: float, airspeed: float) -> float:
    """Return Yδ = (1/m)·∂Y/∂δ (ft/s² per rad) from CR-2144's Y*δ = Yδ/V (1/s per rad).

    Examples
    --------
    >>> round(ydelta_from_ydelta_star(0.0317, 286.9), 3)
    9.095
    """
    return Ydelta_star * airspeed


def ydelta_star_from_ydelta(Ydelta: float, airspeed: float) -> float:
    """Return Y*δ = Yδ/V (1/s per rad) from Yδ (ft/s² per rad).

    Examples
    --------
    >>> ydelta_star_from_ydelta(9.0947, 286.9)  # doctest: +ELLIPSIS
    0.03169...
    """
    return Ydelta / airspeed
