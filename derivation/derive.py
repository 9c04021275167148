"""The one writer of generated/: render every generated file in memory, then write or check.

``smallpert derive`` renders all files, and only when every one rendered writes them, each
atomically (a temporary file in the same folder, then a rename), and removes files that no
longer belong. ``smallpert derive --check`` writes nothing and compares byte for byte,
including the set of files, printing a unified diff and the command that fixes it.
"""

from __future__ import annotations

import difflib
import os
import sys
import tempfile
from pathlib import Path

from derivation.emit_casadi import casadi_module
from derivation.emit_latex import form_tex, handout_tex, nonlinear_tex, perturbation_tex
from derivation.emit_numpy import numpy_module, package_init, priming_module
from derivation.emit_octave import octave_function
from derivation.force_model import ForceModel
from derivation.forms import forms, priming_relations
from derivation.perturbation import expansion

GENERATED = Path(__file__).resolve().parent.parent / "generated"
FIX_COMMAND = "smallpert derive"
IGNORED_PARTS = ("__pycache__",)


def render(model: ForceModel | None = None) -> dict[str, str]:
    """Every generated file, keyed by its path relative to generated/ (POSIX form)."""
    model = model or ForceModel()
    all_forms = forms(model)
    prime, unprime, _symbols = priming_relations()
    s, steps = expansion(model)
    files: dict[str, str] = {}
    for form in all_forms:
        files[f"{form.name}.py"] = numpy_module(form)
        files[f"octave/{form.name}_matrices.m"] = octave_function(form)
        files[f"latex/{form.name}.tex"] = form_tex(form)
    files["priming.py"] = priming_module(prime, unprime)
    files["casadi_models.py"] = casadi_module(all_forms)
    files["latex/nonlinear.tex"] = nonlinear_tex()
    files["latex/perturbation.tex"] = perturbation_tex(s, steps)
    files["latex/derivation.tex"] = handout_tex(all_forms)
    modules = tuple(sorted(name[:-3] for name in files if name.endswith(".py")))
    files["__init__.py"] = package_init(modules)
    return dict(sorted(files.items()))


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


def write_atomically(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file in the same folder and a rename."""
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(handle, "w", encoding="utf-8", newline="\n") as stream:
            stream.write(text)
        os.replace(temporary, path)
    except BaseException:
        os.unlink(temporary)
        raise


def write(files: dict[str, str], directory: Path) -> list[str]:
    """Write the rendered files and remove stale ones; return the changed paths."""
    current = files_on_disk(directory)
    changed = []
    for name, text in files.items():
        if current.get(name) != text:
            write_atomically(directory / name, text)
            changed.append(name)
    for name in sorted(set(current) - set(files)):
        (directory / name).unlink()
        changed.append(name)
    return changed


def main(check: bool = False, directory: Path = GENERATED) -> int:
    """Regenerate (or, with ``check``, verify) ``directory``; return an exit status."""
    files = render()
    if check:
        diff = differences(files, directory)
        if diff:
            sys.stdout.writelines(line if line.endswith("\n") else line + "\n" for line in diff)
            print(f"generated/ is not current: run `{FIX_COMMAND}`", file=sys.stderr)
            return 1
        print(f"generated/ is current ({len(files)} files)")
        return 0
    changed = write(files, directory)
    print(f"generated/: {len(files)} files, {len(changed)} changed"
          + "".join(f"\n  {name}" for name in changed))
    return 0
