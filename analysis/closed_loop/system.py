"""A linear system with named signals, for the loops built here.

:class:`NamedSystem` holds ẋ = A·x + B·u, y = C·x + D·u with the names of its inputs,
outputs and states: what the loops need of python-control's ``StateSpace`` (the same
attribute names: ``A``, ``B``, ``C``, ``D``, ``input_labels``, ``output_labels``,
``state_labels``, ``poles()``, ``dcgain()``, indexing by signal names), without importing
python-control, whose import (with scipy.signal and matplotlib) takes longer than the
command that designs every loop. python-control stays the second route: the tests turn a
system into its ``StateSpace`` with :func:`to_control` and compare.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["NamedSystem", "from_linear_model", "named_system", "summing_junction",
           "to_control"]


def _labels(given: Sequence[str] | None, count: int, prefix: str) -> list[str]:
    if given is None:
        return [f"{prefix}[{i}]" for i in range(count)]
    labels = list(given)
    if len(labels) != count:
        raise ValueError(f"{len(labels)} {prefix} names for {count} signals")
    return labels


class NamedSystem:
    """The continuous-time system ẋ = A·x + B·u, y = C·x + D·u with named signals.

    Parameters
    ----------
    A, B, C, D : array_like
        State-space matrices (n×n, n×m, p×n, p×m); ``D`` may be a scalar (every entry).
    inputs, outputs : sequence of str
        Input and output names (m and p of them).
    states : sequence of str, optional
        State names (default ``x[0]``, ``x[1]``, ... as python-control names them).
    name : str, default "sys"
        Name of the system (a block's name prefixes its states in a connected loop).

    Examples
    --------
    >>> g = NamedSystem([[-2.0]], [[1.0]], [[4.0]], 0, inputs=["u"], outputs=["y"])
    >>> g.poles(), float(g.dcgain())
    (array([-2.+0.j]), 2.0)
    """

    __slots__ = ("A", "B", "C", "D", "input_labels", "name", "output_labels", "state_labels")

    def __init__(self, A: ArrayLike, B: ArrayLike, C: ArrayLike, D: ArrayLike, *,
                 inputs: Sequence[str], outputs: Sequence[str],
                 states: Sequence[str] | None = None, name: str = "sys") -> None:
        m, p = len(inputs), len(outputs)
        a = np.array(A, dtype=float, ndmin=2)
        n = a.shape[0] if a.size else 0
        self.A = _shaped(a, (n, n), "A")
        self.B = _shaped(np.array(B, dtype=float, ndmin=2), (n, m), "B")
        self.C = _shaped(np.array(C, dtype=float, ndmin=2), (p, n), "C")
        d = np.array(D, dtype=float)
        self.D = np.full((p, m), float(d)) if d.ndim == 0 else _shaped(d, (p, m), "D")
        self.input_labels = list(inputs)
        self.output_labels = list(outputs)
        self.state_labels = _labels(states, n, "x")
        self.name = name

    @property
    def nstates(self) -> int:
        """Number of states."""
        return self.A.shape[0]

    @property
    def ninputs(self) -> int:
        """Number of inputs."""
        return self.B.shape[1]

    @property
    def noutputs(self) -> int:
        """Number of outputs."""
        return self.C.shape[0]

    def poles(self) -> NDArray[np.complex128]:
        """The eigenvalues of A, 1/s."""
        return np.linalg.eigvals(self.A).astype(complex) if self.nstates else np.zeros(0, complex)

    def dcgain(self) -> Any:
        """The steady-state gain −C·A⁻¹·B + D (a float for one input and one output)."""
        gain = self.D - self.C @ np.linalg.solve(self.A, self.B) if self.nstates else self.D
        return gain[0, 0] if gain.shape == (1, 1) else gain

    def __getitem__(self, key: tuple[Any, Any]) -> NamedSystem:
        """The subsystem from the named inputs to the named outputs: ``sys[outputs, inputs]``."""
        outputs, inputs = key
        outputs = [outputs] if isinstance(outputs, str) else list(outputs)
        inputs = [inputs] if isinstance(inputs, str) else list(inputs)
        rows = [self.output_labels.index(y) for y in outputs]
        cols = [self.input_labels.index(u) for u in inputs]
        return NamedSystem(self.A, self.B[:, cols], self.C[rows, :], self.D[np.ix_(rows, cols)],
                           inputs=inputs, outputs=outputs, states=self.state_labels,
                           name=f"{self.name}$indexed")

    def __neg__(self) -> NamedSystem:
        """The system with its output negated (−C, −D)."""
        return NamedSystem(self.A, self.B, -self.C, -self.D, inputs=self.input_labels,
                           outputs=self.output_labels, states=self.state_labels,
                           name=self.name)

    def __repr__(self) -> str:
        return (f"NamedSystem({self.name!r}: {self.ninputs} inputs, {self.noutputs} outputs, "
                f"{self.nstates} states)")


def named_system(system: Any) -> NamedSystem:
    """Return ``system`` (a :class:`NamedSystem` or a python-control ``StateSpace``) as a
    :class:`NamedSystem` with the same matrices and names.

    Parameters
    ----------
    system : NamedSystem or control.StateSpace
        The system.
    """
    if isinstance(system, NamedSystem):
        return system
    return NamedSystem(system.A, system.B, system.C, system.D,
                       inputs=list(system.input_labels), outputs=list(system.output_labels),
                       states=list(system.state_labels), name=system.name)


def _shaped(matrix: NDArray[np.float64], shape: tuple[int, int], name: str
            ) -> NDArray[np.float64]:
    """``matrix`` as ``shape`` (an empty one of any shape becomes it); ValueError else."""
    if matrix.size == 0 and shape[0] * shape[1] == 0:
        return matrix.reshape(shape)
    if matrix.shape != shape:
        raise ValueError(f"{name} is {matrix.shape[0]}×{matrix.shape[1]}: expected "
                         f"{shape[0]}×{shape[1]} for the states, inputs and outputs given")
    return matrix


def from_linear_model(model: Any) -> NamedSystem:
    """Return the explicit system ẋ = M⁻¹A·x + M⁻¹B·u of an implicit linear model.

    The same matrices and names as
    :func:`smallpert.analysis.linear.statespace.to_statespace`, without python-control.

    Parameters
    ----------
    model : smallpert.analysis.linear.statespace.LinearModel
        The implicit model M·ẋ = A·x + B·u, y = C·x + D·u.
    """
    # the system name as to_statespace writes it: [A-Za-z0-9_-] only
    name = re.sub(r"[^A-Za-z0-9_-]+", "_", model.name)
    return NamedSystem(model.state_matrix(), model.input_matrix(), model.C, model.D,
                       states=list(model.states), inputs=list(model.inputs),
                       outputs=list(model.outputs), name=name)


def summing_junction(inputs: Sequence[str], output: str, *, name: str) -> NamedSystem:
    """Return the static sum of the named inputs (a leading ``-`` subtracts one).

    Parameters
    ----------
    inputs : sequence of str
        The summed signals, e.g. ``["phi_ref", "-phi"]``.
    output : str
        Name of the sum.
    name : str
        Name of the block.

    Examples
    --------
    >>> e = summing_junction(["r", "-y"], "e", name="error")
    >>> e.input_labels, e.D.tolist()
    (['r', 'y'], [[1.0, -1.0]])
    """
    signs = [-1.0 if s.startswith("-") else 1.0 for s in inputs]
    return NamedSystem(np.zeros((0, 0)), np.zeros((0, len(inputs))), np.zeros((1, 0)),
                       [signs], inputs=[s.removeprefix("-") for s in inputs],
                       outputs=[output], name=name)


def to_control(system: NamedSystem) -> Any:
    """Return the python-control ``StateSpace`` of ``system`` (the tests' second route).

    Parameters
    ----------
    system : NamedSystem
        The system.
    """
    import control

    return control.ss(system.A, system.B, system.C, system.D, inputs=system.input_labels,
                      outputs=system.output_labels, states=system.state_labels or None,
                      name=system.name)
