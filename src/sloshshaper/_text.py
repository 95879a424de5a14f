"""Reading a whole text file the project parses (rig TOML, sweep spec, path CSV) with one-line errors.

A missing file and an unreadable one (a directory, no permission, not UTF-8) both become a
:class:`~sloshshaper._errors.SloshshaperError` naming what the file is and its path, never a
traceback.
"""

from __future__ import annotations

import os
from pathlib import Path

from sloshshaper._errors import SloshshaperError

__all__ = ["read_text"]


def read_text(path: str | os.PathLike[str], what: str) -> str:
    """The UTF-8 text of ``path``; ``what`` names the file in the error (``"rig file"``).

    Parameters
    ----------
    path : str or os.PathLike
        The file to read.
    what : str
        What the file is, for the message: ``"{what} {path} does not exist"`` or
        ``"cannot read {what} {path}: {reason}"``.

    Returns
    -------
    str
        The whole file.

    Raises
    ------
    SloshshaperError
        If the file does not exist, cannot be read, or is not UTF-8.

    Examples
    --------
    >>> read_text("/no/such/rig.toml", "rig file")
    Traceback (most recent call last):
    ...
    sloshshaper._errors.SloshshaperError: rig file /no/such/rig.toml does not exist
    """
    p = Path(path)
    try:
        return p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise SloshshaperError(f"{what} {p} does not exist") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise SloshshaperError(f"cannot read {what} {p}: {exc}") from None
