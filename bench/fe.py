"""Benchmark: Q4 FE liquid model build + static condensation + eigen-solution.

Fast path (the default, ``condensation="separable"``): the condensation by separation of
variables (liquid/fe_separable.py: closed-form x modes, one tridiagonal sweep per x mode), then
numpy's generalized eigh (Cholesky of M + eigh) on the small condensed surface system. Baselines,
run in the same process: the block Cholesky of the assembled interior block K_ii
(liquid/fe_blocks.py, ``"trailing"`` and ``"solve"``: the default before issue 18's FE change), and the
same assembly made dense with the textbook condensation by a dense inverse of K_ii,
K_c = K_ss − K_si K_ii⁻¹ K_is, and scipy's eigh. Then the 22-fill robustness sweep of every
``design`` (fresh models, as a new process builds them), separable against block.

    .venv/bin/python bench/fe.py                  # 20x20, 100x40, 200x80 (200x80 baseline skipped)
    .venv/bin/python bench/fe.py --full-baseline  # also the 200x80 dense baseline (~2 GB, minutes)

Prints, never asserts (timing belongs here, not in the tests).
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import scipy.linalg as sla

from sloshshaper.liquid.fe import _assemble, _surface_mass, _wall_load, build_fe_model, fe_modes

L, B, H = 0.1, 0.1, 0.04  # thesis lab tank


def dense_baseline(nx: int, ny: int) -> np.ndarray:
    """Condense with a dense inverse of the interior block; return the frequencies, Hz."""
    diag, sub = _assemble(L, H, nx, ny)
    m = nx + 1
    K = np.zeros(((ny + 1) * m, (ny + 1) * m))
    for j in range(ny + 1):  # the layer blocks, dense
        K[j * m:(j + 1) * m, j * m:(j + 1) * m] = diag[j]
        if j:
            K[j * m:(j + 1) * m, (j - 1) * m:j * m] = sub[j]
            K[(j - 1) * m:j * m, j * m:(j + 1) * m] = sub[j].T
    f = _wall_load(nx, ny, H / ny, 1000.0)
    ni = ny * m
    k_ii, k_is, k_ss = K[:ni, :ni], K[:ni, ni:], K[ni:, ni:]
    inv = np.linalg.inv(k_ii)
    k_c = k_ss - k_is.T @ inv @ k_is
    _b_c = f[ni:] - k_is.T @ inv @ f[:ni]
    w2 = sla.eigh(0.5 * (k_c + k_c.T), _surface_mass(nx, L / nx, 9.81, False), eigvals_only=True)
    return np.sqrt(np.abs(w2[1:])) / (2 * np.pi)


def best_of(fn, repeats: int = 3) -> tuple[float, object]:
    """Best wall time of ``repeats`` calls, s, and the last result (bench/containers.py uses it too)."""
    best, out = np.inf, None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--full-baseline", action="store_true", help="also run the 200x80 dense baseline")
    args = ap.parse_args()
    build_fe_model(L, B, H, (4, 4))  # warm imports
    print("FE build + condensation + eigen (lab tank L = B = 0.1 m, h = 0.04 m); best of repeats")
    print(f"{'mesh':>8} {'nodes':>7} {'fast_s':>9} {'dense_inv_s':>12} {'ratio':>8}  check")
    for (nx, ny), reps in (((20, 20), 20), ((100, 40), 3), ((200, 80), 3)):
        t_fast, fe = best_of(lambda nx=nx, ny=ny: build_fe_model(L, B, H, (nx, ny)), reps)
        nodes = (nx + 1) * (ny + 1)
        if (nx, ny) == (200, 80) and not args.full_baseline:
            gb = (ny * (nx + 1)) ** 2 * 8 / 1e9
            print(f"{nx:>4}x{ny:<3} {nodes:>7} {t_fast:>9.4f} {'skipped':>12} {'-':>8}  "
                  f"(dense K_ii would be {gb:.1f} GB; --full-baseline runs it)")
            continue
        t_base, f_base = best_of(lambda nx=nx, ny=ny: dense_baseline(nx, ny), 1 if nx > 50 else reps)
        diff = np.max(np.abs(f_base[:10] - fe.frequencies_hz[:10]))
        print(f"{nx:>4}x{ny:<3} {nodes:>7} {t_fast:>9.4f} {t_base:>12.4f} {t_base / t_fast:>7.1f}x  "
              f"max |Δf| first 10 modes {diff:.1e} Hz")
    for nx, ny in ((20, 20), (100, 40), (200, 80)):
        times = {m: best_of(lambda nx=nx, ny=ny, m=m: build_fe_model(L, B, H, (nx, ny), condensation=m), 3)[0]
                 for m in ("separable", "trailing", "solve")}
        print(f"{nx:>4}x{ny:<3} condensation 'separable' {times['separable']:.4f} s; block Cholesky, "
              f"'trailing' {times['trailing']:.4f} s ({times['trailing'] / times['separable']:.1f}x), "
              f"'solve' ({nx + 1} RHS) {times['solve']:.4f} s ({times['solve'] / times['separable']:.1f}x)")
    sweep = [float(h) for h in np.linspace(0.03, 0.06, 22)]  # design's robustness sweep: 22 fills
    def build_sweep(m: str) -> list:
        return [build_fe_model(L, B, h, (20, 20), condensation=m) for h in sweep]

    t_sep, t_blk = (best_of(lambda m=m: build_sweep(m), 5)[0] for m in ("separable", "trailing"))
    print(f"robustness sweep, 22 fresh fills, 20x20: separable {t_sep:.4f} s, block 'trailing' {t_blk:.4f} s "
          f"({t_blk / t_sep:.1f}x)")
    # fill sweeps: the cached path (what liquid_modes uses) against a fresh solve
    fills = np.linspace(0.01, 0.07, 25)
    t0 = time.perf_counter()
    for h in fills:
        fe_modes(L, B, float(h), (20, 20))
    t_first = time.perf_counter() - t0
    t0 = time.perf_counter()
    for h in fills:
        fe_modes(L, B, float(h), (20, 20))
    t_cached = time.perf_counter() - t0
    print(f"fill sweep, 25 fills, 20x20: first pass {t_first:.4f} s, cached pass {t_cached:.5f} s "
          f"({t_first / t_cached:.0f}x)")


if __name__ == "__main__":
    main()
