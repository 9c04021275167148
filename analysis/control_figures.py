"""The seed's Figures 2–4 redone: step command, step disturbance, errors; with units.

Figure 2: response to a step command; Figure 3: response to a step disturbance at the
plant input with no command; Figure 4: the error ``ref − y`` in both cases. Angles are
shown in degrees and speed in ft/s (display conversion only; the computation is in rad).
"""

from __future__ import annotations

import io
import math
import os
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import control as ct
import numpy as np

from analysis.channels import DEG

#: Display unit and factor from plant units, per signal.
DISPLAY = {"theta": ("deg", 1.0 / DEG), "phi": ("deg", 1.0 / DEG), "psi": ("deg", 1.0 / DEG),
           "beta": ("deg", 1.0 / DEG), "u": ("ft/s", 1.0), "delta_T": ("lbf", 1.0),
           "delta_e": ("deg", 1.0 / DEG), "delta_a": ("deg", 1.0 / DEG),
           "delta_r": ("deg", 1.0 / DEG)}


def write_atomic(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file in the same directory.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     write_atomic(Path(d) / "x.txt", b"ok")
    ...     sorted(p.name for p in Path(d).iterdir())
    ['x.txt']
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def _responses(loop: Any) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    t = np.linspace(0.0, loop.horizon, 2001)
    out = {}
    for key, inp, size, sig in (("command", loop.command, loop.command_step, loop.output),
                                ("disturbance", loop.disturbance, loop.disturbance_step,
                                 loop.output),
                                ("command_error", loop.command, loop.command_step,
                                 f"{loop.output}_error"),
                                ("disturbance_error", loop.disturbance, loop.disturbance_step,
                                 f"{loop.output}_error")):
        r = ct.forced_response(loop.closed[sig, inp], timepts=t, inputs=size * np.ones_like(t))
        out[key] = (t, np.squeeze(r.outputs))
    return out


def write_figures(loops: Sequence[Any], out_dir: Path) -> list[str]:
    """Write Figures 2–4 as PNG files (atomically) and return their file names.

    ``loops`` are evaluated :class:`analysis.control_report.DesignedLoop` objects.

    Examples
    --------
    >>> import tempfile
    >>> from analysis.aircraft import load_aircraft
    >>> from analysis.statespace import longitudinal_model
    >>> models = {"longitudinal": longitudinal_model(load_aircraft("f104a").condition("FC1"))}
    >>> from analysis.control_report import design_loops
    >>> with tempfile.TemporaryDirectory() as d:
    ...     write_figures(design_loops(models, ["theta_elevator"]), Path(d))
    ['figure2_command.png', 'figure3_disturbance.png', 'figure4_error.png']
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    responses = [_responses(loop) for loop in loops]
    cols = 4
    rows = max(1, math.ceil(len(loops) / cols))
    specs = (("figure2_command.png", "Figure 2. Closed loop: response to a step command",
              (("command", "C0", "command"),)),
             ("figure3_disturbance.png",
              "Figure 3. Closed loop: step disturbance at the plant input, no command",
              (("disturbance", "C3", "disturbance"),)),
             ("figure4_error.png", "Figure 4. Error ref − y: after the command and the disturbance",
              (("command_error", "C0", "command error"),
               ("disturbance_error", "C3", "disturbance error"))))
    names = []
    for filename, suptitle, curves in specs:
        fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.0 * rows), squeeze=False)
        for ax, loop, resp in zip(axes.flat, loops, responses):
            unit, scale = DISPLAY[loop.output]
            for key, color, label in curves:
                t, y = resp[key]
                ax.plot(t, scale * y, color=color, label=label)
            dunit, dscale = DISPLAY[loop.disturbance.removeprefix("d_")]
            ax.set_title(f"{loop.name}\ncommand {loop.command_step * scale:g} {unit}, "
                         f"disturbance {loop.disturbance_step * dscale:g} {dunit}", fontsize=8)
            ax.set_xlabel("time (s)")
            what = f"error in {loop.output}" if filename.startswith("figure4") else loop.output
            ax.set_ylabel(f"{what} ({unit})")
            ax.grid(True, alpha=0.3)
            if len(curves) > 1:
                ax.legend(fontsize=7)
        for ax in list(axes.flat)[len(loops):]:
            ax.set_visible(False)
        fig.suptitle(suptitle)
        fig.tight_layout()
        buffer = io.BytesIO()
        fig.savefig(buffer, format="png", dpi=90)
        plt.close(fig)
        write_atomic(out_dir / filename, buffer.getvalue())
        names.append(filename)
    return names
