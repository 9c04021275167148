"""The student report's Figures 2–4 redone: step command, step disturbance, errors; with units.

Figure 2: response to a step command; Figure 3: response to a step disturbance at the
plant input with no command; Figure 4: the error ``ref − y`` in both cases; one panel per
loop, from the designed loops' own closed-loop systems (python-control). Angles are shown
in degrees and speed in ft/s (display conversion only; the computation is in rad). A loop
that was not designed, or whose closed loop is unstable, has a panel saying so instead of
a diverging curve. ``smallpert control``'s report and the teaching handout draw them here.

Every function returns matplotlib figures (no pyplot, nothing written).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from smallpert.analysis.reports.display import display_unit, symbol
from smallpert.analysis.reports.linear_figures import fixed_margins

__all__ = ["CLOSED_LOOP_FIGURES", "FIGURES", "closed_loop_figure", "closed_loop_figures",
           "closed_loop_response", "plotted"]

#: Figure name -> (title, curves: (case of :func:`closed_loop_response`, colour, label)).
FIGURES = {
    "figure2_command": ("Step command (the student report's Figure 2)",
                        (("command", "C0", "response to the command"),)),
    "figure3_disturbance": ("Step disturbance at the plant input, no command (the seed "
                            "report's Figure 3)",
                            (("disturbance", "C3", "response to the disturbance"),)),
    "figure4_error": ("Error, reference − output (the student report's Figure 4)",
                      (("command error", "C0", "after the command"),
                       ("disturbance error", "C3", "after the disturbance"))),
}
#: (name, title) of each figure, in the order of the reports.
CLOSED_LOOP_FIGURES: tuple[tuple[str, str], ...] = tuple(
    (key, title) for key, (title, _) in FIGURES.items())


def plotted(loop: Any) -> bool:
    """Whether a loop has responses to plot: designed, and stable (an unstable one diverges).

    Parameters
    ----------
    loop : DesignedLoop
        An evaluated loop of :func:`smallpert.analysis.closed_loop.evaluation.design_loops`.
    """
    return (loop.closed is not None and loop.evaluation is not None
            and bool(loop.evaluation.stable))


def closed_loop_response(loop: Any, case: str, points: int = 1201
                         ) -> tuple[np.ndarray, np.ndarray]:
    """Return (time s, output in plant units) of one designed loop for one case.

    Parameters
    ----------
    loop : DesignedLoop
        A designed loop (its ``closed`` system, steps and horizon).
    case : str
        "command" (step of ``loop.command_step`` on the reference), "disturbance" (step of
        ``loop.disturbance_step`` at the plant input), or either followed by " error" for
        the error signal reference − output.
    points : int
        Number of time points over ``loop.horizon``.

    Examples
    --------
    >>> import warnings
    >>> from smallpert.analysis.aircraft import load_aircraft
    >>> from smallpert.analysis.closed_loop.evaluation import design_loops
    >>> from smallpert.analysis.linear.statespace import longitudinal_statespace
    >>> c = load_aircraft("f104a").condition()
    >>> with warnings.catch_warnings():
    ...     warnings.simplefilter("ignore")
    ...     (loop,) = design_loops({"longitudinal": longitudinal_statespace(c)}, ["pitch_hold"])
    >>> t, y = closed_loop_response(loop, "command")
    >>> round(float(y[-1] / loop.command_step), 3)  # integral action: no steady error
    1.0
    """
    import scipy.linalg

    source, _, error = case.partition(" ")
    signal = f"{loop.output}_error" if error else loop.output
    given = loop.command if source == "command" else loop.disturbance
    size = loop.command_step if source == "command" else loop.disturbance_step
    time = np.linspace(0.0, loop.horizon, points)
    path = loop.closed[signal, given]
    a, b, c, d = path.A, path.B, path.C, path.D
    n = a.shape[0]
    inputs = size * np.ones((1, points))
    # python-control's forced_response, step for step (its figures, to the last pixel,
    # without its import): the input interpolated linearly between samples (first-order
    # hold, exact for this constant step), x_{k+1} = A_d·x_k + B_d0·u_k + B_d1·u_{k+1} with
    # A_d, B_d0, B_d1 from the exponential of [[A, B, 0], [0, 0, I], [0, 0, 0]]·Δt
    # (Franklin, Powell & Workman, *Digital Control of Dynamic Systems*, 1998, ch. 4)
    dt = (time[-1] - time[0]) / (points - 1)
    expm = scipy.linalg.expm(np.block([[a * dt, b * dt, np.zeros((n, 1))],
                                       [np.zeros((1, n + 1)), np.identity(1)],
                                       [np.zeros((1, n + 2))]]))
    ad, bd1 = expm[:n, :n], expm[:n, n + 1:]
    bd0 = expm[:n, n:n + 1] - bd1
    states = np.zeros((n, points))
    for k in range(1, points):
        states[:, k] = ad @ states[:, k - 1] + bd0 @ inputs[:, k - 1] + bd1 @ inputs[:, k]
    return time, np.squeeze(c @ states + d @ inputs)


def _panel(axis: Any, loop: Any, key: str, curves: Sequence[tuple[str, str, str]]) -> None:
    unit, scale = display_unit(loop.output)
    disturbance = loop.disturbance.removeprefix("d_")
    d_unit, d_scale = display_unit(disturbance)
    if not plotted(loop):
        why = loop.design_error or "closed loop unstable"
        axis.text(0.5, 0.5, f"{loop.name}\nnot plotted:\n{why}", ha="center", va="center",
                  fontsize=10, transform=axis.transAxes, wrap=True)
        axis.set_axis_off()
        return
    for case, colour, label in curves:
        time, value = closed_loop_response(loop, case)
        axis.plot(time, scale * value, color=colour, lw=1.5, label=label)
    axis.axhline(0.0, color="0.6", lw=0.6)
    axis.set_title(f"{loop.name}: {loop.title}\ncommand {loop.command_step * scale:g} "
                   f"{unit}, disturbance {loop.disturbance_step * d_scale:g} {d_unit} "
                   f"of {symbol(disturbance)}", fontsize=10)
    axis.set_xlabel("time (s)")
    what = "error in " if key == "figure4_error" else ""
    axis.set_ylabel(f"{what}{symbol(loop.output)} ({unit})")
    axis.grid(alpha=0.3)
    if len(curves) > 1:
        axis.legend(fontsize=9)


def closed_loop_figures(loops: Sequence[Any]) -> list[tuple[str, str, Any]]:
    """Return (name, title, figure) of Figures 2, 3 and 4, one panel per loop.

    Two columns of panels up to four loops, four beyond.

    Parameters
    ----------
    loops : sequence of DesignedLoop
        Evaluated loops of :func:`smallpert.analysis.closed_loop.evaluation.design_loops`.

    Examples
    --------
    >>> import warnings
    >>> from smallpert.analysis.aircraft import load_aircraft
    >>> from smallpert.analysis.closed_loop.evaluation import design_loops
    >>> from smallpert.analysis.linear.statespace import longitudinal_statespace
    >>> c = load_aircraft("f104a").condition()
    >>> with warnings.catch_warnings():
    ...     warnings.simplefilter("ignore")
    ...     loops = design_loops({"longitudinal": longitudinal_statespace(c)}, ["pitch_hold"])
    >>> [name for name, _, _ in closed_loop_figures(loops)]
    ['figure2_command', 'figure3_disturbance', 'figure4_error']
    """
    return [(key, title, closed_loop_figure(loops, key)) for key, title in CLOSED_LOOP_FIGURES]


def closed_loop_figure(loops: Sequence[Any], key: str) -> Any:
    """Return one of Figures 2, 3 and 4 (``key`` of :data:`CLOSED_LOOP_FIGURES`).

    Parameters
    ----------
    loops : sequence of DesignedLoop
        Evaluated loops of :func:`smallpert.analysis.closed_loop.evaluation.design_loops`.
    key : str
        ``figure2_command``, ``figure3_disturbance`` or ``figure4_error``.
    """
    from matplotlib.figure import Figure

    title, curves = FIGURES[key]
    columns = min(len(loops), 2) if len(loops) <= 4 else 4
    columns = max(1, columns)
    rows = max(1, math.ceil(len(loops) / columns))
    figure = Figure(figsize=(6.2 * columns, 3.4 * rows + 0.6))
    axes = figure.subplots(rows, columns, squeeze=False)
    for axis, loop in zip(axes.flat, loops):
        _panel(axis, loop, key, curves)
    for axis in list(axes.flat)[len(loops):]:
        axis.set_visible(False)
    figure.suptitle(f"{title}; linear plant, closed loop", fontsize=12)
    fixed_margins(figure, top=0.95, hspace=0.75, wspace=0.25)
    return figure
