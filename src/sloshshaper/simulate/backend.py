"""Which compiled engine runs: the ahead-of-time module built at install, or numba's JIT.

The engine's kernels (:mod:`sloshshaper.simulate.engine`, :mod:`~sloshshaper.simulate.kernel_metrics`)
are numba code. ``make`` compiles them ahead of time (:mod:`sloshshaper._aot`, numba's ``pycc``)
into the extension module ``sloshshaper.simulate._engine_aot`` and writes beside it the sha256 of
the sources it was built from (:data:`SOURCES`). A process that finds that module built from the
sources on disk loads it as a plain extension: numba itself is never imported, which saves its
import and the start of its compiler (~0.45 s of every command's start, measured by
``bench/startup.py``). The numba decorators in the engine's modules then leave the Python
functions as they are (:func:`njit`): they are the source of the compiled module, not what runs.

Otherwise (no module, a source edited since it was built, or ``SLOSHSHAPER_ENGINE=jit``) the
engine runs through numba's JIT as before, cached on disk (``cache=True``): a changed source is
compiled again, never run stale. ``make`` rebuilds the module whenever a source changes.

The threads of a batch: numba's ``prange`` (JIT) or, with the compiled module, a pool of Python
threads each running one block of candidates; the module's functions release the GIL.
:func:`get_threads` / :func:`set_threads` set the count for the calling thread in both cases
(as ``numba.set_num_threads`` does).
"""

from __future__ import annotations

import hashlib
import os
import platform
import threading
from pathlib import Path

__all__ = [
    "DIGEST_FILE", "ENGINE", "SOURCES", "aot_module", "build_stamp", "describe", "get_threads", "is_fresh",
    "machine_key", "max_threads", "njit", "prange", "set_threads", "source_digest",
]

_HERE = Path(__file__).resolve().parent
#: the files whose content the compiled module embeds: the kernels, their metrics, the constants
#: they freeze as literals, and the build script (its signatures and flags)
SOURCES = (
    _HERE / "engine.py",
    _HERE / "kernel_metrics.py",
    _HERE / "system.py",
    _HERE.parent / "_aot.py",
)
#: the digest of SOURCES the module was built from, written after the module (so never ahead of it)
DIGEST_FILE = _HERE / "_engine_aot.sha256"


def source_digest(sources=SOURCES) -> str:
    """sha256 of the engine's sources (their names and bytes, in order), hex.

    Parameters
    ----------
    sources : sequence of pathlib.Path
        The files (default :data:`SOURCES`).

    Returns
    -------
    str
        64 hex digits.
    """
    h = hashlib.sha256()
    for path in sources:
        h.update(Path(path).name.encode())
        h.update(Path(path).read_bytes())
    return h.hexdigest()


def machine_key() -> str:
    """The CPU the module is compiled for: the architecture and a sha256 of the CPU's feature flags.

    The build targets this machine's CPU (as numba's JIT does), so a module built on another one
    (a shared checkout, a copied image) may use instructions this CPU lacks: it is not loaded then.

    Returns
    -------
    str
        ``"<machine> <16 hex digits>"`` (Linux: the ``flags`` line of /proc/cpuinfo; elsewhere
        ``platform.processor()``).
    """
    flags = platform.processor()
    try:
        with open("/proc/cpuinfo", encoding="utf-8", errors="replace") as fh:
            flags = next((line for line in fh if line.startswith("flags")), flags)
    except OSError:
        pass
    return f"{platform.machine()} {hashlib.sha256(flags.encode()).hexdigest()[:16]}"


def build_stamp(sources=SOURCES) -> str:
    """What the build writes to :data:`DIGEST_FILE`: the sources' digest and the machine's key.

    Parameters
    ----------
    sources : sequence of pathlib.Path
        The files (default :data:`SOURCES`).

    Returns
    -------
    str
        Two lines.
    """
    return f"{source_digest(sources)}\n{machine_key()}\n"


def is_fresh(sources=SOURCES, digest_file=DIGEST_FILE) -> bool:
    """Whether ``digest_file`` holds :func:`build_stamp` of ``sources`` as they are now, on this CPU.

    Parameters
    ----------
    sources : sequence of pathlib.Path
        The files the compiled module was built from (default :data:`SOURCES`).
    digest_file : pathlib.Path
        The digest the build wrote after the module (default :data:`DIGEST_FILE`).

    Returns
    -------
    bool
        True when the module was built from exactly these sources, for this CPU (False if the
        file is missing).
    """
    try:
        return Path(digest_file).read_text() == build_stamp(sources)
    except OSError:
        return False


def _load():
    if os.environ.get("SLOSHSHAPER_ENGINE", "").strip().lower() == "jit" or not is_fresh():
        return None  # asked for, or a source changed after the build: compile it (JIT), never run the old one
    if os.environ.get("NUMBA_DISABLE_JIT", "").strip() == "1":
        return None  # numba's debugging switch: the engine runs as Python, as the user asked
    import importlib

    try:  # by its full name: the extension module has no imports of its own (no package cycle)
        return importlib.import_module("sloshshaper.simulate._engine_aot")
    except ImportError:
        return None


_AOT = _load()


def aot_module():
    """The ahead-of-time compiled module, or None when the engine runs through numba's JIT.

    Returns
    -------
    module or None
        ``sloshshaper.simulate._engine_aot`` when it is built from the sources on disk.
    """
    return _AOT


#: "aot" (the module built at install) or "jit" (numba, compiled and cached on first use)
ENGINE = "jit" if _AOT is None else "aot"

if _AOT is None:
    import numba
    from numba import njit, prange
else:
    numba = None

    def njit(*args, **kwargs):
        """numba's decorator when the engine runs ahead-of-time compiled: the function unchanged."""
        if len(args) == 1 and callable(args[0]) and not kwargs:
            return args[0]
        return lambda fn: fn

    prange = range

_LOCAL = threading.local()


def _default_threads() -> int:
    env = os.environ.get("NUMBA_NUM_THREADS", "").strip()  # numba's own setting, honoured by both
    if env.isdigit() and int(env) > 0:
        return int(env)
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def describe() -> str:
    """Which engine runs and on how many threads, in words (the benches print it).

    Returns
    -------
    str
        e.g. ``"ahead-of-time module, 2 Python threads"`` or ``"numba JIT, workqueue, 2 threads"``.
    """
    if numba is None:
        return f"ahead-of-time module, {get_threads()} Python threads"
    try:
        layer = numba.threading_layer()
    except ValueError:  # numba chooses the layer at the first parallel call; asking before it raises
        layer = "threading layer not chosen yet"
    return f"numba JIT, {layer}, {get_threads()} threads"


def max_threads() -> int:
    """The most threads a batch may run on (numba's pool size, or the CPUs this process may use).

    Returns
    -------
    int
        ``NUMBA_NUM_THREADS`` when set, else the CPUs in this process's affinity mask.
    """
    if numba is not None:
        return int(numba.config.NUMBA_NUM_THREADS)
    return _default_threads()


def get_threads() -> int:
    """Threads a batch of the calling thread runs on.

    Returns
    -------
    int
        numba's thread count (JIT) or this thread's setting (default: the CPUs this process may use).
    """
    if numba is not None:
        return int(numba.get_num_threads())
    return int(getattr(_LOCAL, "threads", 0) or _default_threads())


def set_threads(n: int) -> None:
    """Run the calling thread's batches on ``n`` threads (1 up to the default count).

    Parameters
    ----------
    n : int
        The thread count.
    """
    n = int(n)
    if numba is not None:
        numba.set_num_threads(n)
        return
    if not 1 <= n <= _default_threads():
        raise ValueError(f"threads must be in [1, {_default_threads()}], got {n}")
    _LOCAL.threads = n
