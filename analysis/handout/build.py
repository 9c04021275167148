"""The handout as a list of section builders, its answers, and the files of each format.

:data:`SECTIONS` is the handout, in order: each builder takes the
:class:`~smallpert.analysis.handout.context.HandoutContext` and returns one
:class:`~smallpert.analysis.documents.Section`; a new section is one function added here. The
exercises' answers are a second document, so that a class can be given the handout
without them.

:func:`render_handout` renders both documents in one format, writing nothing;
:func:`write_handout` puts the files in a directory through :mod:`smallpert.analysis.output` (the
directory is replaced as a whole). The same inputs give the same bytes: figures are
rendered without dates and with fixed ids, and there is no date unless one is given.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from smallpert.analysis.documents import (
    Document,
    Paragraph,
    Rendering,
    Section,
    Text,
    render_html,
    render_latex,
    render_markdown,
)
from smallpert.analysis.handout.approximations import approximations_section
from smallpert.analysis.handout.content import (
    aircraft_section,
    condition_metadata,
    equations_section,
    figures_section,
    flying_qualities_section,
    matrices_section,
    modes_section,
    transfer_function_section,
)
from smallpert.analysis.handout.context import HandoutContext
from smallpert.analysis.handout.exercises import (
    answers_sections,
    exercise_sections,
    solve_exercises,
)
from smallpert.analysis.handout.explorer import explorer_section
from smallpert.analysis.handout.nomenclature import nomenclature_section
from smallpert.analysis.output import output_set

__all__ = ["FIGURE_FORMATS", "FORMATS", "SECTIONS", "answers_document", "build_documents",
           "exercises_section", "handout_document", "render_handout", "write_handout"]


def exercises_section(context: HandoutContext) -> Section:
    """The exercises; their answers are in the separate answers document.

    Parameters
    ----------
    context : HandoutContext
        The inputs of the handout: the analysis of the condition, and the nonlinear study
        and closed loops when first asked for.
    """
    return Section("Exercises", [
        Paragraph("Each exercise uses the numbers of this handout; the answers, computed "
                  "from the same model, are in the separate answers file."),
    ], exercise_sections(solve_exercises(context)))


#: The handout's sections, in order.
SECTIONS: tuple[Callable[[HandoutContext], Section], ...] = (
    equations_section, nomenclature_section, aircraft_section, matrices_section,
    transfer_function_section, modes_section, flying_qualities_section, figures_section,
    approximations_section, exercises_section, explorer_section)

#: Format -> (main file stem's suffix, renderer).
FORMATS: dict[str, tuple[str, Callable[[Document], Rendering]]] = {
    "html": (".html", render_html),
    "tex": (".tex", render_latex),
    "md": (".md", render_markdown),
}

#: Format -> the formats its renderer asks each figure for (HTML holds SVG inline,
#: Markdown SVG files, LaTeX PDF files).
FIGURE_FORMATS: dict[str, tuple[str, ...]] = {"html": ("svg",), "tex": ("pdf",),
                                              "md": ("svg",)}


def _title(context: HandoutContext) -> list[str | Text]:
    return ["Small perturbations of the ", Text(context.aircraft.name), ", condition ",
            Text(context.condition.name)]


def handout_document(context: HandoutContext) -> Document:
    """Return the handout: every builder of :data:`SECTIONS`, in order.

    Parameters
    ----------
    context : HandoutContext
        The inputs of the handout: the analysis of the condition, and the nonlinear study
        and closed loops when first asked for.

    Examples
    --------
    >>> from smallpert.analysis.aircraft import load_aircraft
    >>> a = load_aircraft("f104a")
    >>> document = handout_document(HandoutContext.for_condition(a, a.condition("M0.8")))
    >>> [s.title[0].value for s in document.sections][1:4]
    ['Nomenclature', 'The aircraft and its data', 'The numbers: ']
    """
    return Document(_title(context), [build(context) for build in SECTIONS],
                    subtitle="A teaching handout: the derivation, the aircraft, the numbers, "
                             "the figures and exercises",
                    metadata=condition_metadata(context), date=context.date)


def answers_document(context: HandoutContext) -> Document:
    """Return the answers to the handout's exercises, computed from the same model.

    Parameters
    ----------
    context : HandoutContext
        The inputs of the handout: the analysis of the condition, and the nonlinear study
        and closed loops when first asked for.

    Examples
    --------
    >>> from smallpert.analysis.aircraft import load_aircraft
    >>> a = load_aircraft("f104a")
    >>> document = answers_document(HandoutContext.for_condition(a, a.condition()))
    >>> document.sections[0].title[0].value
    'Answer 1: The short-period approximation'
    """
    title: list[str | Text] = ["Answers: ", *_title(context)]
    return Document(title, answers_sections(solve_exercises(context)),
                    subtitle="Answers to the exercises of the handout",
                    metadata=condition_metadata(context), date=context.date)


def build_documents(context: HandoutContext) -> tuple[Document, Document]:
    """Return (handout, answers).

    Parameters
    ----------
    context : HandoutContext
        The inputs of the handout: the analysis of the condition, and the nonlinear study
        and closed loops when first asked for.
    """
    return handout_document(context), answers_document(context)


def render_handout(context: HandoutContext, fmt: str) -> dict[str, bytes]:
    """Return every file of the handout in format ``fmt`` (name -> bytes), writing nothing.

    ``handout.<ext>`` and ``answers.<ext>``, and the figures the format keeps beside them
    (PDF for LaTeX, SVG for Markdown; HTML holds its figures inline).

    Parameters
    ----------
    context : HandoutContext
        The inputs of the handout: the analysis of the condition, and the nonlinear study
        and closed loops when first asked for.
    fmt : {"html", "tex", "md"}
        The format (:data:`FORMATS`).
    """
    suffix, render = FORMATS[fmt]
    files: dict[str, bytes] = {}
    for stem, document in zip(("handout", "answers"), build_documents(context)):
        rendering = render(document)
        files[f"{stem}{suffix}"] = rendering.encoded()
        for name, data in rendering.files.items():
            if name in files and files[name] != data:
                raise ValueError(f"the handout and its answers both have a file {name!r}")
            files[name] = data
    return dict(sorted(files.items()))


def write_handout(context: HandoutContext, directory: str | Path, fmt: str) -> list[Path]:
    """Replace ``directory`` with the handout's files in format ``fmt``; return their paths.

    Parameters
    ----------
    context : HandoutContext
        The inputs of the handout: the analysis of the condition, and the nonlinear study
        and closed loops when first asked for.
    directory : str or Path
        The output directory, replaced as a whole.
    fmt : {"html", "tex", "md"}
        The format (:data:`FORMATS`).

    Examples
    --------
    >>> import tempfile
    >>> from smallpert.analysis.aircraft import load_aircraft
    >>> a = load_aircraft("f104a")
    >>> context = HandoutContext.for_condition(a, a.condition("M1.1"))
    >>> out = Path(tempfile.mkdtemp()) / "handout"
    >>> [p.name for p in write_handout(context, out, "html")]
    ['answers.html', 'handout.html']
    """
    files = render_handout(context, fmt)
    with output_set(directory, command="smallpert handout") as out:
        return [out.write_bytes(name, data) for name, data in files.items()]
