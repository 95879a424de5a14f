"""Identifiers and comments of generated C and Structured Text: valid or refused, never injected.

A shaper's name reaches the generated source twice: as the default symbol prefix
(:func:`default_prefix`, then :func:`check_prefix`) and inside comments
(:func:`comment_text`). Split from :mod:`sloshshaper.io.export_common`.
"""

from __future__ import annotations

import re

from sloshshaper._errors import SloshshaperError

__all__ = ["check_prefix", "comment_text", "default_prefix"]

_IDENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


def default_prefix(name: str) -> str:
    """A C identifier from a shaper name: ``"zvd"`` → ``"zvd_shaper"``.

    Parameters
    ----------
    name : str
        The shaper's name (may be empty).

    Returns
    -------
    str
        Lower case, ending in ``_shaper``; other characters become ``_``, and an empty
        name or one starting with a digit gets a ``slosh`` prefix.
    """
    base = re.sub(r"[^A-Za-z0-9_]", "_", name or "").strip("_").lower()
    if not base or base[0].isdigit():
        base = "slosh" + (f"_{base}" if base else "")
    return f"{base}_shaper"


def check_prefix(prefix: str) -> str:
    """``prefix`` if it is a valid C / ST identifier.

    Parameters
    ----------
    prefix : str

    Returns
    -------
    str

    Raises
    ------
    SloshshaperError
        For anything else (empty, leading digit, other characters).
    """
    if not isinstance(prefix, str) or not _IDENT.match(prefix):
        raise SloshshaperError(
            f"name {prefix!r} is not a valid C/ST identifier (letters, digits, _; not starting with a digit)"
        )
    return prefix


def comment_text(text: str) -> str:
    r"""``text`` made safe inside one line of a C ``/* */`` or a Structured Text ``(* *)`` comment.

    Everything outside printable ASCII (newlines, control characters, non-ASCII letters) is
    written as a ``\uXXXX`` / ``\UXXXXXXXX`` escape; the comment delimiters of both languages
    (``/*``, ``*/``, ``(*``, ``*)``) get a space between their two characters, and ``??`` (the
    start of a C trigraph; ``??/`` splices lines) becomes ``?\?``.

    Parameters
    ----------
    text : str

    Returns
    -------
    str

    Examples
    --------
    >>> comment_text("a*/b(*c\nd")
    'a* /b( *c\\u000ad'
    """
    out = "".join(
        ch if " " <= ch <= "~" else f"\\u{ord(ch):04x}" if ord(ch) < 0x10000 else f"\\U{ord(ch):08x}"
        for ch in text
    )
    for pair in ("*/", "/*", "(*", "*)"):
        out = out.replace(pair, f"{pair[0]} {pair[1]}")
    while "??" in out:  # "???" needs two passes
        out = out.replace("??", "?\\?")
    return out
