"""The handout renderers: sound HTML, LaTeX that compiles, Markdown that balances.

Everything is checked on the demonstration handout (every block type, the project's
generated LaTeX fragments, two real matplotlib figures) and on a hostile handout whose
text holds markup of each format, TeX commands that read files or run programs,
terminal escape codes, NUL and newlines.
"""

from __future__ import annotations

import hashlib
import os
import re
import shutil
import subprocess
import sys
import zlib
from importlib.resources import files
from pathlib import Path
from xml.etree import ElementTree

import pytest

from smallpert.analysis.documents import (
    Code,
    Document,
    DocumentError,
    Equation,
    Figure,
    ItemList,
    Math,
    Note,
    Paragraph,
    Section,
    Table,
    Text,
    render_html,
    render_latex,
    render_markdown,
)
from smallpert.analysis.documents.demo import (
    DEMONSTRATION_PAGE,
    demonstration_document,
    pole_figure,
    step_figure,
)
from smallpert.analysis.documents.figures import figure_svg
from smallpert.analysis.documents.latexmath import (
    MATH_COMMANDS,
    MATH_ENVIRONMENTS,
    _to_mathml,
    equations_from_fragment,
    to_mathml,
)
from smallpert.analysis.documents.model import walk_blocks

HTML_NS = "{http://www.w3.org/1999/xhtml}"
SVG = "{http://www.w3.org/2000/svg}"
MATHML = "{http://www.w3.org/1998/Math/MathML}"
XLINK_HREF = "{http://www.w3.org/1999/xlink}href"

# Text that each format would take for markup, commands or terminal control if it
# were passed on raw.
HOSTILE = [
    "<script>alert(1)</script>",
    "</svg></math></p><img src=x onerror=alert(1)>",
    "costs $5 and $6 | pipe",
    r"\input{canary} \input{/etc/passwd}",
    r"\immediate\write18{touch pwned} \write18{touch pwned}",
    "^^5cinput{canary}",
    "\x1b[31mred\x1b[0m and NUL\x00 and bell\x07",
    "line one\n# heading?\n- item?\n| a | b |",
    "50% & #1 _x_ ~y~ {z} `q` *e* [l](//evil.example)",
    "\u202eright-to-left override",
]


def inline_parts(document):
    """Every inline part of the document, in no particular order."""
    contents = [document.title, *(c for pair in document.metadata for c in pair)]
    if document.subtitle is not None:
        contents.append(document.subtitle)

    def visit(section):
        contents.append(section.title)
        for sub in section.subsections:
            visit(sub)

    for section in document.sections:
        visit(section)
    for block in walk_blocks(document):
        if isinstance(block, Paragraph):
            contents.append(block.content)
        elif isinstance(block, Table):
            contents += [block.caption, *block.header, *block.notes,
                         *(cell for row in block.rows for cell in row)]
        elif isinstance(block, Figure):
            contents.append(block.caption)
        elif isinstance(block, ItemList):
            contents += list(block.items)
        elif isinstance(block, Note):
            contents += [block.title, block.content]
    return [part for content in contents for part in content]


def pdf_page_count(data: bytes) -> int:
    """Count ``/Type /Page`` objects, also inside compressed object streams."""
    chunks = [data]
    for match in re.finditer(rb"stream\r?\n(.*?)endstream", data, re.DOTALL):
        try:
            chunks.append(zlib.decompress(match.group(1)))
        except zlib.error:
            continue
    return sum(len(re.findall(rb"/Type\s*/Page(?![a-zA-Z])", chunk)) for chunk in chunks)


def require_tool(name: str, variable: str):
    path = shutil.which(name)
    if path is None:
        if os.environ.get(variable):
            pytest.fail(f"{name} is not installed and {variable} is set")
        pytest.skip(f"{name} is not installed (set {variable} to make this a failure)")
    return path


def compile_latex(rendering, directory: Path, *extra: str) -> tuple[bytes, str]:
    """Write the rendering, run pdflatex twice (longtable widths), return (pdf, log)."""
    pdflatex = require_tool("pdflatex", "SMALLPERT_REQUIRE_LATEX")
    directory.mkdir(parents=True, exist_ok=True)
    (directory / "handout.tex").write_text(rendering.text, encoding="utf-8")
    for name, data in rendering.files.items():
        (directory / name).write_bytes(data)
    for _ in range(2):
        result = subprocess.run(
            [pdflatex, "-interaction=nonstopmode", "-halt-on-error", *extra, "handout.tex"],
            cwd=directory, capture_output=True, text=True, errors="replace", timeout=300,
            stdin=subprocess.DEVNULL)
        log = (directory / "handout.log").read_text(errors="replace")
        assert result.returncode == 0, log[-3000:]
    return (directory / "handout.pdf").read_bytes(), log


@pytest.fixture(scope="module")
def demo():
    return demonstration_document()


@pytest.fixture(scope="module")
def html(demo):
    return render_html(demo)


@pytest.fixture(scope="module")
def page(html):
    return ElementTree.fromstring(html.text)


@pytest.fixture(scope="module")
def latex(demo):
    return render_latex(demo)


@pytest.fixture(scope="module")
def markdown(demo):
    return render_markdown(demo)


def hostile_document(canary_figure: bool = True) -> Document:
    from matplotlib.figure import Figure as MatplotlibFigure

    texts = [Text(h) for h in HOSTILE]
    figure = MatplotlibFigure(figsize=(3, 2))
    figure.add_subplot().set_title(HOSTILE[1] + HOSTILE[6])
    blocks = [
        *(Paragraph(["before ", t, " after"]) for t in texts),
        Table([Text(h) for h in HOSTILE[:3]], [[Text(h) for h in HOSTILE[3:6]],
                                              [Text(h) for h in HOSTILE[6:9]]],
              caption=texts[7], notes=[texts[8]]),
        Figure(figure, caption=texts[0], alt=HOSTILE[1]),
        ItemList(texts),
        ItemList(texts, ordered=True),
        Note(texts[4], title=texts[2]),
        Code("\n".join(HOSTILE) + "\n\\end{verbatim}\n```\n"),
    ]
    return Document(texts[1], [Section(texts[7], blocks, [Section(texts[3], blocks[:2])])],
                    subtitle=texts[6], metadata=[(texts[0], texts[2])], date=HOSTILE[6])


# --- The demonstration handout -------------------------------------------------------


def test_demonstration_uses_every_block_type_and_real_fragments(demo):
    kinds = {type(b).__name__ for b in walk_blocks(demo)}
    assert kinds == {"Paragraph", "Equation", "Table", "Figure", "ItemList", "Note", "Code",
                     "Embedded"}
    fragment = files("smallpert.generated").joinpath("latex/longitudinal.tex").read_text()
    equations = [b for b in walk_blocks(demo) if isinstance(b, Equation)]
    assert equations_from_fragment(fragment)[0] in equations
    assert any(e.aligned for e in equations)
    assert {b.name for b in walk_blocks(demo) if isinstance(b, Figure)} == {"step", "poles"}


def test_html_is_a_well_formed_self_contained_page(html, page):
    assert html.text.startswith("<!DOCTYPE html>\n<html lang=\"en\">")
    assert html.files == {}
    assert page.tag == "html" and page.get("lang") == "en"
    head = page.find("head")
    assert head.find("meta").get("charset") == "utf-8"
    title = r"Small perturbations of a rigid aircraft: \delta_{e} to \theta"
    assert head.find("title").text == title
    tags = {element.tag for element in page.iter()}
    assert not tags & {"script", "link", "img", "object", "embed"}
    # The one frame is the embedded page, given inline: nothing to fetch, its text intact.
    (frame,) = page.iter("iframe")
    assert frame.get("src") is None and frame.get("srcdoc") == DEMONSTRATION_PAGE


def test_html_has_mathml_for_every_equation_and_inline_math(demo, page):
    equations = [b for b in walk_blocks(demo) if isinstance(b, Equation)]
    inline_math = [p for p in inline_parts(demo) if isinstance(p, Math)]
    blocks = [d for d in page.iter("div") if d.get("class") == "equation"]
    assert len(blocks) == len(equations) == 3
    for block, equation in zip(blocks, equations):
        (math,) = list(block)
        assert math.tag == f"{MATHML}math" and math.get("display") == "block"
        assert math.get("alttext") == " ".join(equation.latex.split())
    inline = [m for m in page.iter(f"{MATHML}math") if m.get("display") == "inline"]
    assert len(inline) == len(inline_math) > 20
    # Nothing left unconverted: latex2mathml would leave "\command" in an <mi>.
    for element in page.iter():
        if element.tag in (f"{MATHML}mi", f"{MATHML}mo"):
            assert not (element.text or "").startswith("\\"), element.text
    aligned = blocks[1][0]
    assert len(list(aligned.iter(f"{MATHML}mtr"))) == 12  # nonlinear.tex's twelve rows


def test_html_inline_svgs_are_well_formed_with_unique_ids(demo, html, page):
    figures = [b for b in walk_blocks(demo) if isinstance(b, Figure)]
    raw_ids = [set(re.findall(r'id="([^"]+)"', figure_svg(f.source))) for f in figures]
    assert raw_ids[0] & raw_ids[1]  # matplotlib reuses ids (figure_1, patch_1, ...) ...
    svg_texts = re.findall(r"<svg\b.*?</svg>", html.text, re.DOTALL)
    assert len(svg_texts) == len(figures) == 2
    for text in svg_texts:
        root = ElementTree.fromstring(text)
        assert root.tag == f"{SVG}svg" and root.get("role") == "img"
        assert len(list(root.iter(f"{SVG}text"))) > 5  # labels are text, not paths
    ids = [e.get("id") for e in page.iter() if e.get("id") is not None]
    assert len(ids) == len(set(ids))  # ... and the page's ids are unique
    references = re.findall(r'url\(#([^)]+)\)|href="#([^"]+)"', html.text)
    assert references
    for reference in references:
        assert "".join(reference) in ids


def test_html_references_nothing_over_the_network(html, page):
    for element in page.iter():
        for key, value in element.attrib.items():
            if key.rsplit("}", 1)[-1] in ("src", "href", "action", "data", "poster"):
                assert value.startswith(("#", "data:image/")), (element.tag, value)
            for url in re.findall(r"url\(([^)]*)\)", value):
                assert url.strip("'\" ").startswith("#"), value
    styles = " ".join(s.text or "" for s in page.iter() if s.tag.endswith("style"))
    assert "@import" not in styles and "@font-face" not in styles
    assert all(u.strip("'\" ").startswith("#") for u in re.findall(r"url\(([^)]*)\)", styles))
    # "http" occurs only in namespace names, which are never fetched.
    for match in re.finditer(r"https?:|//[A-Za-z]", html.text):
        before = html.text[max(0, match.start() - 20):match.start()]
        assert re.search(r'xmlns(:xlink)?="(https?:)?$', before), html.text[match.start() - 40:
                                                                           match.end() + 40]


def test_renderings_are_reproducible_byte_for_byte(html, latex, markdown):
    again = demonstration_document()
    assert render_html(again) == html
    assert render_latex(again) == latex
    assert render_markdown(again) == markdown
    assert all(name.endswith(".pdf") for name in latex.files)
    assert re.search(r"\d{4}-\d\d-\d\d|CreationDate", html.text + latex.text) is None


def digest_in_subprocess(seed: str) -> str:
    script = ("import hashlib\n"
              "from smallpert.analysis.documents import (\n"
              "    render_html, render_latex, render_markdown)\n"
              "from smallpert.analysis.documents.demo import demonstration_document\n"
              "d = demonstration_document(); h = hashlib.sha256()\n"
              "for r in (render_html(d), render_latex(d), render_markdown(d)):\n"
              "    h.update(r.encoded())\n"
              "    for name, data in r.files.items(): h.update(name.encode()); h.update(data)\n"
              "print(h.hexdigest())\n")
    environment = {**os.environ, "PYTHONHASHSEED": seed}
    return subprocess.run([sys.executable, "-c", script], env=environment, check=True,
                          capture_output=True, text=True).stdout.strip()


def test_renderings_do_not_depend_on_the_hash_seed(html, latex, markdown):
    here = hashlib.sha256()
    for rendering in (html, latex, markdown):
        here.update(rendering.encoded())
        for name, data in rendering.files.items():
            here.update(name.encode())
            here.update(data)
    assert digest_in_subprocess("1") == digest_in_subprocess("2") == here.hexdigest()


def test_latex_is_ascii_and_fits_wide_matrices(latex):
    assert latex.text.isascii()
    assert r"\setcounter{MaxMatrixCols}{20}" in latex.text
    assert latex.text.count(r"\smallpertfit{") == 3
    assert r"\includegraphics" in latex.text and "step.pdf" in latex.text
    assert sorted(latex.files) == ["poles.pdf", "step.pdf"]
    assert all(data.startswith(b"%PDF-") for data in latex.files.values())


def test_latex_compiles_to_the_expected_pages(latex, tmp_path):
    pdf, log = compile_latex(latex, tmp_path / "one")
    pages = int(re.search(r"Output written on handout\.pdf \((\d+) pages?", log).group(1))
    assert pdf_page_count(pdf) == pages and 3 <= pages <= 6
    assert "Overfull \\hbox" not in log  # the 14-column matrix was scaled to fit
    assert "mktexpk" not in log and ".pk>" not in log  # Type 1 fonts only, no bitmaps
    again, _ = compile_latex(latex, tmp_path / "two")
    assert again == pdf  # no creation date or document id in the PDF


def test_landscape_latex_compiles(demo, tmp_path):
    rendering = render_latex(demo, landscape=True, font_size=10)
    assert "landscape" in rendering.text
    pdf, log = compile_latex(rendering, tmp_path)
    assert pdf_page_count(pdf) >= 2 and "Overfull \\hbox" not in log


def test_markdown_math_delimiters_balance(demo, markdown):
    lines = markdown.text.split("\n")
    display = [i for i, line in enumerate(lines) if line == "$$"]
    equations = [b for b in walk_blocks(demo) if isinstance(b, Equation)]
    assert len(display) == 2 * len(equations)
    inside = set()
    for start, end in zip(display[::2], display[1::2]):
        inside.update(range(start, end + 1))
        assert all(lines[i].strip() for i in range(start, end + 1))  # no blank line inside
    spans = []
    outside_code = set(lines_outside_code(markdown.text))
    for index, line in enumerate(lines):
        if index in inside or line not in outside_code:
            continue
        dollars = [m.start() for m in re.finditer(r"(?<!\\)\$", line)]
        assert len(dollars) % 2 == 0, line
        spans += [line[a + 1:b] for a, b in zip(dollars[::2], dollars[1::2])]
    assert len(spans) == len([p for p in inline_parts(demo) if isinstance(p, Math)])
    assert all(span and span == span.strip() for span in spans)
    assert r"\$ are" in markdown.text  # the literal dollar of the text is escaped


def lines_outside_code(text: str) -> list[str]:
    """The lines not in a fenced code block (CommonMark: the closing fence is a run of
    backticks at least as long as the opening one, alone on its line)."""
    outside, fence = [], None
    for line in text.split("\n"):
        opening = re.match(r"(`{3,})[A-Za-z0-9_+-]*$", line)
        if fence is None and opening:
            fence = opening.group(1)
        elif fence is not None:
            if re.fullmatch(rf"`{{{len(fence)},}}", line):
                fence = None
        else:
            outside.append(line)
    return outside


def table_rows(text: str) -> list[list[str]]:
    return [re.split(r"(?<!\\)\|", line)[1:-1] for line in lines_outside_code(text)
            if line.startswith("|")]


def test_markdown_tables_keep_their_columns(markdown):
    rows = table_rows(markdown.text)
    assert len(rows) == 2 + 5
    assert all(len(row) == 4 for row in rows)
    assert any(r"\vert \operatorname{Im}(s)\vert" in cell for row in rows for cell in row)


def test_markdown_figures_are_files_beside_it(markdown):
    links = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", markdown.text)
    assert links == ["step.svg", "poles.svg"] and sorted(markdown.files) == sorted(links)
    for data in markdown.files.values():
        assert ElementTree.fromstring(data).tag == f"{SVG}svg"
    png = render_markdown(demonstration_document(), figure_format="png")
    assert sorted(png.files) == ["poles.png", "step.png"]
    assert all(data.startswith(b"\x89PNG") for data in png.files.values())


# --- Every allowed math command and every generated fragment -------------------------


def command_samples() -> list[str]:
    samples = []
    delimiters = {"left": r"\left( x \right)", "right": r"\left. x \right|",
                  "middle": r"\left( x \middle| y \right)", "limits": r"\sum\limits_{i} x_i"}
    for name, arguments in MATH_COMMANDS.items():
        if name in ("begin", "end"):
            continue
        if name in delimiters:
            samples.append(delimiters[name])
        elif name.startswith(("big", "Big")):
            samples.append(rf"\{name}( x \{name})")
        else:
            samples.append(rf"x \{name}" + "{y}" * arguments)
    samples += [rf"\begin{{{e}}} a & b \\ c & d \end{{{e}}}" for e in MATH_ENVIRONMENTS]
    samples.append(r"a \, b \; c \: d \! e \{ f \} \| g \& h \_ i \% j \ k")
    return samples


# Text characters beyond ASCII that handouts use, accented letters by decomposition, and
# one (a snowman) that LaTeX is given as its code point.
CHARACTERS = ("θ° × ÷ ± µ · − ′ – — ‘ ’ “ ” … ≈ ≤ ≥ ≠ → ∞ ∠ ² ³ ¹ ⁻ § ¶ © £ ß æ Æ ø Ø œ Œ "
              "ł Ł ı ¡ ¿ é ő č ā ñ Å ç αβγ ΔΩ φϕ ☃ ~ ^ \" \u00a0 -- ``")


def every_fragment() -> list[Equation]:
    directory = files("smallpert.generated").joinpath("latex")
    return [equation for entry in sorted(directory.iterdir(), key=lambda p: p.name)
            # the equation fragments (derivation.tex is a document, assumptions.tex prose)
            if entry.name.endswith(".tex")
            and entry.name not in ("derivation.tex", "assumptions.tex")
            for equation in equations_from_fragment(entry.read_text())]


def test_every_allowed_command_and_fragment_renders_in_every_format(tmp_path):
    samples = command_samples()
    fragments = every_fragment()
    assert len(fragments) >= 10
    document = Document("Every command", [
        Section("Commands", [Paragraph([Math(s), Text(" ")]) for s in samples]),
        Section("Fragments", fragments),
        Section("Characters", [Paragraph(Text(CHARACTERS))]),
    ])
    page = ElementTree.fromstring(render_html(document).text)
    assert len(list(page.iter(f"{MATHML}math"))) == len(samples) + len(fragments)
    for element in page.iter():
        if element.tag in (f"{MATHML}mi", f"{MATHML}mo"):
            assert not (element.text or "").startswith("\\"), element.text
    markdown = render_markdown(document).text
    assert markdown.count("$$\n") == 2 * len(fragments)
    latex = render_latex(document, landscape=True)
    assert latex.text.isascii() and r"\fbox{\ttfamily U+2603}" in latex.text
    pdf, log = compile_latex(latex, tmp_path)
    assert pdf_page_count(pdf) >= 3
    assert "mktexpk" not in log and ".pk>" not in log


@pytest.mark.parametrize("latex", [
    r"\input{/etc/passwd}", r"\write18{ls}", r"\immediate", r"\csname input\endcsname",
    r"\def\x{1}", "^^5cinput{x}", "a $ b", "50 % c", "#1", "x}", "{x", "θ", "a\x1bb",
    r"\begin{verbatim}", r"\begin{matrix} a \end{pmatrix}", r"\href{http://x}{y}", "\\",
])
def test_math_outside_the_allow_list_is_refused(latex):
    with pytest.raises(DocumentError, match="math"):
        Math(latex)


def test_mathml_kept_per_source_is_the_conversion_and_errors_are_not_kept():
    # to_mathml keeps each source's conversion; the other route is the conversion itself
    # (the function under the cache), for each display and alignment.
    for latex, options in ((r"\dot{q} + \omega_n^{2}", {}), (r"\dot{q}", {"display": True}),
                           (r"a &= b \\ c &= d", {"aligned": True})):
        first = to_mathml(latex, **options)
        assert first == _to_mathml.__wrapped__(latex, options.get("display", False),
                                                options.get("aligned", False))
        assert to_mathml(latex, **options) is first
    assert to_mathml(r"\dot{q}") != to_mathml(r"\dot{q}", display=True)
    for _ in range(2):
        with pytest.raises(DocumentError, match="no MathML conversion"):
            to_mathml(r"\notacommand x")


def test_markup_dollars_and_unclosed_math():
    from smallpert.analysis.documents.model import parse_markup

    assert parse_markup(r"\$5 and $x$") == (Text("$5 and "), Math("x"))
    with pytest.raises(DocumentError, match="unclosed"):
        Paragraph("costs $5")


def test_fragment_with_unexpected_text_is_refused():
    with pytest.raises(DocumentError, match="outside an equation"):
        equations_from_fragment("\\section{x}\n\\begin{equation}a\\end{equation}")
    (equation,) = equations_from_fragment("% banner\n\\begin{align}\n  a &= b \\\\ % row\n"
                                          "  c &= d\n\\end{align}\n")
    assert equation.aligned and equation.latex == "a &= b \\\\\nc &= d"


# --- Hostile text ---------------------------------------------------------------------


# matplotlib warns that its font has no glyph for the control characters of a title.
ignore_missing_glyphs = pytest.mark.filterwarnings("ignore:Glyph .* missing from font")


@pytest.fixture(scope="module")
def hostile():
    return hostile_document()


@ignore_missing_glyphs
def test_hostile_text_is_escaped_in_html(hostile):
    rendering = render_html(hostile)
    assert not re.search(r"[\x00-\x08\x0b-\x1f\x7f\u202e]", rendering.text)
    page = ElementTree.fromstring(rendering.text)
    tags = {element.tag for element in page.iter()}
    assert not tags & {"script", "img", "a"}
    assert len(list(page.iter(f"{SVG}svg"))) == 1
    assert not [e for e in page.iter() if any(k.startswith("on") for k in e.attrib)]
    assert len(list(page.iter(f"{MATHML}math"))) == 0  # no "$" of the text became math
    text = "".join(page.find("body").itertext())
    assert "<script>alert(1)</script>" in text and "\u241b[31mred" in text
    assert "NUL\u2400" in text and "\ufffdright-to-left" in text


@ignore_missing_glyphs
def test_hostile_text_is_escaped_in_markdown(hostile):
    rendering = render_markdown(hostile)
    text = rendering.text
    assert not re.search(r"[\x00-\x08\x0b-\x1f\x7f]", text)
    outside_code = lines_outside_code(text)
    for line in outside_code:
        line = line.removeprefix("> ")  # a note is a block quote
        assert not re.search(r"(?<!\\)[$<>]", line), line
        assert not line.startswith(("- item", "# heading", "\\#")), line
    headings = [line for line in outside_code if re.match(r"#+ ", line)]
    assert len(headings) == 3  # the title and two sections: no heading from a newline
    assert all(len(row) == 3 for row in table_rows(text))
    # The code block's fence is longer than the ``` inside it.
    assert "````\n" in text


@ignore_missing_glyphs
def test_hostile_text_cannot_run_or_read_anything_in_latex(hostile, tmp_path):
    rendering = render_latex(hostile)
    assert rendering.text.isascii()
    assert not re.search(r"[\x00-\x08\x0b-\x1f\x7f]", rendering.text)
    assert r"\textbackslash{}input\{canary\}" in rendering.text
    assert r"\textbackslash{}immediate\textbackslash{}write18\{touch~pwned\}" in rendering.text
    canary = tmp_path / "canary.tex"
    canary.parent.mkdir(parents=True, exist_ok=True)
    canary.write_text("\\typeout{CANARY-WAS-READ}\n")
    # Compiled with shell escape on: a \write18 that got through would run.
    pdf, log = compile_latex(rendering, tmp_path, "-shell-escape")
    assert pdf_page_count(pdf) >= 1
    assert "CANARY-WAS-READ" not in log and "(./canary.tex" not in log
    assert "(/etc/passwd" not in log
    assert not (tmp_path / "pwned").exists()


def test_svg_text_figures_are_sanitized():
    hostile_svg = (
        '<?xml version="1.0"?>\n<!DOCTYPE svg [<!ENTITY x "boom">]>\n'
        '<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" '
        'width="10" height="10" onload="alert(1)"><script>alert(2)</script>'
        '<style>@import url(https://evil.example/a.css); rect { fill: red }</style>'
        '<a xlink:href="https://evil.example/"><rect id="r" width="5" height="5" '
        'style="fill: url(https://evil.example/p)"/></a>'
        '<image href="http://evil.example/i.png"/><use href="#r"/>'
        '<foreignObject><div xmlns="http://www.w3.org/1999/xhtml">x</div></foreignObject>'
        '</svg>')
    document = Document("SVG", [Section("S", [Figure(hostile_svg, "given as SVG")])])
    text = render_html(document).text
    svg = re.search(r"<svg\b.*?</svg>", text, re.DOTALL).group(0)
    assert "evil" not in svg and "alert" not in svg and "foreignObject" not in svg
    assert 'href="#f1-r"' in svg and 'id="f1-r"' in svg
    assert "SVG only" in render_latex(document).text
    assert list(render_markdown(document).files) == ["figure-1.svg"]


def test_model_refuses_malformed_blocks():
    with pytest.raises(DocumentError, match="row 1 has 1 cells, expected 2"):
        Table(["a", "b"], [["only one"]])
    with pytest.raises(DocumentError, match="align"):
        Table(["a", "b"], [], align="lx")
    with pytest.raises(DocumentError, match="used twice"):
        Document("T", [Section("S", [Figure(step_figure(), name="x"),
                                     Figure(pole_figure(), name="x")])])
    with pytest.raises(DocumentError, match="more than 3 levels"):
        Document("T", [Section("1", [], [Section("2", [], [Section("3", [], [Section("4")])])])])
    with pytest.raises(DocumentError, match="file stem"):
        Figure(step_figure(), name="../escape")
    with pytest.raises(DocumentError, match="language"):
        Code("x", language="sh; rm")
