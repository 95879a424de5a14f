"""Nesting limits checked on JSON and TOML text before it is parsed.

``json.loads`` and ``tomllib.loads`` recurse once per level of ``[`` / ``{`` and end in a
``RecursionError`` on a file of a few thousand brackets; ``tomllib`` also takes time and
memory quadratic in the parts of one dotted key (``a.a.a...``: 30 000 parts, 27 s and
3.5 GB). The files sloshshaper reads (shaper JSON, rig TOML, the ``# shaper:`` line of a
recorded run) nest two or three levels deep, so a limit of :data:`MAX_NESTING` costs no
real file anything and turns a hostile one into a one-line error.

Strings and comments are blanked out first, so brackets and dots inside a name count for
nothing.
"""

from __future__ import annotations

import re

from sloshshaper._errors import SloshshaperError

__all__ = ["MAX_NESTING", "check_json_nesting", "check_toml_nesting"]

#: Deepest nesting accepted: brackets ``[ {`` open at once, or parts of one dotted TOML key.
MAX_NESTING = 32

_JSON_STRING = re.compile(r'"(?:[^"\\]|\\.)*"', re.S)
_TOML_SKIP = re.compile(
    r'"""(?:[^"\\]|\\.|"(?!""))*"""|\'\'\'.*?\'\'\'|"(?:[^"\\\n]|\\.)*"|\'[^\'\n]*\'|#[^\n]*', re.S
)
_BRACKETS = re.compile(r"[\[\]{}]")
_KEY_BREAK = re.compile(r"[=\[\]{},\n]")


def _bracket_depth(text: str) -> int:
    depth = deepest = 0
    for m in _BRACKETS.finditer(text):
        depth = depth + 1 if m.group() in "[{" else depth - 1
        if depth > deepest:
            deepest = depth
            if deepest > MAX_NESTING:
                break
    return deepest


def _refuse(what: str, how: str) -> None:
    raise SloshshaperError(
        f"{what} nests {how} more than {MAX_NESTING} levels deep (the limit); "
        "sloshshaper's own files nest at most three"
    )


def check_json_nesting(text: str, what: str) -> str:
    """``text`` if its arrays/objects nest at most :data:`MAX_NESTING` deep, else raise.

    Parameters
    ----------
    text : str
        JSON text, not parsed yet.
    what : str
        How the message names the text, e.g. ``"shaper file shaper.json"``.

    Returns
    -------
    str

    Raises
    ------
    SloshshaperError
        One line naming ``what`` and the limit.

    Examples
    --------
    >>> check_json_nesting('{"a": [[1]], "b": "[[[["}', "x")
    '{"a": [[1]], "b": "[[[["}'
    """
    if text.count("[") + text.count("{") > MAX_NESTING:
        depth = _bracket_depth(_JSON_STRING.sub('""', text))
        if depth > MAX_NESTING:
            _refuse(what, "arrays or objects")
    return text


def check_toml_nesting(text: str, what: str) -> str:
    """``text`` if its arrays/inline tables and dotted keys nest at most :data:`MAX_NESTING` deep.

    Parameters
    ----------
    text : str
        TOML text, not parsed yet.
    what : str
        How the message names the text, e.g. ``"rig file rig.toml"``.

    Returns
    -------
    str

    Raises
    ------
    SloshshaperError
        One line naming ``what`` and the limit.
    """
    if text.count("[") + text.count("{") + text.count(".") <= MAX_NESTING:
        return text
    bare = _TOML_SKIP.sub("_", text)
    depth = _bracket_depth(bare)
    if depth > MAX_NESTING:
        _refuse(what, "arrays or inline tables")
    parts = max((seg.count(".") + 1 for seg in _KEY_BREAK.split(bare)), default=1)
    if parts > MAX_NESTING:
        _refuse(what, "a dotted key")
    return text
