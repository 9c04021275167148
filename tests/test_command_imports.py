"""What each command imports of the heavy libraries: only the ones its work needs.

A command cannot start faster than the libraries it imports (issue 25's yardsticks): one
that draws no figure must not load matplotlib, one that builds no closed loop must not
load python-control (scipy.signal with it), one that does no symbolic work must not load
sympy. Each case runs the command in a fresh interpreter, as a user does, and reads
``sys.modules`` after it has finished.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

HEAVY = ("sympy", "matplotlib", "control", "scipy", "scipy.signal", "scipy.optimize",
         "casadi")

_CODE = """\
import json, sys
from smallpert.analysis.cli import main
try:
    main({arguments!r})
except SystemExit:
    pass
print(json.dumps(sorted(m for m in {heavy!r} if m in sys.modules)))
"""


def _loaded(arguments: list[str], tmp_path, env: dict[str, str] | None = None) -> set[str]:
    import os

    code = _CODE.format(arguments=arguments, heavy=HEAVY)
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=tmp_path, env={**os.environ, **(env or {})}, check=True)
    return set(json.loads(run.stdout.strip().splitlines()[-1]))


@pytest.mark.parametrize(("arguments", "expected"), [
    # numpy only: the aircraft file, the eigenvalues and the names of the modes
    (["modes", "f104a", "--json"], set()),
    # the analysis without figures: numpy only (no scipy: poles, zeros, responses in numpy)
    (["analyze", "--no-figures", "--out", "report"], set()),
    # a hand derivation checked against the emitted expressions: sympy, no figure or loop
    (["verify", "{examples}/verify/body_axis.toml", "f104a"], {"sympy"}),
    # the loops built, designed and measured without python-control
    (["control", "f104a", "--quiet", "--channel", "theta_elevator"],
     {"scipy", "scipy.optimize"}),
])
def test_a_command_loads_only_the_libraries_it_needs(arguments, expected, tmp_path):
    from pathlib import Path

    examples = Path(__file__).resolve().parents[1] / "examples"
    arguments = [a.format(examples=examples) for a in arguments]
    assert _loaded(arguments, tmp_path) == expected


@pytest.mark.slow
def test_the_handout_designs_its_loops_without_python_control(tmp_path):
    # The handout designs the loops of its Figures 2-4 (drawn with matplotlib) and runs the
    # nonlinear study (CasADi, scipy's integrator): python-control is not among them.
    loaded = _loaded(["handout", "--no-cache", "--out", "handout"], tmp_path)
    assert "control" not in loaded and "scipy.signal" not in loaded
    assert {"matplotlib", "casadi", "scipy.optimize"} <= loaded
    assert "sympy" not in loaded


@pytest.mark.slow
def test_a_cached_handout_loads_neither_matplotlib_nor_scipy(tmp_path):
    # The second run with the same inputs finds its figures and the facts of its loops and
    # nonlinear study in the cache: nothing to draw, design or integrate.
    env = {"SMALLPERT_CACHE_DIR": str(tmp_path / "cache")}
    _loaded(["handout", "--out", "first"], tmp_path, env)
    loaded = _loaded(["handout", "--out", "second"], tmp_path, env)
    assert not loaded & {"matplotlib", "scipy", "control", "sympy"}


@pytest.mark.parametrize("command, collector_on", [
    ("derive", False), ("verify", False), ("modes", True), ("analyze", True),
    ("handout", True), ("sweep", True)])
def test_the_program_runs_only_the_symbolic_commands_without_the_cyclic_collector(
        command, collector_on, monkeypatch):
    # derive and verify build sympy trees, which hold no cycle; a command that draws
    # figures needs the collector (matplotlib's figures are freed only by it).
    import gc

    from smallpert.analysis import cli

    seen = []
    monkeypatch.setattr(cli, "main", lambda arguments: seen.append(gc.isenabled()) or 2)
    monkeypatch.setattr(sys, "argv", ["smallpert", command, "f104a"])
    try:
        with pytest.raises(SystemExit) as ended:
            cli.run()
    finally:
        gc.enable()
    assert ended.value.code == 2 and seen == [collector_on]
