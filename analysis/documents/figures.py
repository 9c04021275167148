"""Figures of the handouts: reproducible SVG, PDF and PNG bytes, and SVG safe to inline.

matplotlib's SVG names its clip paths after a hash and its groups ``figure_1``,
``patch_1``, ``axes_1`` in every file, and its PDF and PNG carry a creation date and a
version string. :func:`figure_svg`, :func:`figure_pdf` and :func:`figure_png` fix the hash
salt and drop the dates and versions, so that the same figure gives the same bytes.
:func:`inline_svg` turns SVG text into one ``<svg>`` element to put inside an HTML page:
the XML declaration, DOCTYPE, metadata, scripts and event handlers go, every ``id`` gets
a per-figure prefix (with the ``url(#…)`` and ``href="#…"`` that point at it), links to
anything but the figure itself are dropped, and its style sheet applies to that figure
only.
"""

from __future__ import annotations

import io
import re
from collections.abc import Callable
from typing import TYPE_CHECKING, Any
from xml.etree import ElementTree

from smallpert.analysis.documents.figure_cache import CachedFigure
from smallpert.analysis.documents.markup import SVG_NS, XLINK_NS, serialize
from smallpert.analysis.documents.model import DocumentError

if TYPE_CHECKING:
    from matplotlib.typing import RcKeyType

__all__ = ["RENDERERS", "SVG_RC", "figure_pdf", "figure_png", "figure_svg", "inline_svg"]

# Text stays text in the SVG (smaller, searchable, and the browser draws it); the hash salt
# makes matplotlib's clip-path ids the same on every run.
SVG_RC: dict[RcKeyType, str] = {"svg.hashsalt": "smallpert", "svg.fonttype": "none"}


def _save(figure: Any, fmt: str, metadata: dict[str, Any], **options: Any) -> bytes:
    if isinstance(figure, CachedFigure):  # drawn, and matplotlib imported, only if missing
        return figure.rendered(fmt, {"metadata": metadata, **options},
                               lambda drawn: _save(drawn, fmt, metadata, **options))
    import matplotlib

    stream = io.BytesIO()
    with matplotlib.rc_context(SVG_RC):
        figure.savefig(stream, format=fmt, metadata=metadata, **options)
    return stream.getvalue()


def figure_svg(figure: Any) -> str:
    """Return a matplotlib figure as SVG text, the same text on every call.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        The figure.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> f = Figure(figsize=(2, 1)); _ = f.add_subplot().plot([0, 1])
    >>> figure_svg(f) == figure_svg(f), "<dc:date>" in figure_svg(f)
    (True, False)
    """
    return _save(figure, "svg", {"Date": None, "Creator": None}).decode("utf-8")


def figure_pdf(figure: Any) -> bytes:
    """Return a matplotlib figure as PDF without creation date or producer, for LaTeX.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        The figure.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> f = Figure(figsize=(2, 1)); _ = f.add_subplot().plot([0, 1])
    >>> figure_pdf(f) == figure_pdf(f), b"CreationDate" in figure_pdf(f)
    (True, False)
    """
    metadata = {"CreationDate": None, "ModDate": None, "Creator": None, "Producer": None}
    return _save(figure, "pdf", metadata)


def figure_png(figure: Any, dpi: int = 150) -> bytes:
    """Return a matplotlib figure as PNG without the software version chunk.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        The figure.
    dpi : int, default 150
        Resolution, dots per inch.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> figure_png(Figure(figsize=(1, 1)), dpi=50)[:8]
    b'\\x89PNG\\r\\n\\x1a\\n'
    """
    return _save(figure, "png", {"Software": None}, dpi=dpi)


#: Format -> the renderer of this module that gives it (with its default options).
RENDERERS: dict[str, Callable[[Any], bytes | str]] = {
    "png": figure_png, "svg": figure_svg, "pdf": figure_pdf}

_PROLOGUE = re.compile(r"\A\s*(<\?xml[^>]*\?>)?\s*(<!DOCTYPE[^\[>]*(\[.*?\])?\s*>)?", re.DOTALL)
_XML_INVALID = re.compile(r"[\x00-\x08\x0b\x0c\x0e-\x1f]")
_REMOVED = frozenset({"script", "foreignObject", "metadata", "iframe", "object", "embed",
                      "audio", "video", "handler", "listener", "set", "animate",
                      "animateMotion", "animateTransform", "animateColor", "discard"})
_URL = re.compile(r"""url\(\s*(['"]?)#([^'")\s]+)\1\s*\)""")
_IMAGE_DATA = re.compile(r"data:image/(png|jpeg|gif);base64,[A-Za-z0-9+/=\s]*\Z")
_RULE = re.compile(r"\s*([^{}@]+)\{([^{}]*)\}\s*")


def _namespace(name: str) -> str:
    return name[1:].split("}", 1)[0] if name.startswith("{") else ""


def _local(name: str) -> str:
    return name.split("}", 1)[-1]


def _rewrite_urls(value: str, prefix: str) -> str | None:
    """Prefix the ids of ``url(#id)``; None if the value points anywhere else."""
    rewritten = _URL.sub(lambda m: f"url(#{prefix}-{m.group(2)})", value)
    if "url(" in _URL.sub("", value) or "javascript:" in value.lower():
        return None
    return rewritten


def _scoped_style(css: str, prefix: str) -> str | None:
    """Return a style sheet whose rules apply inside ``#prefix`` only, or None if unsafe."""
    rules = []
    position = 0
    for match in _RULE.finditer(css):
        if match.start() != position:
            return None
        position = match.end()
        declarations = _rewrite_urls(match.group(2), prefix)
        if declarations is None:
            return None
        selectors = ", ".join(f"#{prefix} {s.strip()}" for s in match.group(1).split(","))
        rules.append(f"{selectors}{{{declarations}}}")
    if css[position:].strip():
        return None
    return "".join(rules)


def _clean_element(node: ElementTree.Element, prefix: str) -> None:
    for child in list(node):
        if (not isinstance(child.tag, str) or _namespace(child.tag) not in ("", SVG_NS)
                or _local(child.tag) in _REMOVED):
            node.remove(child)
            continue
        _clean_element(child, prefix)
    if _local(node.tag) == "style":
        scoped = _scoped_style(node.text or "", prefix)
        node.text = scoped if scoped is not None else ""
    for key in list(node.attrib):
        value = node.attrib.pop(key)
        namespace, local = _namespace(key), _local(key)
        if namespace not in ("", XLINK_NS) or local.lower().startswith("on"):
            continue
        if local == "id":
            node.set(key, f"{prefix}-{value}")
        elif local == "href":
            if value.startswith("#"):
                node.set(key, f"#{prefix}-{value[1:]}")
            elif _IMAGE_DATA.match(value):
                node.set(key, value)
        elif local in ("aria-labelledby", "aria-describedby"):
            continue
        else:
            rewritten = _rewrite_urls(value, prefix)
            if rewritten is not None:
                node.set(key, rewritten)


def inline_svg(svg: str, prefix: str, label: str) -> str:
    """Return SVG text as one sanitized ``<svg>`` element whose ids start with ``prefix-``.

    Parameters
    ----------
    svg : str
        A whole SVG file (matplotlib's, or any other).
    prefix : str
        Unique in the page; becomes the element's ``id`` and the prefix of its ids.
    label : str
        Text alternative (``aria-label``).

    Examples
    --------
    >>> text = ('<?xml version="1.0"?><svg xmlns="http://www.w3.org/2000/svg">'
    ...         '<clipPath id="c"><rect/></clipPath><g clip-path="url(#c)" onload="x()"/></svg>')
    >>> print(inline_svg(text, "fig1", "a box").replace("><", ">\\n<"))
    <svg xmlns="http://www.w3.org/2000/svg" id="fig1" role="img" aria-label="a box">
    <clipPath id="fig1-c">
    <rect />
    </clipPath>
    <g clip-path="url(#fig1-c)" />
    </svg>
    """
    if not re.fullmatch(r"[A-Za-z][A-Za-z0-9_-]*", prefix):
        raise DocumentError(f"SVG id prefix {prefix!r}: expected a letter then letters, "
                            "digits, '-' or '_'")
    body = _PROLOGUE.sub("", svg, count=1)
    body = _XML_INVALID.sub(lambda m: chr(0x2400 + ord(m.group(0))), body)
    try:
        root = ElementTree.fromstring(body)
    except ElementTree.ParseError as error:
        raise DocumentError(f"SVG figure {label!r}: not well-formed XML ({error})") from None
    if _local(root.tag) != "svg" or _namespace(root.tag) not in ("", SVG_NS):
        raise DocumentError(f"SVG figure {label!r}: the root element is {root.tag!r}, not svg")
    _clean_element(root, prefix)
    for key in ("id", "role", "aria-label"):
        root.attrib.pop(key, None)
    root.attrib.update({"id": prefix, "role": "img", "aria-label": label})
    root.tail = None
    return serialize(root, SVG_NS)
