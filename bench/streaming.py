"""Benchmark: samples per second of the streaming shaper, Python and compiled C, vs offline convolution.

Shaper: ZVD for the thesis lab tank's first mode (2.578 Hz, ζ = 0.02) at a 1 kHz
controller rate (3 impulses, 389-sample ring buffer). Timed in one run:

- baseline: offline ``np.convolve`` of the whole signal with the impulse kernel on the
  grid (the batch answer, not usable in a control loop);
- ``StreamingShaper.push`` one sample at a time from Python (the reference loop);
- ``StreamingShaper.push_many`` (the block vectorized with numpy over the same ring buffer);
- the exported C99 code (``sloshshaper export --format c``), compiled with ``cc -O2``
  into a shared library and called through ctypes on the whole block (``PREFIX_process``),
  in double and in int32-q30 fixed point.

    .venv/bin/python bench/streaming.py [--samples N]

Prints samples/s and the ratio to the np.convolve baseline; never asserts.
"""

from __future__ import annotations

import argparse
import ctypes
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

from sloshshaper.io.export import export_c
from sloshshaper.shapers import make_shaper
from sloshshaper.shapers.streaming import StreamingShaper, round_to_grid

FS = 1000.0


def best_of(fn, repeats=3):
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def build_c(shaper, numeric: str, tmp: Path):
    cc = shutil.which("cc")
    if cc is None:
        return None
    h, c = export_c(shaper, FS, prefix="sh", numeric=numeric, header_name="sh.h", source_name="sh.c")
    (tmp / "sh.h").write_text(h)
    (tmp / "sh.c").write_text(c)
    lib = tmp / f"libsh_{numeric}.so"
    subprocess.run([cc, "-std=c99", "-O2", "-shared", "-fPIC", "-o", str(lib), str(tmp / "sh.c")], check=True)
    return ctypes.CDLL(str(lib))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=2_000_000)
    n = ap.parse_args().samples
    shaper = make_shaper("zvd", 2.578, 0.02)
    r = round_to_grid(shaper, FS)
    x = np.random.default_rng(0).normal(size=n)
    kernel = np.zeros(r.buffer_len)
    np.add.at(kernel, r.delays_samples, r.amplitudes)

    rows = []
    t_conv = best_of(lambda: np.convolve(x, kernel)[:n])
    rows.append(("offline np.convolve (baseline)", n / t_conv))

    s = StreamingShaper(shaper, FS)
    n_py = min(n, 200_000)
    xs = x[:n_py].tolist()

    def py_loop():
        push = s.push
        for v in xs:
            push(v)

    t_py = best_of(py_loop)
    rows.append(("StreamingShaper.push (Python, per sample)", n_py / t_py))

    out = np.empty_like(x)
    s.push_many(x[:10], out=out[:10])  # compile / load the cache
    t_nb = best_of(lambda: s.push_many(x, out=out))
    rows.append(("StreamingShaper.push_many (numpy block)", n / t_nb))

    with tempfile.TemporaryDirectory() as d:
        for numeric in ("double", "int32-q30"):
            lib = build_c(shaper, numeric, Path(d))
            if lib is None:
                print("no C compiler: C rows skipped")
                break
            state = ctypes.create_string_buffer(8 * (r.buffer_len + 2))
            if numeric == "double":
                xin = x
                ptr_t = ctypes.POINTER(ctypes.c_double)
                lib.sh_init(state, ctypes.c_double(0.0))
                yout = np.empty_like(xin)
            else:
                xin = np.round(x * 1e6).astype(np.int32)  # e.g. micrometres
                ptr_t = ctypes.POINTER(ctypes.c_int32)
                lib.sh_init(state, ctypes.c_int32(0))
                yout = np.empty_like(xin)
            lib.sh_process.argtypes = [ctypes.c_void_p, ptr_t, ptr_t, ctypes.c_size_t]
            pin, pout = xin.ctypes.data_as(ptr_t), yout.ctypes.data_as(ptr_t)
            t_c = best_of(lambda lib=lib, st=state, pin=pin, pout=pout: lib.sh_process(st, pin, pout, n))
            rows.append((f"exported C99 {numeric} (cc -O2, sh_process)", n / t_c))
            if numeric == "double":
                lib.sh_init(state, ctypes.c_double(0.0))
                lib.sh_process(state, pin, pout, n)
                s.reset(0.0)
                check = s.push_many(x)
                same = np.array_equal(check, yout)
                rows.append((f"  (C double output bit-identical to StreamingShaper: {same})", float("nan")))

    print(f"ZVD {shaper.amplitudes.size} impulses at {FS:g} Hz, ring buffer {r.buffer_len} samples, "
          f"{n} samples (Python per-sample loop: {n_py})")
    print(f"{'path':52s} {'samples/s':>14s} {'vs np.convolve':>15s}")
    for name, rate in rows:
        if np.isnan(rate):
            print(name)
            continue
        print(f"{name:52s} {rate:14.4g} {rate / rows[0][1]:14.3g}x")
    per_py = 1e6 / rows[1][1]
    print(f"one Python push: {per_py:.2f} µs per sample (a 1 kHz loop has 1000 µs)")


if __name__ == "__main__":
    main()
