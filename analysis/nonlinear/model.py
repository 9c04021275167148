"""The aircraft's nonlinear six-degree-of-freedom model: rigid body driven by the aero model.

The rigid-body equations are the derivation's, emitted as CasADi code
(:func:`smallpert.generated.casadi_models.rigid_body_implicit`: E(x)·ẋ = f(x, F, G), flat earth,
body
axes). The aerodynamic forces depend on ẇ and u̇ through α̇, so the model is the implicit
residual

    r(ẋ, x, u) = E(x)·ẋ − f(x, F(x, ẋ, u), G(x, ẋ, u)) = 0,

which is affine in ẋ; :attr:`NonlinearModel.state_derivative` solves it for ẋ numerically.

The CasADi functions are built once per aircraft data and mass (:func:`compiled_model`,
cached), with the air density, the stability-axis angle of the lateral derivatives and the
reference thrust T0 as parameters (:data:`PARAMETERS`): a trim at another altitude, the
re-anchoring of the stability axes at the trimmed α and every repeated trim reuse them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import cache, cached_property, lru_cache
from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import NDArray

from smallpert.analysis.nonlinear.aero import CONTROL_ORDER, AeroData, aero_data, aero_forces
from smallpert.generated import metadata
from smallpert.generated.casadi_models import RIGID_BODY_STATES, rigid_body_implicit

__all__ = ["EQUATIONS", "INPUTS", "PARAMETERS", "STATES", "UNITS", "CompiledModel",
           "Evaluator", "NonlinearModel", "build_model", "compiled_model", "nonlinear_model",
           "reference_thrust"]

STATES: tuple[str, ...] = RIGID_BODY_STATES
INPUTS: tuple[str, ...] = CONTROL_ORDER
UNITS: dict[str, str] = {name: metadata.SIGNALS[name].unit for name in STATES + INPUTS}
# Residual rows of the rigid-body equations, in order.
EQUATIONS: tuple[str, ...] = ("X force", "Y force", "Z force", "rolling moment",
                              "pitching moment", "yawing moment", "phi kinematics",
                              "theta kinematics", "psi kinematics", "x_E", "y_E", "h")
#: Parameters of the compiled functions: slug/ft³, rad, lbf.
PARAMETERS: tuple[str, ...] = ("density", "stability_alpha", "reference_thrust")


class Evaluator:
    """A CasADi function called through preallocated buffers, its outputs dense arrays.

    ``casadi.Function.__call__`` converts every argument and result (tens of µs per call);
    a function buffer (``Function.buffer``) evaluates the compiled code on arrays it already
    holds (about 1 µs here), which is what makes a warm trim and linearisation cheap. Not
    for concurrent use by several threads.

    Examples
    --------
    >>> x = ca.SX.sym("x", 2)
    >>> square = Evaluator(ca.Function("f", [x], [x * x, ca.jacobian(x * x, x)]))
    >>> values, jacobian = square([3.0, 4.0])
    >>> values.ravel().tolist(), jacobian.tolist()
    ([9.0, 16.0], [[6.0, 0.0], [0.0, 8.0]])
    """

    def __init__(self, function: ca.Function) -> None:
        inputs = function.mx_in()
        outputs = function.call(inputs)
        dense = ca.Function(function.name(), inputs, [ca.densify(o) for o in outputs])
        self.function = dense
        self._buffer, self._evaluate = dense.buffer()
        self._arguments = [np.zeros(dense.nnz_in(i)) for i in range(dense.n_in())]
        self._results = [np.zeros(dense.nnz_out(i)) for i in range(dense.n_out())]
        self._shapes = [(dense.size1_out(i), dense.size2_out(i)) for i in range(dense.n_out())]
        # CasADi's stubs ask for a byte size that its runtime takes from the memoryview
        for i, array in enumerate(self._arguments):
            self._buffer.set_arg(i, memoryview(array))  # type: ignore[call-arg, arg-type]
        for i, array in enumerate(self._results):
            self._buffer.set_res(i, memoryview(array))  # type: ignore[call-arg, arg-type]

    def __call__(self, *arguments: Any) -> list[NDArray[np.float64]]:
        """Evaluate; arguments are anything numpy reads (column-major for matrices)."""
        for buffer, value in zip(self._arguments, arguments, strict=True):
            buffer[:] = np.asarray(value, dtype=float).ravel(order="F")
        self._evaluate()
        return [result.reshape(shape, order="F").copy()
                for result, shape in zip(self._results, self._shapes, strict=True)]


@dataclass(frozen=True, eq=False)
class CompiledModel:
    """The model's CasADi functions with :data:`PARAMETERS` p as their last argument.

    Attributes
    ----------
    residual : ``(xdot, x, u, p) -> r`` (12 rows, :data:`EQUATIONS`).
    state_derivative : ``(x, u, p) -> xdot``.
    outputs : ``(x, xdot, u, p) -> (alpha, beta, V, CL, CD, Cm)``.
    jacobians : ``(xdot, x, u, p) -> (∂r/∂ẋ, ∂r/∂x, ∂r/∂u)`` by automatic differentiation.
    linearization : :class:`Evaluator` of ``jacobians`` (dense arrays).
    """

    residual: ca.Function
    state_derivative: ca.Function
    outputs: ca.Function
    jacobians: ca.Function
    linearization: Evaluator


def _data_key(data: AeroData, mass: tuple[float, ...]) -> tuple[Any, ...]:
    """What the compiled functions depend on (not density, stability axes, T0 or labels)."""
    return (data.S, data.b, data.cbar, data.airspeed, data.alpha0, data.thrust_inclination,
            tuple(sorted(data.coefficients.items())), tuple(mass))


def compiled_model(data: AeroData, mass: tuple[float, ...]) -> CompiledModel:
    """The compiled functions of an aircraft's data and mass, built once (cached).

    Parameters
    ----------
    data : AeroData
        The aerodynamic data of a condition (:func:`aero_data`).
    mass : tuple of float
        (m slug, Ix, Iy, Iz, Ixz slug·ft², g ft/s²), body axes.

    Examples
    --------
    >>> from smallpert.analysis.aircraft import load_aircraft
    >>> f104a = load_aircraft("f104a")
    >>> model = nonlinear_model(f104a.condition("FC1"))
    >>> compiled_model(model.aero, model.mass) is model.compiled
    True
    """
    return _compile(_data_key(data, mass))


@lru_cache(maxsize=64)
def _compile(key: tuple[Any, ...]) -> CompiledModel:
    S, b, cbar, airspeed, alpha0, epsilon, coefficients, mass = key
    data = AeroData(S=S, b=b, cbar=cbar, density=0.0, airspeed=airspeed, alpha0=alpha0,
                    stability_alpha=0.0, thrust_inclination=epsilon,
                    coefficients=dict(coefficients))
    x = ca.SX.sym("x", len(STATES))
    xdot = ca.SX.sym("xdot", len(STATES))
    u = ca.SX.sym("u", len(INPUTS))
    p = ca.SX.sym("p", len(PARAMETERS))
    aero = aero_forces(data, x, xdot, u, p[2], density=p[0], stability_alpha=p[1])
    E, f = _rigid_body()(x, aero.forces, aero.moments, ca.DM(mass))
    r = ca.mtimes(E, xdot) - f
    residual = ca.Function("residual", [xdot, x, u, p], [r], ["xdot", "x", "u", "p"], ["r"])
    # r is affine in ẋ (α̇ enters linearly): ẋ = −(∂r/∂ẋ)⁻¹ r(0, x, u).
    jacobian = ca.jacobian(r, xdot)
    r_at_rest = ca.substitute(r, xdot, ca.SX.zeros(len(STATES)))
    state_derivative = ca.Function("state_derivative", [x, u, p],
                                   [-ca.solve(jacobian, r_at_rest)], ["x", "u", "p"], ["xdot"])
    c = aero.coefficients
    outputs = ca.Function(
        "outputs", [x, xdot, u, p],
        [aero.alpha, aero.beta, aero.airspeed, c["CL"], c["CD"], c["Cm"]],
        ["x", "xdot", "u", "p"], ["alpha", "beta", "V", "CL", "CD", "Cm"])
    jacobians = ca.Function("jacobians", [xdot, x, u, p],
                            [jacobian, ca.jacobian(r, x), ca.jacobian(r, u)],
                            ["xdot", "x", "u", "p"], ["E", "r_x", "r_u"])
    return CompiledModel(residual, state_derivative, outputs, jacobians,
                         Evaluator(jacobians))


@dataclass(frozen=True)
class NonlinearModel:
    """The nonlinear aircraft model of one flight condition.

    Attributes
    ----------
    aero : the aerodynamic model's data.
    mass : (m slug, Ix, Iy, Iz, Ixz slug·ft², g ft/s²), body axes.
    reference_thrust : T0, lbf: the thrust that balances the X equation at the reference
        point; the input δT is the change from it.
    compiled : the parametric CasADi functions (:func:`compiled_model`).
    residual : casadi.Function ``residual(xdot, x, u) -> r`` (12 rows, :data:`EQUATIONS`).
    state_derivative : casadi.Function ``state_derivative(x, u) -> xdot``.
    outputs : casadi.Function ``outputs(x, xdot, u) -> (alpha, beta, V, CL, CD, Cm)``.
    """

    aero: AeroData
    mass: tuple[float, float, float, float, float, float]
    reference_thrust: float
    compiled: CompiledModel = field(repr=False, compare=False)

    @property
    def weight(self) -> float:
        """Weight m·g, lbf."""
        return self.mass[0] * self.mass[5]

    @property
    def parameters(self) -> NDArray[np.float64]:
        """The values of :data:`PARAMETERS` for this model."""
        return np.array([self.aero.density, self.aero.stability_alpha, self.reference_thrust])

    def _bound(self, function: ca.Function, names: tuple[str, ...]) -> ca.Function:
        """``function`` with its parameter argument fixed at this model's values."""
        symbols = [ca.SX.sym(name, function.size1_in(i)) for i, name in enumerate(names)]
        result = function(*symbols, ca.DM(self.parameters))
        outputs = list(result) if isinstance(result, (list, tuple)) else [result]
        return ca.Function(function.name(), symbols, outputs, list(names),
                           [function.name_out(i) for i in range(function.n_out())])

    @cached_property
    def residual(self) -> ca.Function:
        """``residual(xdot, x, u) -> r``."""
        return self._bound(self.compiled.residual, ("xdot", "x", "u"))

    @cached_property
    def state_derivative(self) -> ca.Function:
        """``state_derivative(x, u) -> xdot``."""
        return self._bound(self.compiled.state_derivative, ("x", "u"))

    @cached_property
    def outputs(self) -> ca.Function:
        """``outputs(x, xdot, u) -> (alpha, beta, V, CL, CD, Cm)``."""
        return self._bound(self.compiled.outputs, ("x", "xdot", "u"))

    def with_aero(self, **changes: Any) -> NonlinearModel:
        """The same aircraft with changed aerodynamic data (density, stability_alpha).

        Parameters
        ----------
        **changes
            Fields of :class:`~smallpert.analysis.nonlinear.aero.AeroData` to replace
            (``density``, ``stability_alpha``).
        """
        if set(changes) <= {"density", "stability_alpha"}:  # parameters: same functions
            return NonlinearModel(replace(self.aero, **changes), self.mass,
                                  self.reference_thrust, self.compiled)
        return build_model(replace(self.aero, **changes), self.mass,
                           thrust=self.reference_thrust)

    def update(self, t: float, x: NDArray[np.float64], u: NDArray[np.float64],
               params: dict | None = None) -> NDArray[np.float64]:
        """ẋ = f(t, x, u) in python-control's ``updfcn`` argument order.

        Parameters
        ----------
        t : float
            Time, s (the equations do not depend on it).
        x : ndarray
            The twelve states (u, v, w, p, q, r, φ, θ, ψ, x_E, y_E, h).
        u : ndarray
            The four inputs (δe, δT, δa, δr).
        params : dict, optional
            Unused (python-control passes it).
        """
        return self._derivative(x, u)[0].ravel()

    @cached_property
    def _derivative(self) -> Evaluator:
        """:attr:`state_derivative` through buffers: the integrators call it thousands of
        times, and ``casadi.Function.__call__`` spends about 100 µs converting each call
        (the same compiled function, so the same bits)."""
        return Evaluator(self.state_derivative)


@cache
def _rigid_body() -> ca.Function:
    """The generated implicit rigid-body function, built once per process."""
    return rigid_body_implicit()


def reference_thrust(data: AeroData, mass: tuple[float, ...], theta0: float) -> float:
    """Thrust T0 (lbf) balancing the body X equation at the reference point.

    At (α0, V0), steady: T0 cos ε + L sin α0 − D cos α0 − m g sin θ0 = 0 (Etkin & Reid 1996,
    Eq. 4.7,2, with lift and drag resolved on body axes).

    Parameters
    ----------
    data : AeroData
        The aerodynamic data of a condition (:func:`aero_data`).
    mass : tuple of float
        (m slug, Ix, Iy, Iz, Ixz slug·ft², g ft/s²), body axes.
    theta0 : float
        Reference pitch angle θ0, rad.

    Examples
    --------
    >>> data = AeroData(S=196.1, b=21.94, cbar=9.55, density=0.0023769, airspeed=286.9,
    ...                 alpha0=0.0, stability_alpha=0.0, thrust_inclination=0.0,
    ...                 coefficients={"CL": 0.735, "CD": 0.263})
    >>> round(reference_thrust(data, (439.0, 1, 1, 1, 0, 32.174), 0.0), 1)  # = D
    5045.2
    """
    m, g = mass[0], mass[5]
    force_scale = 0.5 * data.density * data.airspeed**2 * data.S
    lift, drag = force_scale * data.coefficient("CL"), force_scale * data.coefficient("CD")
    alpha0 = data.alpha0
    return ((m * g * math.sin(theta0) - lift * math.sin(alpha0) + drag * math.cos(alpha0))
            / math.cos(data.thrust_inclination))


def build_model(data: AeroData, mass: tuple[float, ...], *,
                theta0: float | None = None, thrust: float | None = None) -> NonlinearModel:
    """Assemble the nonlinear model from aerodynamic data and mass properties.

    Parameters
    ----------
    data : AeroData
        Aerodynamic data (:func:`smallpert.analysis.nonlinear.aero.aero_data`).
    mass : tuple of float
        (m slug, Ix, Iy, Iz, Ixz slug·ft², g ft/s²), body axes.
    theta0 : float, optional
        Reference pitch attitude for T0, rad (default α0: level reference flight).
    thrust : float, optional
        Reference thrust T0 (lbf) to use instead of :func:`reference_thrust`.

    Examples
    --------
    >>> data = AeroData(S=196.1, b=21.94, cbar=9.55, density=0.0023769, airspeed=286.9,
    ...                 alpha0=0.0, stability_alpha=0.0, thrust_inclination=0.0,
    ...                 coefficients={"CL": 0.735, "CD": 0.263, "CLa": 3.44, "Cma": -0.64,
    ...                               "Cmde": -1.46})
    >>> model = build_model(data, (439.05, 3582.0, 55802.0, 56669.0, 2658.0, 32.174))
    >>> round(model.reference_thrust, 1)
    5045.2
    """
    m, Ix, Iy, Iz, Ixz, g = (float(value) for value in mass)
    properties = (m, Ix, Iy, Iz, Ixz, g)
    if thrust is None:
        thrust = reference_thrust(data, properties, data.alpha0 if theta0 is None else theta0)
    return NonlinearModel(aero=data, mass=properties, reference_thrust=float(thrust),
                          compiled=compiled_model(data, properties))


def nonlinear_model(condition: Any, *, density: float | None = None,
                    stability_alpha: float | None = None) -> NonlinearModel:
    """Build the nonlinear model of an aircraft at one of its flight conditions.

    Parameters
    ----------
    condition : smallpert.analysis.aircraft.Condition
        A flight condition (dimensionless derivatives, mass, inertias, trim; its aircraft
        gives the geometry).
    density : float, optional
        Air density (slug/ft³) instead of the condition's, for another altitude.
    stability_alpha : float, optional
        Stability-axis angle of the lateral derivatives, rad (default α0).

    Examples
    --------
    >>> from smallpert.analysis.aircraft import load_aircraft
    >>> f104a = load_aircraft("f104a")
    >>> model = nonlinear_model(f104a.condition("FC1"))
    >>> model.residual.size1_out(0)
    12
    """
    data = aero_data(condition.aircraft, condition, density=density,
                     stability_alpha=stability_alpha)
    mass = (condition.mass, condition.Ix, condition.Iy, condition.Iz, condition.Ixz,
            condition.g)
    return build_model(data, mass, theta0=condition.theta0)
