"""The derived matrices in the hand's coordinates, and the values to evaluate them at.

A hand set may order its states and inputs its own way, write ``v`` for ``beta``, give
the explicit form ẋ = A·x + B·u and assume some parameters zero; :func:`in_hand_coordinates`
brings the derived implicit form M·ẋ = A·x + B·u (:mod:`smallpert.derivation.forms`) to the same
terms. :func:`complete_values` adds to the aircraft values the unprimed lateral
derivatives from the primed ones (or the reverse), through the inertia coupling of the
derived unprimed set.
"""

from __future__ import annotations

from collections.abc import Collection, Iterator, Mapping
from functools import lru_cache

import numpy as np
import sympy as sp

from smallpert.derivation.verify.expected import ExpectedForm
from smallpert.derivation.verify.hand_file import HandSet
from smallpert.derivation.verify.numeric import FloatArray, evaluate
from smallpert.derivation.verify.symbols import airspeed, symbol

__all__ = ["PrimedRelations", "complete_values", "consistent_points", "display",
           "in_hand_coordinates", "positive_speed", "primed_in_unprimed", "priming_pairs",
           "solved", "swap_map", "values_at"]

_UNPRIMED = "_unprimed"


def values_at(values: Mapping[str, float]) -> dict[str, FloatArray]:
    """Values as one-point arrays, the shape :func:`smallpert.derivation.verify.numeric.evaluate`
    takes.

    Parameters
    ----------
    values : mapping of str to float
        Values by symbol name.
    """
    return {name: np.array([float(value)]) for name, value in values.items()}


def complete_values(values: Mapping[str, float], forms: Mapping[str, ExpectedForm]
                    ) -> dict[str, float]:
    """Add the unprimed lateral derivatives from the primed ones (or the reverse).

    The relation is the roll-yaw block of the unprimed lateral M, [L; N] = M_pr·[L′; N′]
    (the inertia coupling that :func:`smallpert.derivation.forms.priming_relations` solves),
    evaluated with the values' Ix, Iz, Ixz.

    Parameters
    ----------
    values : mapping of str to float
        Aircraft values with Ix, Iz, Ixz and the primed (or the unprimed) lateral derivatives.
    forms : mapping of str to ExpectedForm
        The derived forms by name (either route of :mod:`smallpert.derivation.verify.expected`).

    Examples
    --------
    >>> from smallpert.derivation.verify.expected import expected_from_emitted
    >>> forms = expected_from_emitted()
    >>> out = complete_values({"Ix": 1.0, "Iz": 1.0, "Ixz": 0.5, "Lp": 1.0, "Np": 0.0}, forms)
    >>> round(out["Lp_unprimed"], 6), round(out["Np_unprimed"], 6)
    (1.0, -0.5)
    """
    out = {name: float(value) for name, value in values.items()}
    form = forms.get("lateral_unprimed")
    if form is None or not all(name in out for name in ("Ix", "Iz", "Ixz")):
        return out
    rows = [form.states.index("p"), form.states.index("r")]
    block = form.M.extract(rows, rows)
    points = values_at(out)
    coupling = np.array([[float(evaluate(block[i, j], points)[0][0]) for j in range(2)]
                         for i in range(2)])
    for name in form.parameters:
        if not (name.startswith("L") and name.endswith(_UNPRIMED)):
            continue
        variable = name[1:-len(_UNPRIMED)]
        primed = (f"L{variable}", f"N{variable}")
        unprimed = (name, f"N{variable}{_UNPRIMED}")
        if all(n in out for n in primed) and not all(n in out for n in unprimed):
            result = coupling @ np.array([out[n] for n in primed])
            out.update(zip(unprimed, map(float, result)))
        elif all(n in out for n in unprimed) and not all(n in out for n in primed):
            result = np.linalg.solve(coupling, np.array([out[n] for n in unprimed]))
            out.update(zip(primed, map(float, result)))
    return out


def priming_pairs(names: Collection[str]) -> list[tuple[tuple[str, str], tuple[str, str]]]:
    """The (L′, N′) and (L, N) name pairs of every lateral variable among ``names``.

    Parameters
    ----------
    names : collection of str
        The variable names to pair (the unprimed ones end in ``_unprimed``).

    Examples
    --------
    >>> priming_pairs(["Lp", "Np", "Lp_unprimed", "Np_unprimed", "Yv"])
    [(('Lp', 'Np'), ('Lp_unprimed', 'Np_unprimed'))]
    """
    pairs = []
    for name in sorted(names):
        if name.startswith("L") and name.endswith(_UNPRIMED):
            variable = name[1:-len(_UNPRIMED)]
            pairs.append(((f"L{variable}", f"N{variable}"),
                          (name, f"N{variable}{_UNPRIMED}")))
    return pairs


def consistent_points(points: Mapping[str, FloatArray], forms: Mapping[str, ExpectedForm]
                      ) -> dict[str, FloatArray]:
    """Random points at which the primed derivatives are those of the unprimed ones.

    At independently drawn points L′p and (Ix·Iz·Lp + Ixz·Iz·Np)/(Ix·Iz − Ixz²) differ,
    and an entry written from the definition of a primed derivative would not be
    recognised. Here the unprimed derivatives and the inertias are kept and every primed
    pair is recomputed through the inertia coupling of the derived unprimed set (as
    :func:`complete_values` does at the aircraft values), point by point.

    Parameters
    ----------
    points : mapping of str to ndarray
        The random points, one array of values per name (all of one shape).
    forms : mapping of str to ExpectedForm
        The derived forms; ``lateral_unprimed`` gives the inertia coupling.

    Examples
    --------
    >>> from smallpert.derivation.verify.expected import expected_from_emitted
    >>> p = {"Ix": np.array([1.0, 2.0]), "Iz": np.array([1.0, 1.0]),
    ...      "Ixz": np.array([0.5, 0.5]), "Lp": np.zeros(2), "Np": np.zeros(2),
    ...      "Lp_unprimed": np.array([1.0, 1.0]), "Np_unprimed": np.array([0.0, 0.0])}
    >>> out = consistent_points(p, expected_from_emitted())
    >>> [round(float(v), 6) for v in out["Lp"]], [round(float(v), 6) for v in out["Np"]]
    ([1.333333, 1.142857], [0.666667, 0.571429])
    """
    out = dict(points)
    form = forms.get("lateral_unprimed")
    if form is None or not all(name in out for name in ("Ix", "Iz", "Ixz")):
        return out
    rows = [form.states.index("p"), form.states.index("r")]
    block = form.M.extract(rows, rows)
    coupling = np.stack([np.stack([np.broadcast_to(evaluate(block[i, j], out)[0],
                                                   out["Ix"].shape) for j in range(2)],
                                  axis=-1) for i in range(2)], axis=-2)
    for primed, unprimed in priming_pairs(out):
        if not all(name in out for name in (*primed, *unprimed)):
            continue
        right = np.stack([out[unprimed[0]], out[unprimed[1]]], axis=-1)[..., None]
        solution = np.linalg.solve(coupling, right)[..., 0]
        out[primed[0]], out[primed[1]] = solution[..., 0], solution[..., 1]
    return out


def primed_in_unprimed(forms: Mapping[str, ExpectedForm]) -> dict[sp.Symbol, sp.Expr]:
    """Every primed lateral derivative as the unprimed ones and the inertias give it.

    The inverse of the roll-yaw block of the derived unprimed M, [L′; N′] = M_pr⁻¹·[L; N]
    (CR-2144's L′ = G·(L + (Ixz/Ix)·N); Heffley & Jewell 1972, Section II): substituted
    into a difference, the symbolic identity test sees what the consistent random points
    of :func:`consistent_points` see.

    Parameters
    ----------
    forms : mapping of str to ExpectedForm
        The derived forms; ``lateral_unprimed`` gives the inertia coupling (none: ``{}``).

    Examples
    --------
    >>> from smallpert.derivation.verify.expected import expected_from_emitted
    >>> primed_in_unprimed(expected_from_emitted())[symbol("Lp")]
    Iz*(Ix*Lp_unprimed + Ixz*Np_unprimed)/(Ix*Iz - Ixz**2)
    """
    form = forms.get("lateral_unprimed")
    if form is None:
        return {}
    rows = [form.states.index("p"), form.states.index("r")]
    inverse = form.M.extract(rows, rows).inv().applyfunc(sp.factor)
    out: dict[sp.Symbol, sp.Expr] = {}
    for primed, unprimed in priming_pairs(form.parameters):
        column = sp.Matrix([symbol(unprimed[0]), symbol(unprimed[1])])
        solution = (inverse * column).applyfunc(sp.factor)
        out[symbol(primed[0])], out[symbol(primed[1])] = solution[0], solution[1]
    return out


class PrimedRelations(Mapping[sp.Symbol, sp.Expr]):
    """:func:`primed_in_unprimed`, computed when a value is first asked for.

    Its keys, the primed lateral derivatives, are known from the names alone; the
    expressions need the inverse of the inertia coupling, a symbolic factorisation that
    only a difference mixing the two sets of derivatives calls for.

    Parameters
    ----------
    forms : mapping of str to ExpectedForm
        The derived forms; ``lateral_unprimed`` gives the inertia coupling (none: empty).

    Examples
    --------
    >>> from smallpert.derivation.verify.expected import expected_from_emitted
    >>> relations = PrimedRelations(expected_from_emitted())
    >>> symbol("Lp") in relations, symbol("Lp_unprimed") in relations
    (True, False)
    >>> relations[symbol("Lp")]
    Iz*(Ix*Lp_unprimed + Ixz*Np_unprimed)/(Ix*Iz - Ixz**2)
    """

    def __init__(self, forms: Mapping[str, ExpectedForm]) -> None:
        self._forms = forms
        form = forms.get("lateral_unprimed")
        pairs = priming_pairs(form.parameters) if form is not None else []
        self._keys = tuple(symbol(name) for primed, _unprimed in pairs for name in primed)
        self._known = frozenset(self._keys)
        self._values: dict[sp.Symbol, sp.Expr] | None = None

    def __getitem__(self, key: sp.Symbol) -> sp.Expr:
        if key not in self._known:
            raise KeyError(key)
        if self._values is None:
            self._values = primed_in_unprimed(self._forms)
        return self._values[key]

    def __contains__(self, key: object) -> bool:
        return key in self._known

    def __iter__(self) -> Iterator[sp.Symbol]:
        return iter(self._keys)

    def __len__(self) -> int:
        return len(self._keys)


def swap_map(names: Collection[str]) -> dict[sp.Symbol, sp.Symbol]:
    """The substitution exchanging each primed lateral derivative with its unprimed twin.

    Parameters
    ----------
    names : collection of str
        Symbol names; ``Lp`` and ``Lp_unprimed`` both present make one swapped pair.
    """
    swap = {}
    for name in names:
        if name.endswith(_UNPRIMED) and name[:-len(_UNPRIMED)] in names:
            primed, unprimed = symbol(name[:-len(_UNPRIMED)]), symbol(name)
            swap[primed], swap[unprimed] = unprimed, primed
    return swap


def positive_speed(expr: sp.Expr) -> sp.Expr:
    """``expr`` with |U0| written U0: forward flight, U0 > 0.

    Parameters
    ----------
    expr : sympy.Expr
        A derived entry, in which sqrt(U0²) (left by W0 = 0) may appear as |U0|.
    """
    # Forward flight, U0 > 0: sqrt(U0²) left by W0 = 0 is U0 (README conventions).
    U0 = symbol("U0")
    return expr.xreplace({sp.Abs(U0): U0})


def in_hand_coordinates(expected: ExpectedForm, hand: HandSet
                                 ) -> dict[str, sp.Matrix]:
    """The derived matrices in the hand's coordinates and assumptions.

    Keys ``M``, ``A``, ``B`` are what the hand entries are compared with (M⁻¹A, M⁻¹B
    and I for an explicit hand); ``M_implicit``, ``A_implicit``, ``B_implicit`` are the
    implicit form in the same coordinates. With ``v`` among the hand's states the
    derived β form is taken to v = V·β: M_v = D⁻¹·M·D, A_v = D⁻¹·A·D, B_v = D⁻¹·B with
    x_β = D·x_v (the β row multiplied by V, the β column divided by it).

    Parameters
    ----------
    expected : ExpectedForm
        The derived form of the hand set's family.
    hand : HandSet
        The hand set (its states, variables, form and assumptions).
    """
    M, A, B = expected.M, expected.A, expected.B
    if "v" in hand.states:
        k = expected.states.index("beta")
        D, D_inverse = sp.eye(M.rows), sp.eye(M.rows)
        D[k, k], D_inverse[k, k] = 1 / airspeed(), airspeed()
        M, A, B = (m.applyfunc(sp.expand) for m in (D_inverse * M * D, D_inverse * A * D,
                                                    D_inverse * B))
    order = [expected.states.index("beta" if s == "v" else s) for s in hand.states]
    columns = [expected.inputs.index(u) for u in hand.inputs]
    M, A, B = M.extract(order, order), A.extract(order, order), B.extract(order, columns)
    subs = {symbol(name): value for name, value in hand.assume}
    M, A, B = (m.xreplace(subs).applyfunc(positive_speed) for m in (M, A, B))
    out = {"M_implicit": M, "A_implicit": A, "B_implicit": B}
    if hand.explicit:
        explicit = solved(M.as_immutable(), A.as_immutable(), B.as_immutable())
        out.update(M=sp.eye(M.rows), A=explicit["M^-1 A"], B=explicit["M^-1 B"])
    else:
        out.update(M=M, A=A, B=B)
    return out


def display(expr: sp.Expr) -> str:
    """``expr`` as text, with sqrt(U0² + W0²) written V.

    Parameters
    ----------
    expr : sympy.Expr
        An expression in the derivation's symbols.
    """
    U0, W0 = symbol("U0"), symbol("W0")
    base = U0**2 + W0**2
    V = symbol("V")
    return sp.sstr(expr.xreplace({sp.sqrt(base): V, 1 / sp.sqrt(base): 1 / V}))


@lru_cache(maxsize=16)
def solved(M: sp.Matrix, A: sp.Matrix, B: sp.Matrix) -> dict[str, sp.Matrix]:
    """M⁻¹A and M⁻¹B of a derived form, each entry over one denominator.

    Parameters
    ----------
    M, A, B : sympy.Matrix
        An implicit derived form.
    """
    if M == sp.eye(M.rows):
        return {"M^-1 A": sp.Matrix(A), "M^-1 B": sp.Matrix(B)}
    return {"M^-1 A": M.LUsolve(A).applyfunc(sp.cancel),
            "M^-1 B": M.LUsolve(B).applyfunc(sp.cancel)}
