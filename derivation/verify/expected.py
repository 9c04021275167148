"""The derived matrices a hand derivation is checked against, from either of two routes.

:func:`expected_from_forms` runs the derivation (:func:`smallpert.derivation.forms.forms`, about a
second). :func:`expected_from_emitted` reads the same matrices back from
``generated/expressions.py`` — the derivation's own output, every entry as text — with the
safe expression parser, in milliseconds; the tests prove the two routes give identical
expressions, and the currency check of ``smallpert derive --check`` keeps the text current.

Read back from the text, a matrix is parsed when it is first asked for: a hand file of the
two four-state sets needs their M, A and B and the unprimed lateral M (the inertia
coupling), not the six-state forms, so most of the text is never parsed in a run.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import sympy as sp

from smallpert.derivation.verify.expressions import parse_expression
from smallpert.derivation.verify.symbols import symbol

__all__ = ["FORM_NAMES", "ExpectedForm", "expected_from_emitted", "expected_from_forms"]

#: The emitted forms, as :func:`smallpert.derivation.forms.forms` names them.
FORM_NAMES = ("longitudinal", "longitudinal_extended", "lateral", "lateral_extended",
              "lateral_unprimed")

#: Rows of entries as text (sympy ``str``), as ``generated/expressions.py`` holds a matrix.
Rows = tuple[tuple[str, ...], ...]


class _ParsedOnFirstUse:
    """A matrix field of :class:`ExpectedForm`: given, or parsed from the form's text when
    first read, then kept (a data descriptor, so that the frozen dataclass sets it)."""

    def __set_name__(self, owner: type, name: str) -> None:
        self.key = name

    def __get__(self, form: ExpectedForm | None, owner: type) -> sp.Matrix | None:
        if form is None:
            return None  # the field's default: read from ``texts``
        matrix = form.__dict__[self.key]
        if matrix is None:
            table = {parameter: symbol(parameter) for parameter in form.parameters}
            matrix = sp.Matrix([[parse_expression(text, table) for text in row]
                                for row in form.texts[self.key]])
            form.__dict__[self.key] = matrix
        return matrix

    def __set__(self, form: ExpectedForm, matrix: sp.Matrix | None) -> None:
        form.__dict__[self.key] = matrix


@dataclass(frozen=True)
class ExpectedForm:
    """A derived form M·ẋ = A·x + B·u: names and sympy matrices (real symbols).

    A matrix not given is read from ``texts`` (rows of entries as text, keys ``M``,
    ``A``, ``B``) by the safe expression parser when it is first used, and kept.

    Parameters
    ----------
    name : str
        The form's name (:data:`FORM_NAMES`).
    states, inputs, parameters : tuple of str
        Its state, input and parameter names, in order.
    M, A, B : sympy.Matrix, optional
        The matrices of M·ẋ = A·x + B·u (default: from ``texts``).
    texts : mapping of str to rows of str, optional
        The matrices not given, as text.

    Examples
    --------
    >>> form = ExpectedForm("f", ("x",), ("u",), ("a",),
    ...                     texts={"M": (("1",),), "A": (("-a",),), "B": (("2*a",),)})
    >>> form.A, form.B
    (Matrix([[-a]]), Matrix([[2*a]]))
    """

    name: str
    states: tuple[str, ...]
    inputs: tuple[str, ...]
    parameters: tuple[str, ...]
    M: sp.Matrix = _ParsedOnFirstUse()
    A: sp.Matrix = _ParsedOnFirstUse()
    B: sp.Matrix = _ParsedOnFirstUse()
    texts: Mapping[str, Rows] = field(default_factory=dict, repr=False, compare=False)

    def __post_init__(self) -> None:
        # a matrix neither given nor in texts would fail only when first used
        missing = [key for key in "MAB" if self.__dict__[key] is None and key not in self.texts]
        if missing:
            raise ValueError(f"form {self.name}: no {', '.join(missing)} given, as a matrix "
                             "or as text")


def expected_from_forms() -> dict[str, ExpectedForm]:
    """Every derived form, by running the derivation.

    Examples
    --------
    >>> forms = expected_from_forms()
    >>> forms["longitudinal"].A[1, 2]
    U0 + Zq
    """
    from smallpert.derivation.forms import forms

    return {f.name: ExpectedForm(f.name, f.states, f.inputs, f.parameters, f.M, f.A, f.B)
            for f in forms()}


def expected_from_emitted() -> dict[str, ExpectedForm]:
    """Every derived form, read back from ``generated/expressions.py``.

    The matrices are parsed when first used (:class:`ExpectedForm`).

    Examples
    --------
    >>> forms = expected_from_emitted()
    >>> forms["lateral_unprimed"].M[1, 2], forms["lateral"].states
    (-Ixz/Ix, ('beta', 'p', 'r', 'phi'))
    """
    from smallpert.generated import expressions

    return {name: ExpectedForm(name, tuple(form["states"]), tuple(form["inputs"]),
                               tuple(form["parameters"]),
                               texts={key: form[key] for key in "MAB"})
            for name, form in expressions.FORMS.items()}
