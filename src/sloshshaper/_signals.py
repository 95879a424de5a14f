"""SIGINT and SIGTERM end a command cleanly: one line, exit 130 / 143, nothing left behind.

:func:`handled` (the command line's ``main`` runs every command inside it) turns both
signals into :class:`Interrupted`, a :class:`KeyboardInterrupt`, so every ``finally``
and context manager on the way out runs: the writers of :mod:`sloshshaper._files`
remove their temporaries there. Once the first signal arrived, further ones are
ignored so that clean-up is not itself interrupted. :func:`deferred` holds a signal
back while a writer moves its finished files into place (a few renames), so an
interrupted command leaves either the previous outputs or the new ones, never a mix.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from types import FrameType

__all__ = ["Interrupted", "deferred", "exit_code", "handled", "received"]

_SIGNALS = (signal.SIGINT, signal.SIGTERM)
# the signal that arrived inside the current handled() block, if any: a signal that lands in
# the middle of a C extension's import surfaces as that import's ImportError, not Interrupted
_received: list[int] = []


class Interrupted(KeyboardInterrupt):
    """SIGINT or SIGTERM arrived; ``signum`` says which."""

    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = int(signum)


def exit_code(exc: KeyboardInterrupt) -> int:
    """The shell's exit code for ``exc``: 128 + the signal number (130 SIGINT, 143 SIGTERM)."""
    return 128 + (exc.signum if isinstance(exc, Interrupted) else int(signal.SIGINT))


def _main_thread() -> bool:
    return threading.current_thread() is threading.main_thread()


def received() -> int | None:
    """The signal that arrived in the current :func:`handled` block (None: none did).

    Returns
    -------
    int or None
        SIGINT or SIGTERM, or None.
    """
    return _received[0] if _received else None


def _raise(signum: int, _frame: FrameType | None) -> None:
    _received.append(int(signum))
    for s in _SIGNALS:  # one signal is enough: let the clean-up run to its end
        signal.signal(s, signal.SIG_IGN)
    raise Interrupted(signum)


@contextmanager
def handled() -> Iterator[None]:
    """Within the block SIGINT and SIGTERM raise :class:`Interrupted`; the old handlers return after.

    Outside the main thread (where handlers cannot be set) this does nothing.
    """
    if not _main_thread():
        yield
        return
    old = {s: signal.getsignal(s) for s in _SIGNALS}
    _received.clear()
    for s in _SIGNALS:
        signal.signal(s, _raise)
    try:
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h if h is not None else signal.SIG_DFL)


@contextmanager
def deferred() -> Iterator[None]:
    """Hold SIGINT and SIGTERM back until the block ends, then act on the first one that came.

    For the few renames that move finished outputs into place. Outside the main thread
    this does nothing.
    """
    if not _main_thread():
        yield
        return
    pending: list[int] = []
    old = {s: signal.getsignal(s) for s in _SIGNALS}

    def hold(signum: int, _frame: FrameType | None) -> None:
        pending.append(signum)

    for s, h in old.items():
        if h is not signal.SIG_IGN:
            signal.signal(s, hold)
    try:
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h if h is not None else signal.SIG_DFL)
        if pending:
            signal.raise_signal(pending[0])
