"""The engine's vector row sums (``engine._row_sums_ir``, straight-line LLVM vector code for each state size
in ``ROW_SUM_SIZES``) against numpy's matrix product, through the two propagators that use them.

Each size has its own code, so each is checked: ``_prop`` (dc-motor, all rows but the channel's) and
``_prop3`` (servo, three inputs) on random tables padded as a mixed batch pads them (a row of the table
is longer than the state), beside one size below and one above the list (numba's loop). The reference
is ``phi @ y + g·f`` in numpy; the sums differ only in their order, so they agree to round-off of the
sum of |terms|. A strided state or float32 tables (the vector code reads float64 at unit stride) take
the loop. Run under numba's JIT in a subprocess: the compiled module exports whole moves, not these
functions.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

_CHECK = r"""
import json
import numpy as np
from sloshshaper.simulate import backend, engine
assert backend.ENGINE == "jit"
rng = np.random.default_rng(18)
worst = {}
sizes = (min(engine.ROW_SUM_SIZES) - 2, *engine.ROW_SUM_SIZES, max(engine.ROW_SUM_SIZES) + 2)
for d in sizes:
    dmax = d + 2  # padded, as _stack_tables pads a mixed batch's tables to the largest system
    phi = np.zeros((3, 4, dmax, dmax))
    phi[:, :, :d, :d] = rng.standard_normal((3, 4, d, d))
    g = np.zeros((3, 4, 3 * dmax))
    g[:, :, :3 * d] = rng.standard_normal((3, 4, 3 * d))
    y = rng.standard_normal(d)
    out = np.full(d, np.nan)
    regime, lev, f, u, a = 2, 3, 0.7, -1.3, 0.4
    p, gg = phi[regime, lev, :d, :d], g[regime, lev]
    engine._prop(phi, g, regime, lev, y, f, out, d)
    ref = p[:d - 2] @ y + gg[:d - 2] * f
    scale = np.abs(p[:d - 2]) @ np.abs(y) + np.abs(gg[:d - 2] * f)
    err2 = float(np.max(np.abs(out[:d - 2] - ref) / scale))
    chan = y[d - 2] + p[d - 2, d - 1] * y[d - 1]  # c + h ċ (one FMA or a product and a sum: round-off)
    ok2 = abs(out[d - 2] - chan) <= 1e-15 * (abs(y[d - 2]) + abs(p[d - 2, d - 1] * y[d - 1]))
    ok2 = ok2 and out[d - 1] == y[d - 1]
    out[:] = np.nan
    engine._prop3(phi, g, regime, lev, y, f, u, a, out, d)
    m = d - 3
    ref = p[:m] @ y + gg[:m] * f + gg[d:d + m] * u + gg[2 * d:2 * d + m] * a
    scale = np.abs(p[:m]) @ np.abs(y) + np.abs(gg[:m] * f) + np.abs(gg[d:d + m] * u)
    scale += np.abs(gg[2 * d:2 * d + m] * a)
    err3 = float(np.max(np.abs(out[:m] - ref) / scale))
    worst[d] = [err2, err3, bool(ok2), bool(np.isfinite(out).all())]
# a strided state (not the engine's own use): the vector code steps by one element, so the loop runs
d = 16
phi = rng.standard_normal((1, 1, d, d))
g = rng.standard_normal((1, 1, d))
ys = rng.standard_normal(2 * d)[::2]
out = np.full(d, np.nan)
engine._prop(phi, g, 0, 0, ys, 0.7, out, d)
ref = phi[0, 0, :d - 2] @ ys + g[0, 0, :d - 2] * 0.7
worst["strided"] = [float(np.max(np.abs(out[:d - 2] - ref) / (np.abs(phi[0, 0, :d - 2]) @ np.abs(ys)))), 0.0,
                    True, bool(np.isfinite(out).all())]
# float32 tables (not the engine's own use): the vector code reads float64, so the loop runs; an integer f
phi32 = phi.astype(np.float32)
out[:] = np.nan
engine._prop(phi32, g, 0, 0, ys.copy(), 1, out, d)
ref = phi32[0, 0, :d - 2].astype(np.float64) @ ys + g[0, 0, :d - 2]
err = float(np.max(np.abs(out[:d - 2] - ref) / (np.abs(phi32[0, 0, :d - 2]) @ np.abs(ys))))
worst["float32"] = [err, 0.0, True, bool(np.isfinite(out).all())]
print(json.dumps(worst))
"""


def test_vector_row_sums_equal_the_matrix_product_for_every_size():
    env = {**os.environ, "SLOSHSHAPER_ENGINE": "jit"}
    run = subprocess.run([sys.executable, "-c", _CHECK], capture_output=True, text=True, timeout=900, env=env)
    assert run.returncode == 0, run.stderr[-2000:]
    worst = json.loads(run.stdout.strip().splitlines()[-1])
    assert len(worst) >= 17  # every listed size, the two beside the list, a strided state, float32
    for d, (err2, err3, channel_exact, finite) in worst.items():
        # round-off of a sum of at most 34 terms in double precision: a few ulps of the sum of |terms|
        assert err2 < 1e-14 and err3 < 1e-14, (d, err2, err3)
        assert channel_exact and finite, d
