"""Forces and moments of the small-perturbation model, linear in dimensional derivatives.

The total non-gravitational force and moment (aerodynamic plus thrust) are written as the
reference value plus a first-order Taylor term in each perturbation (Etkin & Reid 1996,
§4.9; Nelson 1998, §3.5 and §4.2), with the derivatives mass-normalised as CR-2144 prints
them: X/m, Y/m, Z/m, L/Ix, M/Iy, N/Iz.

Symmetric-aircraft assumptions (Etkin & Reid 1996, §4.9; Nelson 1998, §3.5): the aircraft
is symmetric about its x-z plane, so the longitudinal forces and moment (X, Z, M) are even
functions of the lateral perturbations (v, p, r, δa, δr) and the lateral ones (Y, L, N)
odd: every cross derivative such as ∂X/∂v or ∂L/∂u is zero at a symmetric reference
condition. Derivatives with respect to v̇, ṗ, ṙ and q̇ are neglected as is customary.
The u̇ derivatives are kept: aerodynamic α̇ terms, with α̇ = (u·ẇ − w·u̇)/(u² + w²),
give X_u̇ = −tan α0·X_ẇ (and likewise for Z and M) in body axes when α0 ≠ 0; they vanish in
stability axes and CR-2144 does not tabulate them (zero in its data). Sideslip
enters the rolling and yawing moments as β = v/V0 (first order), so L_β = V0·L_v.

A model variant (for example without M_ẇ) is a :class:`ForceModel` with that derivative
excluded; the derivation, the generated code and their tests follow from it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp

from derivation.names import LATERAL_INPUTS, LONGITUDINAL_INPUTS

# The perturbation variable each derivative multiplies, in names.py order.
LONGITUDINAL_VARIABLES: tuple[str, ...] = ("u", "w", "wdot", "udot", "q", "de", "dT")
SIDE_VARIABLES: tuple[str, ...] = ("v", "p", "r", "da", "dr")
ROLL_YAW_VARIABLES: tuple[str, ...] = ("beta", "p", "r", "da", "dr")


@dataclass(frozen=True)
class ForceModel:
    """Which dimensional derivatives the perturbation forces contain.

    Parameters
    ----------
    excluded : names of derivatives to leave out (set to zero structurally), e.g.
        ``frozenset({"Mwdot"})``. The default keeps every derivative listed in
        :mod:`derivation.names`, including Xq, Zq, Xẇ and Zẇ, which CR-2144 leaves blank.
    """

    excluded: frozenset[str] = field(default_factory=frozenset)

    def derivative_names(self, force: str, variables: tuple[str, ...],
                         suffix: str = "") -> tuple[str, ...]:
        """The included derivative names of one force or moment, in documented order."""
        names = tuple(f"{force}{v}{suffix}" for v in variables)
        return tuple(n for n in names if n not in self.excluded)


def _linear_term(model: ForceModel, force: str, variables: tuple[str, ...],
                 perturbations: dict[str, sp.Expr], suffix: str = "") -> sp.Expr:
    term = sp.Integer(0)
    for variable in variables:
        name = f"{force}{variable}{suffix}"
        if name not in model.excluded:
            term += sp.Symbol(name, real=True) * perturbations[variable]
    return term


def perturbation_forces(model: ForceModel, state: sp.Matrix, state_rate: sp.Matrix,
                        controls: dict[str, sp.Symbol], mass: sp.Matrix,
                        reference: dict[str, sp.Expr]) -> tuple[sp.Matrix, sp.Matrix]:
    """Body-axis forces (X, Y, Z) and moments (L, M, N) of the perturbation model.

    Parameters
    ----------
    model : which derivatives to include.
    state, state_rate : the nonlinear state and its rate (names.NONLINEAR_STATES order).
    controls : control perturbation symbols keyed by names.CONTROLS names.
    mass : (m, Ix, Iy, Iz, Ixz, g).
    reference : U0, W0 (reference velocity components) and the reference forces and
        moments X0, Y0, Z0, L0, M0, N0.

    Returns
    -------
    forces, moments : 3×1 matrices, functions of the total (not perturbed) state.
    """
    u, v, w, p, q, r = state[0:6]
    udot, wdot = state_rate[0], state_rate[2]
    m, Ix, Iy, Iz, _Ixz, _g = mass
    U0, W0 = reference["U0"], reference["W0"]
    V0 = sp.sqrt(U0**2 + W0**2)
    d_e, d_T = (controls[name] for name in LONGITUDINAL_INPUTS)
    d_a, d_r = (controls[name] for name in LATERAL_INPUTS)

    longitudinal = {"u": u - U0, "w": w - W0, "wdot": wdot, "udot": udot, "q": q,
                    "de": d_e, "dT": d_T}
    side = {"v": v, "p": p, "r": r, "da": d_a, "dr": d_r}
    roll_yaw = {"beta": v / V0, "p": p, "r": r, "da": d_a, "dr": d_r}

    forces = sp.Matrix([
        reference["X0"] + m * _linear_term(model, "X", LONGITUDINAL_VARIABLES, longitudinal),
        reference["Y0"] + m * _linear_term(model, "Y", SIDE_VARIABLES, side),
        reference["Z0"] + m * _linear_term(model, "Z", LONGITUDINAL_VARIABLES, longitudinal),
    ])
    moments = sp.Matrix([
        reference["L0"] + Ix * _linear_term(model, "L", ROLL_YAW_VARIABLES, roll_yaw,
                                            "_unprimed"),
        reference["M0"] + Iy * _linear_term(model, "M", LONGITUDINAL_VARIABLES, longitudinal),
        reference["N0"] + Iz * _linear_term(model, "N", ROLL_YAW_VARIABLES, roll_yaw,
                                            "_unprimed"),
    ])
    return forces, moments
