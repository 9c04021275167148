"""LaTeX math of the handouts: the allowed commands, fragments, and each format's form.

- :func:`check_math`: normalise math source and refuse anything outside the allow-list
  (:data:`MATH_COMMANDS`, :data:`MATH_ENVIRONMENTS`), so that math put in a document
  can neither read files nor run commands when the LaTeX handout is compiled, and so that
  every equation converts to MathML as well;
- :func:`equations_from_fragment`: the display equations of one of the LaTeX fragments
  that ``smallpert derive`` writes into ``generated/latex/``;
- :func:`to_mathml`: MathML for the HTML handout (latex2mathml, re-serialized as
  well-formed XML);
- :func:`markdown_math`: the form GitHub's and Jupyter's MathJax read inside ``$…$``.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from functools import lru_cache
from typing import Any

from smallpert.analysis.documents.markup import MATHML_NS, serialize
from smallpert.analysis.documents.model import DocumentError, Equation

__all__ = [
    "ACCENTS",
    "MATH_COMMANDS",
    "MATH_ENVIRONMENTS",
    "check_math",
    "equations_from_fragment",
    "markdown_math",
    "strip_comments",
    "to_mathml",
    "tokens",
]

_GREEK = ("alpha beta gamma delta epsilon varepsilon zeta eta theta vartheta iota kappa "
          "lambda mu nu xi pi varpi rho varrho sigma varsigma tau upsilon phi varphi chi psi "
          "omega Gamma Delta Theta Lambda Xi Pi Sigma Upsilon Phi Psi Omega").split()
_SYMBOLS = ("cdot cdots ldots dots vdots ddots times div pm mp le leq ge geq ne neq approx "
            "sim simeq equiv propto ll gg to rightarrow leftarrow Rightarrow Leftarrow "
            "leftrightarrow Leftrightarrow mapsto infty partial nabla sum prod int oint lim "
            "sin cos tan cot sec csc arcsin arccos arctan sinh cosh tanh exp log ln det min "
            "max sup inf Re Im angle circ prime ell hbar forall exists in notin subset "
            "subseteq supset cup cap setminus emptyset langle rangle lvert rvert lVert rVert "
            "vert Vert lfloor rfloor lceil rceil mid parallel perp star ast dagger quad qquad "
            "displaystyle textstyle limits bmod colon uparrow downarrow").split()
_ONE_ARGUMENT = ("sqrt text mathrm mathit mathbf mathcal mathbb mathsf mathtt boldsymbol "
                 "operatorname dot ddot hat bar tilde vec check breve acute grave overline "
                 "underline widehat widetilde overbrace underbrace pmod").split()
_TWO_ARGUMENTS = "frac dfrac tfrac binom overset underset".split()
_DELIMITER_SIZES = "left right middle big Big bigg Bigg bigl bigr Bigl Bigr biggl biggr".split()

# Control word -> number of braced arguments it takes (used by the tests to build a sample
# of every command). Nothing here reads or writes files, defines macros or changes
# category codes: that is what keeps ``\input``, ``\write18``, ``\def`` and ``\csname``
# out of the compiled handout.
MATH_COMMANDS: dict[str, int] = {
    **{name: 0 for name in _GREEK + _SYMBOLS + _DELIMITER_SIZES + ["begin", "end"]},
    **{name: 1 for name in _ONE_ARGUMENT},
    **{name: 2 for name in _TWO_ARGUMENTS},
}
# Control symbols: thin/medium/thick/negative space, line break, escaped braces and bars.
MATH_SYMBOLS = frozenset(",;:! \\{}|&_%")
MATH_ENVIRONMENTS = ("matrix", "pmatrix", "bmatrix", "Bmatrix", "vmatrix", "Vmatrix",
                     "smallmatrix", "cases")

_TOKEN = re.compile(r"\\[A-Za-z]+|\\.|\\$|.", re.DOTALL)


def tokens(latex: str) -> Iterator[str]:
    """Yield the TeX tokens of ``latex``: control words, control symbols, characters.

    Parameters
    ----------
    latex : str
        Math source, LaTeX.

    Examples
    --------
    >>> list(tokens(r"\\dot{u}\\,x"))
    ['\\\\dot', '{', 'u', '}', '\\\\,', 'x']
    """
    return (match.group(0) for match in _TOKEN.finditer(latex))


def strip_comments(latex: str) -> str:
    """Remove TeX comments (an unescaped ``%`` to the end of its line).

    Parameters
    ----------
    latex : str
        Math source, LaTeX.

    Examples
    --------
    >>> strip_comments("a &= b \\\\\\\\ % x-force\\n50\\\\% c")
    'a &= b \\\\\\\\ \\n50\\\\% c'
    """
    lines = []
    for line in latex.split("\n"):
        kept = []
        for token in tokens(line):
            if token == "%":
                break
            kept.append(token)
        lines.append("".join(kept))
    return "\n".join(lines)


def _fail(latex: str, reason: str) -> DocumentError:
    shown = latex if len(latex) <= 60 else latex[:57] + "..."
    return DocumentError(f"math {shown!r}: {reason}")


def check_math(latex: str, *, display: bool = False) -> str:
    """Return ``latex`` normalised, or raise :class:`DocumentError` if it is not allowed.

    Whitespace runs become one space (display math keeps single line breaks); the source
    must use only :data:`MATH_COMMANDS`, the control symbols ``\\, \\; \\: \\! \\\\ \\{ \\}
    \\| \\& \\_ \\%``, environments of :data:`MATH_ENVIRONMENTS`, balanced braces, and none
    of ``$ # ^^``, control characters or characters beyond ASCII (which pdflatex's math
    fonts lack).

    Parameters
    ----------
    latex : str
        Math source, LaTeX.
    display : bool, default False
        Display math (its own line) rather than inline.

    Examples
    --------
    >>> check_math("  \\\\dot{\\\\theta} =  q ")
    '\\\\dot{\\\\theta} = q'
    >>> check_math(r"\\input{/etc/passwd}")
    Traceback (most recent call last):
    ...
    smallpert.analysis.documents.model.DocumentError: math '\\\\input{/etc/passwd}': \\input is ...
    """
    if not isinstance(latex, str):
        raise DocumentError(f"math: expected LaTeX source (str), got {type(latex).__name__}")
    if display:
        lines = (" ".join(line.split()) for line in latex.split("\n"))
        latex = "\n".join(line for line in lines if line)
    else:
        latex = " ".join(latex.split())
    if not latex:
        raise _fail(latex, "empty")
    if any(ord(c) < 0x20 and c != "\n" or 0x7F <= ord(c) <= 0x9F for c in latex):
        raise _fail(latex, "control characters are not allowed in math")
    if not latex.isascii():
        raise _fail(latex, "characters beyond ASCII are not allowed in math (write \\theta, "
                           "not the Greek letter)")
    if "^^" in latex:
        raise _fail(latex, "^^ (character code notation) is not allowed")
    depth = 0
    environments: list[str] = []
    stream = list(tokens(latex))
    for index, token in enumerate(stream):
        if token in ("$", "#", "%"):
            raise _fail(latex, f"{token!r} is not allowed in math")
        if token == "{":
            depth += 1
        elif token == "}":
            depth -= 1
            if depth < 0:
                raise _fail(latex, "unbalanced braces: '}' without '{'")
        elif token.startswith("\\"):
            name = token[1:]
            if len(token) == 2 and not name.isalpha():
                if name not in MATH_SYMBOLS:
                    raise _fail(latex, f"{token} is not an allowed control symbol")
            elif name not in MATH_COMMANDS:
                raise _fail(latex, f"{token} is not an allowed math command "
                                   "(see smallpert.analysis.documents.latexmath.MATH_COMMANDS)")
            if name in ("begin", "end"):
                environment = _environment_name(stream, index)
                if environment not in MATH_ENVIRONMENTS:
                    raise _fail(latex, f"\\{name}{{{environment}}}: allowed environments are "
                                       f"{', '.join(MATH_ENVIRONMENTS)}")
                if name == "begin":
                    environments.append(environment)
                elif not environments or environments.pop() != environment:
                    raise _fail(latex, f"\\end{{{environment}}} does not close the open "
                                       "environment")
    if depth:
        raise _fail(latex, "unbalanced braces: '{' not closed")
    if environments:
        raise _fail(latex, f"\\begin{{{environments[-1]}}} is not closed")
    return latex


def _environment_name(stream: list[str], index: int) -> str:
    """Return the name in ``{…}`` after ``\\begin``/``\\end`` at ``stream[index]``."""
    rest = "".join(stream[index + 1:index + 40])
    match = re.match(r"\s*\{([A-Za-z*]*)\}", rest)
    return match.group(1) if match else ""


_FRAGMENT = re.compile(
    r"\\begin\{(?P<env>equation\*?|align\*?)\}(?P<body>.*?)\\end\{(?P=env)\}"
    r"|\\\[(?P<display>.*?)\\\]", re.DOTALL)


def equations_from_fragment(text: str) -> tuple[Equation, ...]:
    """Return the display equations of a generated LaTeX fragment, in order.

    ``equation`` and ``\\[ … \\]`` give one-line equations, ``align`` an aligned one;
    comments (the generator's banner and row labels) are dropped. Anything else outside
    the equations raises :class:`DocumentError`, so a fragment that changes shape is
    noticed rather than half shown.

    Parameters
    ----------
    text : str
        The text of a generated LaTeX fragment (``generated/latex/*.tex``).

    Examples
    --------
    >>> from importlib.resources import files
    >>> text = files("smallpert.generated").joinpath("latex/perturbation.tex").read_text()
    >>> [e.aligned for e in equations_from_fragment(text)]
    [False, True, True, True]
    """
    text = strip_comments(text)
    equations = []
    position = 0
    for match in _FRAGMENT.finditer(text):
        between = text[position:match.start()]
        if between.strip():
            raise DocumentError(f"LaTeX fragment: unexpected text outside an equation: "
                                f"{between.strip()[:60]!r}")
        position = match.end()
        if match.group("display") is not None:
            equations.append(Equation(match.group("display")))
        else:
            equations.append(Equation(match.group("body"),
                                      aligned=match.group("env").startswith("align")))
    if text[position:].strip():
        raise DocumentError(f"LaTeX fragment: unexpected text outside an equation: "
                            f"{text[position:].strip()[:60]!r}")
    if not equations:
        raise DocumentError("LaTeX fragment: no equation, align or \\[ \\] found")
    return tuple(equations)


# latex2mathml writes characters as the text "&#x02212;" and un-escapes the whole
# serialized string at the end, which also un-escapes a "<" of \text{a < b} into markup.
# The tree is taken instead and these references decoded in it, then serialized properly.
_REFERENCE = re.compile(r"&#x([0-9A-Fa-f]{1,6});")


def _decode(value: str) -> str:
    return _REFERENCE.sub(lambda m: chr(int(m.group(1), 16)), value)


#: The characters latex2mathml writes for TeX's accents (\dot ˙, \ddot ¨, \hat and
#: \widehat ^, \tilde and \widetilde ~, \bar ¯, \vec →, \check ˇ, \breve ˘, \acute ´,
#: \grave `, \overline and \underline ―).
ACCENTS = frozenset("\u02d9\u00a8^~\u02dc\u00af\u2192\u02c7\u02d8\u00b4`\u2015")


def _mark_accents(root: Any) -> None:
    r"""Give every accent ``<mover>`` ``accent="true"`` (``<munder>``: ``accentunder``).

    latex2mathml leaves the attribute off all but ``\hat``; without it MathML Core draws
    the mark as a script, one size smaller than its base and set off above it, so that
    the dot of a subscript (the ẇ of X_ẇ) is a pixel or two on screen. As an accent it
    keeps the size of its base and sits on it, as TeX sets it.
    """
    for node in root.iter():
        tag = node.tag.rpartition("}")[2]
        if tag not in ("mover", "munder") or len(node) != 2:
            continue
        mark = node[1]
        if mark.tag.rpartition("}")[2] == "mo" and (mark.text or "").strip() in ACCENTS:
            node.set("accent" if tag == "mover" else "accentunder", "true")
            mark.attrib.pop("accent", None)


def to_mathml(latex: str, *, display: bool = False, aligned: bool = False) -> str:
    """Return ``latex`` (already checked) as a ``<math>`` element, well-formed XML.

    Aligned equations become an ``align*`` table (unnumbered, as in the other formats);
    accents (``\\dot``, ``\\ddot``, ``\\bar`` ...) are ``<mover accent="true">``.
    A command latex2mathml leaves unconverted raises :class:`DocumentError`.

    Parameters
    ----------
    latex : str
        Math source, LaTeX, checked already.
    display : bool, default False
        Display math (its own line) rather than inline.
    aligned : bool, default False
        The source is the rows of an aligned equation (``&`` and line breaks).

    Examples
    --------
    >>> print(to_mathml(r"\\dot{q}").replace("><", ">\\n<"))
    <math xmlns="http://www.w3.org/1998/Math/MathML" display="inline" alttext="\\dot{q}">
    <mrow>
    <mover accent="true">
    <mrow>
    <mi>q</mi>
    </mrow>
    <mo>˙</mo>
    </mover>
    </mrow>
    </math>
    """
    return _to_mathml(latex, display, aligned)


@lru_cache(maxsize=4096)  # bounded: a long process writes many documents
def _to_mathml(latex: str, display: bool, aligned: bool) -> str:
    """:func:`to_mathml`, once per source: a handout and its answers print the same
    symbols hundreds of times (an error is raised again on every call, not kept)."""
    from latex2mathml.converter import convert_to_element

    source = f"\\begin{{align*}}{latex}\\end{{align*}}" if aligned else latex
    try:
        root = convert_to_element(source, display="block" if display else "inline")
    except Exception as error:  # latex2mathml raises its own types and plain ones
        reason = f"cannot be converted to MathML ({type(error).__name__}: {error})"
        raise _fail(latex, reason) from error
    for node in root.iter():
        node.tag = node.tag if node.tag.startswith("{") else f"{{{MATHML_NS}}}{node.tag}"
        if node.text:
            node.text = _decode(node.text)
            if node.text.startswith("\\") and node.tag.endswith(("}mi", "}mo")):
                raise _fail(latex, f"{node.text} has no MathML conversion")
        if node.tail:
            node.tail = _decode(node.tail)
        for key, value in node.attrib.items():
            node.attrib[key] = _decode(value)
    _mark_accents(root)
    root.attrib.pop("xmlns", None)
    root.set("alttext", " ".join(latex.split()))
    return serialize(root, MATHML_NS)


def markdown_math(latex: str, *, aligned: bool = False, display: bool = False) -> str:
    """Return math for GitHub/Jupyter Markdown, without the ``$`` delimiters.

    ``|`` becomes ``\\vert`` (a table cell would split on it), ``\\|`` becomes ``\\Vert``,
    ``<`` and ``>`` become ``\\lt`` and ``\\gt`` (never read as HTML); aligned equations
    use ``aligned``, which both MathJax and KaTeX accept inside ``$$``.

    Parameters
    ----------
    latex : str
        Math source, LaTeX, checked already.
    aligned : bool, default False
        The source is the rows of an aligned equation (``&`` and line breaks).
    display : bool, default False
        Display math (its own line) rather than inline.

    Examples
    --------
    >>> markdown_math(r"|G(j\\omega)| < 1")
    '\\\\vert G(j\\\\omega)\\\\vert \\\\lt 1'
    """
    replacements = {"|": "\\vert ", "\\|": "\\Vert ", "<": "\\lt ", ">": "\\gt "}
    out = "".join(replacements.get(token, token) for token in tokens(latex))
    lines = [" ".join(line.split()) for line in out.split("\n")]
    if aligned:
        return "\n".join(["\\begin{aligned}", *lines, "\\end{aligned}"])
    return "\n".join(lines) if display else " ".join(lines)
