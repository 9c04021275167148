"""Render every file of generated/ in memory, and compare them with the files on disk.

:func:`render` is the one function that produces generated/: the derivation and every
emitter, as a dict of texts (nothing is written here). ``smallpert derive`` hands that set to
the project's one writer of output files (:mod:`smallpert.analysis.output`), which replaces
generated/ as a whole; ``smallpert derive --check`` compares it byte for byte with the files
on disk, including the set of files (:func:`differences`, :func:`state`).
"""

from __future__ import annotations

import difflib
from functools import partial
from pathlib import Path

from smallpert.derivation import parallel
from smallpert.derivation.emit_c import c_header, c_source
from smallpert.derivation.emit_casadi import casadi_module
from smallpert.derivation.emit_expressions import expressions_module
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
from smallpert.derivation.forms import forms, priming_relations
from smallpert.derivation.perturbation import expansion

#: The generated/ folder beside this derivation (of a source checkout, or of an installed copy).
GENERATED = Path(__file__).resolve().parent.parent / "generated"
FIX_COMMAND = "smallpert derive"
IGNORED_PARTS = ("__pycache__",)


def render(force_model: ForceModel | None = None, *, processes: int = 2) -> dict[str, str]:
    """Every generated file, keyed by its path relative to generated/ (POSIX form).

    Parameters
    ----------
    force_model : ForceModel, optional
        The model to derive; the default model when omitted.
    processes : int
        2 (the default) to run the emitters in two processes after the derivation
        (:func:`smallpert.derivation.parallel.texts`), 1 to run them all in this one. The
        files are the same either way.
    """
    force_model = force_model or ForceModel()
    here, there = emitter_jobs(force_model)
    files = parallel.texts(here, there, processes=processes)
    modules = tuple(sorted(name[:-3] for name in files if name.endswith(".py")))
    files["__init__.py"] = package_init(modules)
    return dict(sorted(files.items()))


def emitter_jobs(force_model: ForceModel) -> tuple[list[parallel.Job], list[parallel.Job]]:
    """The derivation, then every emitter as a job, in two shares of about equal time.

    The files of one form share their common-subexpression elimination, so they stay in
    one share; the share run by the child holds the lateral forms' files.
    """
    all_forms = forms(force_model)
    prime, unprime, _symbols = priming_relations()
    s, steps = expansion(force_model)
    per_form: dict[str, list[parallel.Job]] = {}
    for form in all_forms:
        per_form[form.name] = [
            (f"{form.name}.py", partial(numpy_module, form)),
            (f"octave/{form.name}_matrices.m", partial(octave_function, form)),
            (f"js/{form.name}.js", partial(js_module, form)),
            (f"latex/{form.name}.tex", partial(form_tex, form)),
            (f"c/{form.name}.h", partial(c_header, form)),
            (f"c/{form.name}.c", partial(c_source, form)),
        ]
    here: list[parallel.Job] = [
        job for form in all_forms if not form.name.startswith("lateral")
        for job in per_form[form.name]]
    here += [
        ("casadi_models.py", partial(casadi_module, all_forms)),
        ("latex/nonlinear.tex", nonlinear_tex),
        ("metadata.py", metadata_module),
        ("latex/assumptions.tex", assumptions_tex),
        ("latex/derivation.tex", partial(handout_tex, all_forms)),
        ("MODEL.md", partial(model_card, all_forms, force_model.excluded)),
    ]
    there: list[parallel.Job] = [
        job for form in all_forms if form.name.startswith("lateral")
        for job in per_form[form.name]]
    there += [
        ("latex/perturbation.tex", partial(perturbation_tex, s, steps)),
        ("expressions.py", partial(expressions_module, all_forms)),
        ("priming.py", partial(priming_module, prime, unprime)),
    ]
    return here, there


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
