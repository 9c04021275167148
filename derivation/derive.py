"""Render every file of generated/ in memory, and compare them with the files on disk.

:func:`render` is the one function that produces generated/: the derivation and every
emitter, as a dict of texts (nothing is written here). ``smallpert derive`` hands that set to
the project's one writer of output files (:mod:`smallpert.analysis.output`), which replaces
generated/ as a whole; ``smallpert derive --check`` compares it byte for byte with the files
on disk, including the set of files (:func:`differences`, :func:`state`).
"""

from __future__ import annotations

import difflib
from collections.abc import Callable
from pathlib import Path

from smallpert.derivation import parallel
from smallpert.derivation.emit_c import c_header, c_source
from smallpert.derivation.emit_casadi import casadi_module, form_function, rigid_body_functions
from smallpert.derivation.emit_expressions import expressions_module, form_entry
from smallpert.derivation.emit_js import js_module
from smallpert.derivation.emit_latex import (
    assumptions_tex,
    form_tex,
    handout_tex,
    nonlinear_tex,
    perturbation_tex,
)
from smallpert.derivation.emit_metadata import metadata_module
from smallpert.derivation.emit_model_card import model_card
from smallpert.derivation.emit_numpy import numpy_module, package_init, priming_module
from smallpert.derivation.emit_octave import octave_function
from smallpert.derivation.force_model import ForceModel
from smallpert.derivation.forms import (
    FORM_NAMES,
    Form,
    forms,
    priming_relations,
    shared_derivation,
)
from smallpert.derivation.perturbation import ExpansionSteps, Setting, expansion

#: The generated/ folder beside this derivation (of a source checkout, or of an installed copy).
GENERATED = Path(__file__).resolve().parent.parent / "generated"
FIX_COMMAND = "smallpert derive"
IGNORED_PARTS = ("__pycache__",)


#: The forms derived and emitted by the forked child of :func:`render`; this process takes
#: the others and the files of no one form. Two shares of about equal time: bringing the
#: wind forms' entries to lowest terms is the costliest step of the derivation, and the
#: extended wind form shares most of its entries with the short one, so both are here.
CHILD_FORMS = ("longitudinal_wind", "longitudinal_wind_extended")


def render(force_model: ForceModel | None = None, *, processes: int = 2) -> dict[str, str]:
    """Every generated file, keyed by its path relative to generated/ (POSIX form).

    The expansion and the 12-state system, which every form needs, are derived first; the
    forms and their emitters then run in two processes (:func:`parallel.both`), the
    forms of :data:`CHILD_FORMS` in the child, and the files that gather every form are
    assembled from the pieces of both.

    Parameters
    ----------
    force_model : ForceModel, optional
        The model to derive; the default model when omitted.
    processes : int
        2 (the default) to use two processes, 1 to do everything in this one. The files
        are the same either way.
    """
    force_model = force_model or ForceModel()
    s, steps = expansion(force_model)
    shared_derivation(force_model)
    mine = tuple(name for name in FORM_NAMES if name not in CHILD_FORMS)
    here, there = parallel.both(
        lambda: _share(force_model, mine, lambda: _own_files(s, steps)),
        lambda: _share(force_model, CHILD_FORMS, dict),
        processes=processes)
    built, files, functions, entries = ({**a, **b} for a, b in zip(here, there))
    all_forms = tuple(built[name] for name in FORM_NAMES)
    files["expressions.py"] = expressions_module(all_forms, entries)
    files["casadi_models.py"] = casadi_module(
        all_forms, functions, rigid_body=files.pop(_RIGID_BODY))
    files["latex/derivation.tex"] = handout_tex(all_forms)
    files["MODEL.md"] = model_card(all_forms, force_model.excluded)
    modules = tuple(sorted(name[:-3] for name in files if name.endswith(".py")))
    files["__init__.py"] = package_init(modules)
    return dict(sorted(files.items()))


# Not a file: the CasADi builders of the 6-DOF equations, a piece of casadi_models.py.
_RIGID_BODY = "casadi rigid body"
Share = tuple[dict[str, Form], dict[str, str], dict[str, str], dict[str, str]]


def _share(force_model: ForceModel, names: tuple[str, ...],
           other_files: Callable[[], dict[str, str]]) -> Share:
    """The forms named, their files, their CasADi and expressions pieces, other files."""
    built = forms(force_model, names)
    files: dict[str, str] = {}
    for form in built:
        files[f"{form.name}.py"] = numpy_module(form)
        files[f"octave/{form.name}_matrices.m"] = octave_function(form)
        files[f"js/{form.name}.js"] = js_module(form)
        files[f"latex/{form.name}.tex"] = form_tex(form)
        files[f"c/{form.name}.h"] = c_header(form)
        files[f"c/{form.name}.c"] = c_source(form)
    files.update(other_files())
    return ({form.name: form for form in built}, files,
            {form.name: form_function(form) for form in built},
            {form.name: form_entry(form) for form in built})


def _own_files(s: Setting, steps: ExpansionSteps) -> dict[str, str]:
    prime, unprime, _symbols = priming_relations()
    return {
        "priming.py": priming_module(prime, unprime),
        _RIGID_BODY: rigid_body_functions(),
        "latex/perturbation.tex": perturbation_tex(s, steps),
        "latex/nonlinear.tex": nonlinear_tex(),
        "metadata.py": metadata_module(),
        "latex/assumptions.tex": assumptions_tex(),
    }


def files_on_disk(directory: Path) -> dict[str, str]:
    """The generated files found under ``directory`` (caches ignored)."""
    found = {}
    if directory.is_dir():
        for path in sorted(directory.rglob("*")):
            relative = path.relative_to(directory)
            if path.is_file() and not any(p in IGNORED_PARTS for p in relative.parts):
                found[relative.as_posix()] = path.read_text(encoding="utf-8", errors="replace")
    return found


def differences(expected: dict[str, str], directory: Path) -> list[str]:
    """Unified-diff lines between the rendered files and those under ``directory``."""
    actual = files_on_disk(directory)
    lines: list[str] = []
    for name in sorted(set(expected) | set(actual)):
        old, new = actual.get(name), expected.get(name)
        if old == new:
            continue
        if new is None:
            lines.append(f"extra file generated/{name}: not produced by the derivation")
            continue
        lines.extend(difflib.unified_diff(
            (old or "").splitlines(keepends=True), new.splitlines(keepends=True),
            fromfile=f"generated/{name}" + ("" if old is not None else " (missing)"),
            tofile=f"generated/{name} (derived)"))
    return lines


def state(expected: dict[str, str], directory: Path) -> str:
    """One word for how ``directory`` stands against the rendered set.

    ``current`` (identical), ``missing`` (no files at all), ``partial`` (some rendered files
    missing, the others current), ``mixed`` (some files current and some not: parts of two
    derivations), or ``stale`` (no file current).
    """
    actual = files_on_disk(directory)
    if actual == expected:
        return "current"
    if not actual:
        return "missing"
    current = [name for name in expected if actual.get(name) == expected[name]]
    present = [name for name in expected if name in actual]
    if len(current) == len(present) and len(present) < len(expected):
        return "partial"
    return "mixed" if current else "stale"
