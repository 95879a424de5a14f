"""Compile the engine's kernels ahead of time into ``sloshshaper.simulate._engine_aot`` (numba ``pycc``).

``make`` runs ``python -m sloshshaper._aot`` when a source of the engine changes
(:data:`sloshshaper.simulate.backend.SOURCES`); a command then loads the kernels as a plain
extension module and never imports numba (:mod:`sloshshaper.simulate.backend`). The exported
functions are the engine's own numba functions, compiled from the same source for the host CPU
(as numba's JIT does), each with its argument types stated below (C-contiguous arrays: the engine
passes them so). Their Python wrappers release the GIL, so the engine runs the blocks of a batch
on Python threads.

The module is written to a temporary directory, then moved next to the engine, and the sha256
of the sources it was built from is written last: an interrupted build leaves either the old
module with its old digest (which no longer matches, so the JIT runs) or nothing new.

    python -m sloshshaper._aot [-q]
"""

from __future__ import annotations

import os
import sys
import tempfile
import time
from pathlib import Path

__all__ = ["SIGNATURES", "build", "main"]

_F1, _F2, _F3, _F4, _F5 = "f8[::1]", "f8[:, ::1]", "f8[:, :, ::1]", "f8[:, :, :, ::1]", "f8[:, :, :, :, ::1]"
_I1, _I2 = "i8[::1]", "i8[:, ::1]"

def _sig(ret: str, *args: str) -> str:
    return f"{ret}({', '.join(args)})"


#: exported name -> (engine function, signature); the argument order is the engine function's
SIGNATURES = {
    "batch_block": ("_batch_block", _sig(
        "void", "i8", _F2, _F5, _F4, _F2, _F2, _F2, _F2, _F3, _F2, _I1, _F1, "i8", "i8", "i8", _I1, _I2, _F2,
        _F1, "f8", "f8", "i8", _F2, "i8", "i8")),
    "build_tables": ("_build_tables", _sig("void", _F1, _F1, _F1, _F1, _F1, "f8", "i8", _F4, _F3)),
    "gain_table": ("_gain_table", _sig("void", _F1, _F1, _F1, _F1, _F1, "f8", "i8", _F4, _F3, _F4, _F3)),
    "simulate_one": ("_simulate_one", _sig(
        "void", "i8", _F1, "f8", _F4, _F3, _F1, _F1, _F1, _F1, _F2, _F1, "i8", "i8", "i8", _I1, _F1, _F1,
        "i8", "b1", _F1, _F1, _F1, _F1, _F1, _F2, _F1, _F1, _I1, "i8", "i8", _F1)),
    "last_change": ("_last_change", _sig("i8", _F1)),
}


def _calling(dispatcher):
    """A Python function of the dispatcher's arguments that calls it: what is exported.

    pycc compiles an exported function's own source afresh, so exporting ``_simulate_one``'s source
    beside ``_batch_block`` (which calls it) put two copies of the engine's largest function in the
    module, and two of ``build_tables``/``gain_table``'s common callees. A call of the dispatcher is
    compiled by the dispatcher, once per argument types, and linked into every export that calls
    it: the module holds the JIT's own overloads. (Not a faster build: most of its time is numba's
    typing and inlining, and the LLVM passes of the functions kept.)
    """
    import inspect

    names = ", ".join(inspect.signature(dispatcher.py_func).parameters)
    namespace = {"dispatcher": dispatcher}
    exec(f"def call({names}):\n    return dispatcher({names})\n", namespace)  # names from the signature
    return namespace["call"]


def _exported_flags():
    """pycc's compiler flags for the exported functions as the engine's njit options give them: the GIL
    released around each call (numba's ``nogil``) and numpy's error model (a division by zero gives
    inf/nan, as in the JIT, not a Python exception)."""
    import numba.pycc.compiler as pycc_compiler

    base = pycc_compiler.Flags

    def flags():
        f = base()
        f.release_gil = True
        f.error_model = "numpy"
        return f

    pycc_compiler.Flags = flags  # _cull_exports builds its Flags() by this module-level name (numba 0.68)


def build(verbose: bool = True) -> Path:
    """Compile the module and write it and its digest next to the engine.

    Parameters
    ----------
    verbose : bool
        Print what was built and the time it took.

    Returns
    -------
    pathlib.Path
        The compiled module's file.
    """
    import warnings

    from numba.core.errors import NumbaPendingDeprecationWarning
    from numba.pycc import CC

    from sloshshaper.simulate import backend, engine

    stamp = backend.build_stamp()  # before cc.compile() reads the sources: a later edit will not match

    if backend.ENGINE != "jit":
        raise RuntimeError("the build compiles the numba source: run it as `python -m sloshshaper._aot`, "
                           "or with SLOSHSHAPER_ENGINE=jit set before the engine is imported")
    t0 = time.perf_counter()
    _exported_flags()
    dest = backend.DIGEST_FILE.parent
    # named like the module, so a build killed outright (SIGKILL) leaves nothing git or a user would see
    with warnings.catch_warnings(), tempfile.TemporaryDirectory(dir=dest, prefix="_engine_aot.build-") as tmp:
        warnings.simplefilter("ignore", NumbaPendingDeprecationWarning)  # pycc's notice of its future move
        cc = CC("_engine_aot")
        cc.output_dir = tmp
        cc.target_cpu = "host"  # as numba's JIT: the same instructions (and roundings) as the cached kernels
        cc.verbose = False
        for name, (fn, sig) in SIGNATURES.items():
            cc.export(name, sig)(_calling(getattr(engine, fn)))
        cc.compile()
        (built,) = Path(tmp).glob("_engine_aot*")
        target = dest / built.name
        backend.DIGEST_FILE.unlink(missing_ok=True)  # the old digest goes first: never a new module's name
        os.replace(built, target)
        part = backend.DIGEST_FILE.with_suffix(".part")
        part.write_text(stamp)
        os.replace(part, backend.DIGEST_FILE)
    if verbose:
        print(f"compiled the engine ahead of time: {target.name} ({time.perf_counter() - t0:.0f} s)")
    return target


def _terminated(signum, frame):
    """SIGTERM (a CI timeout, ``kill``) as an exit, so the temporary build directory is removed."""
    raise SystemExit(128 + signum)


def main(argv: list[str] | None = None) -> int:
    """``python -m sloshshaper._aot [-q]``: build the module; exit status 0.

    A build ended by SIGTERM or Ctrl-C leaves the old module and digest as they were and removes its
    temporary directory (exit status 143 or a KeyboardInterrupt).

    Parameters
    ----------
    argv : list of str, optional
        ``["-q"]`` to print nothing.

    Returns
    -------
    int
        0.
    """
    import signal

    args = sys.argv[1:] if argv is None else argv
    signal.signal(signal.SIGTERM, _terminated)
    build(verbose="-q" not in args)
    return 0


if __name__ == "__main__":
    os.environ["SLOSHSHAPER_ENGINE"] = "jit"  # before the engine is imported: the build compiles it
    # a cache of its own: numba's on-disk cache keys a callee on its own file, so a kernel cached before
    # an edit of a module it imports (kernel_metrics.py, system.py's constants) would be linked in stale
    with tempfile.TemporaryDirectory() as cache:
        os.environ["NUMBA_CACHE_DIR"] = cache
        code = main()
    raise SystemExit(code)
