"""A report document written in one format, with its figures as PNG and SVG beside it.

Every report of the program (``analyze``, ``control``, ``sweep``, ``validity``) is a
:class:`~smallpert.analysis.documents.Document`; :func:`render_report` turns it into the files
of one of :data:`~smallpert.analysis.reports.formats.REPORT_FORMATS` and
:func:`write_document` stages them in an output set (:mod:`smallpert.analysis.output`).

- ``md``: Markdown whose figures are PNG files beside it;
- ``html``: one self-contained page, MathML equations, inline SVG figures;
- ``tex``: LaTeX for pdflatex, the figures as PDF files beside it.

In each format every figure is also written as ``<name>.png`` and ``<name>.svg``, so that
the set always holds the pictures, whatever the format of the text. The same document
gives the same bytes (figures without dates, fixed SVG ids).

:func:`terminal_table` is a table's form on a terminal (a pipe table of plain text).
"""

from __future__ import annotations

from pathlib import Path

from smallpert.analysis.documents import (
    Document,
    Figure,
    Table,
    Text,
    render_html,
    render_latex,
    render_markdown,
)
from smallpert.analysis.documents.figures import figure_png, figure_svg
from smallpert.analysis.documents.model import (
    InlineContent,
    figure_stems,
    plain_text,
    walk_blocks,
)
from smallpert.analysis.output import OutputSet
from smallpert.analysis.reports.formats import REPORT_FORMATS

__all__ = ["figure_formats", "figure_names", "render_report", "terminal_table",
           "write_document"]


def _figures(document: Document) -> list[tuple[str, Figure]]:
    figures = [b for b in walk_blocks(document) if isinstance(b, Figure)]
    return list(zip(figure_stems(document), figures, strict=True))


def figure_names(document: Document) -> list[str]:
    """Return the PNG and SVG file names of the document's figures, in reading order.

    Parameters
    ----------
    document : Document
        A report document.

    Examples
    --------
    >>> from matplotlib.figure import Figure as MplFigure
    >>> from smallpert.analysis.documents import Section
    >>> figure_names(Document("R", [Section("F", [Figure(MplFigure(), name="bode")])]))
    ['bode.png', 'bode.svg']
    """
    return [f"{stem}.{suffix}" for stem, figure in _figures(document)
            if not figure.is_svg_text for suffix in ("png", "svg")]


def figure_formats(fmt: str) -> tuple[str, ...]:
    """Return the formats :func:`render_report` renders each figure in, for ``fmt``.

    PNG and SVG beside every report; LaTeX includes PDF.

    Parameters
    ----------
    fmt : {"md", "html", "tex"}
        The format of the main file.

    Examples
    --------
    >>> figure_formats("md"), figure_formats("tex")
    (('png', 'svg'), ('png', 'svg', 'pdf'))
    """
    return ("png", "svg", "pdf") if fmt == "tex" else ("png", "svg")


def render_report(document: Document, fmt: str, stem: str, *,
                  landscape: bool = False) -> dict[str, bytes]:
    """Return every file of ``document`` in format ``fmt`` (name -> bytes), writing nothing.

    Parameters
    ----------
    document : Document
        The report.
    fmt : {"md", "html", "tex"}
        The format of the main file, ``<stem>.md``, ``<stem>.html`` or ``<stem>.tex``.
    stem : str
        The main file's name without suffix (``report``, ``control``, ...).
    landscape : bool
        LaTeX only: A4 landscape pages, for reports of wide tables.

    Examples
    --------
    >>> from smallpert.analysis.documents import Paragraph, Section
    >>> doc = Document("Report", [Section("One", [Paragraph("text")])])
    >>> sorted(render_report(doc, "html", "report"))
    ['report.html']
    """
    if fmt not in REPORT_FORMATS:
        raise ValueError(f"format {fmt!r}: expected one of {', '.join(REPORT_FORMATS)}")
    if fmt == "md":
        rendering = render_markdown(document, figure_format="png")
    elif fmt == "html":
        rendering = render_html(document)
    else:
        rendering = render_latex(document, landscape=landscape,
                                 font_size=10 if landscape else 11)
    files = {f"{stem}{REPORT_FORMATS[fmt]}": rendering.encoded(), **rendering.files}
    for name, figure in _figures(document):
        if figure.is_svg_text:
            continue
        for suffix, draw in (("png", figure_png), ("svg", figure_svg)):
            file = f"{name}.{suffix}"
            if file not in files:
                data = draw(figure.source)
                files[file] = data if isinstance(data, bytes) else data.encode("utf-8")
    return dict(sorted(files.items()))


def write_document(out: OutputSet, stem: str, document: Document, fmt: str, *,
                   landscape: bool = False) -> list[Path]:
    """Stage the files of :func:`render_report` in ``out``; return their paths.

    Parameters
    ----------
    out : OutputSet
        The output set being written (:func:`smallpert.analysis.output.output_set`).
    stem : str
        The main file's name without suffix.
    document : Document
        The report.
    fmt : {"md", "html", "tex"}
        The format of the main file.
    landscape : bool
        LaTeX only: A4 landscape pages.

    Examples
    --------
    >>> import tempfile
    >>> from smallpert.analysis.documents import Paragraph, Section
    >>> from smallpert.analysis.output import output_set
    >>> doc = Document("Report", [Section("One", [Paragraph("text")])])
    >>> with output_set(Path(tempfile.mkdtemp()) / "r", command="example") as out:
    ...     [p.name for p in write_document(out, "report", doc, "tex")]
    ['report.tex']
    """
    files = render_report(document, fmt, stem, landscape=landscape)
    return [out.write_bytes(name, data) for name, data in files.items()]


def terminal_table(table: Table) -> list[str]:
    """Return a table as the lines of a pipe table of plain text, for a terminal.

    Math is shown as its LaTeX source and strong text between ``**`` (the only style a
    verdict uses); a ``|`` inside a cell is written ``\\|`` so that the columns stay apart.

    Parameters
    ----------
    table : Table
        The table of a report.

    Examples
    --------
    >>> print("\\n".join(terminal_table(Table(["loop", "stable"], [["pitch_hold", "yes"]]))))
    | loop | stable |
    |---|---|
    | pitch_hold | yes |
    """
    def cell(content: InlineContent) -> str:
        return "".join(f"**{part.value}**" if isinstance(part, Text) and part.style == "strong"
                       else plain_text((part,)) for part in content).replace("|", "\\|")

    def row(cells: tuple[InlineContent, ...]) -> str:
        return "| " + " | ".join(cell(c) for c in cells) + " |"

    return [row(table.header), "|" + "---|" * len(table.header),
            *(row(cells) for cells in table.rows)]
