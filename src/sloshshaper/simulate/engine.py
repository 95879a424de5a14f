"""Compiled fixed-step engine: exact piecewise-linear propagation with located switching events.

Method
------
Between switching events the coupled equations are linear with a constant force
(:mod:`sloshshaper.simulate.system`), so one step of length ``h`` is *exact*:

.. math:: y(t+h) = e^{Ah} y(t) + \\int_0^h e^{A s} ds\\, b f .

The propagators are built once per rig/fill (and per controller gain) for ``h`` and
for the dyadic sub-steps ``h/2, h/4, ..., h/2^J`` by a Taylor series of the augmented
matrix at ``h/2^J`` followed by repeated squaring. Inside a step the engine checks the
switching conditions at the step end (friction sign, stick/breakaway, saturation); when
one changed it bisects the step on the dyadic sub-steps, switches at the first
sub-step where the condition holds (resolution ``h/2^J``) and continues with the rest
of the step. The linear modal oscillators therefore never limit the step; the step
only sets how finely the metrics are sampled and the command is resolved.

A dense step's row sums are straight-line LLVM vector code for each state size of 8 to 32 (a numba
intrinsic, :func:`_row_sums_ir`): y held in 4-wide registers, where numba's loop over a run-time size
reloaded it for every row (a 16-state step 44 → 25 ns).

Event location costs about one trial per level: a rejected step is halved, and when its first half
is accepted the second half (which ends where the rejected trial ended, so it is rejected too) is
not propagated again (:func:`_advance`).

Near a possible stick or breakaway the conditions are also checked at 2**SUB_NEAR − 1 inner points of
the step, so that a stick the step's end would not show is found. For a sliding cart these checks read
x, ẋ, the channel and the liquid's force at each point from probe rows of the tables (those rows of
exp(A s_j) and its input integral, :func:`_fill_probes`) applied to the step's start state; when all
hold the step is propagated whole. Only a step that may switch is sub-stepped (:func:`_near_step_whole`).

The stick condition is two at once (``|ẋ| < v_stick`` and ``|F| < μ_s·N``), so it can hold between two
check points at which neither shows it: one turned on as the other turned off. A trial step (or a probe
interval) across which they swapped is halved like one whose end is inconsistent; inside one sub-step the
two margins are interpolated linearly, and the cart sticks at its end if a window lies inside
(:func:`_swapped`, :func:`_window_inside`).

Modal coordinates were measured and not adopted (issue 18): propagating the sliding regimes in each
regime's real modal form (2×2 rotation-decay blocks, basis changed only at events, every check a
precomputed row c·V of the modal state) matched this dense path to ≲ 2e-10 relative on the thesis
ZV grid (cond(V) ≈ 70, identical events), but its kernel was 1.35–1.57× slower: the metrics and the
stick-cap bound read the physical modal displacements at every grid point, and the |z|-weighted bounds
that avoid rebuilding them were loose (they fired at ~258 and ~144 of ~393 grid steps per move), so
at D = 16 the read-outs cost what the block step saves.

Event location on the sub-step lattice was measured and not adopted (issue 18): a rejected trial searched
by regula falsi (Illinois) on the switching function that failed, each trial propagated by at most two
tables (m·h/2**J = a·h/2**(J/2) + b·h/2**J, 30 more per regime), and the rest of a step after an event in
one trial. It found the same events (metrics within 1e-12 relative) in ~2.2 trials a search, and 16 %
fewer trials in all, but the kernel took 1.009-1.016x (two propagations a trial, more tables to read).
Locating the events is roughly 19-30 % of the kernel (bench/anatomy.py): no scheme of it could give more.

Fewer instructions in the checks were measured and not adopted (issue 18). bench/lineprofile.py puts
7-9 % of the kernel's samples on the probe rows' dot products, ~5 % on the cap test's modal sums and ~5 %
on the held force's, but the probe rows as straight-line vector code (one row of the row sums) gave
1.012x the kernel time, and those modal sums in two chains 1.019x (thesis ZV grid, one thread,
interleaved best of 7; every row bit-identical): the time the profile puts on those lines is not their
arithmetic.

Stick–slip (thesis §2.2): the cart sticks when ``|ẋ| < v_stick`` and the force the
static friction must hold, ``|C1·V − Σ c_n η_n|`` (evaluated at ẋ = 0), is below μ_s·N;
the velocity is then set to zero and, because the tank's velocity jumps, the modal
velocities jump by ``−Γ_n·ẋ`` (the same impulse the liquid would feel from the
recorded motion). A stuck cart breaks away when that force exceeds μ_s·N. Using one
force for both tests makes stick/breakaway consistent, so the scheme cannot chatter.

Servo axis (KIND_SERVO, :mod:`sloshshaper.rig.axis`): the same scheme over the regimes of
:mod:`sloshshaper.simulate.system` (both loops linear, velocity reference clamped, force clamped
with the integrator frozen, sliding on the force clamp, stuck), with three constant inputs per
step (force, clamped velocity reference, feed-forward ramp rate; ``g`` holds the three columns).
The position loop sees the piecewise-linear command c (ċ, the step's slope, in the state); the
acceleration feed-forward is a_k = (ċ_k − ċ_{k−1})/h held over the step and the velocity
feed-forward its integral, a state w with ẇ = a_k, w(t_k) = ċ_{k−1}: continuous, as a drive's
interpolator ramps it. (Feeding the step's slope forward instead made v_ref jump by Δċ at every
sample, and the velocity loop's K_P·Δċ kick clamped the force for ~0.7 ms after each sample of
belt-servo's 10 ms grid: ~200 switching events per move and a residual that depended on the grid.)
A step command has neither feed-forward. Because the velocity loop is
faster than the grid, the clamps are also checked at 2**SERVO_SUB_NEAR points per step when
a_cmd or v_ref is near its limit. The stick rule is the dc-motor's with the force evaluated at
the state the stick leaves (ẋ = 0). No early exit: a stuck servo's integrator winds up.

Ideal axis (KIND_IDEAL): x ≡ c; the modes decay freely between grid points (the STUCK blocks)
and take the command's kinks exactly at them: η̇_n += Γ_nΔċ for a velocity jump, and for a
position jump Δ (a step command) η_n += Γ_nΔ, η̇_n −= 2ζ_nω_nΓ_nΔ (:func:`_ideal_jump`). With a
piecewise-linear command this equals ``simulate_prescribed`` (first-order hold) to round-off.

Shared first steps: a batch is sorted by table and command steps (or impulse delays and amplitudes
of a shaped profile), and a candidate whose command before the previous candidate's last step K is
that candidate's (the next t2 at the same A1 of a ZV grid) starts at K from the state that run saved
there, with the grid points before K it left in the history buffers (:func:`_batch_block`). Until K
the two runs are the same arithmetic, so every result is the same bit for bit
(tests/test_engine_prefix.py). On the thesis ZV grid this skips ~t2 of each ~4 s run, the run's
cheapest steps (no stick-slip yet): 0.81-0.91x the kernel time, median 0.87x of four runs of
``bench/simulate.py --against``; on its full ZV grids of belt-servo's trapezoid and gantry-ideal's
S-curve moves 0.79-0.90x and 0.71-0.78x.

Early exit (metrics-only runs): once the cart is stuck, the command is constant and
``|C1·V| + Σ_n |c_n| R_n < μ_s·N`` with ``R_n`` the decay envelope of mode n
(``|η_n(t)| ≤ R_n e^{−ζ_nω_n t}``) the cart can never break away again; the rest is the
free decay of the modes, evaluated on the same grid only until the envelopes are
below the maxima already found. The metrics are identical to a full run.
"""

from __future__ import annotations

import contextlib
import math
import os
import threading
from collections import OrderedDict

import numpy as np

from sloshshaper.simulate import backend
from sloshshaper.simulate.backend import njit, prange
from sloshshaper.simulate.kernel_metrics import RULE_FRACTION, settle_residual, settled_flag, wall_peak
from sloshshaper.simulate.kernel_metrics import vertex as _vertex
from sloshshaper.simulate.system import (
    AXIS_IDEAL,
    AXIS_SERVO,
    CONST,
    KIND_CLOSED,
    KIND_DISCRETE,
    KIND_IDEAL,
    KIND_OPEN,
    KIND_SERVO,
    LIN,
    N_SERVO_REGIMES,
    OPEN,
    P_AMAX,
    P_AXIS,
    P_C1,
    P_C2,
    P_DAMP_CART,
    P_FC,
    P_FS,
    P_H,
    P_KFA,
    P_KFV,
    P_KIV,
    P_KP,
    P_KPV,
    P_KV,
    P_MASS,
    P_MLOAD,
    P_VMAX,
    P_VSAT,
    P_VSTICK,
    SERVO_FLIM,
    SERVO_LIN,
    SERVO_SLIDE,
    SERVO_SLIDE_V,
    SERVO_STUCK_LIN,
    SERVO_STUCK_VLIM,
    SERVO_VLIM,
    STUCK,
)

#: sha256 (first 16 hex digits) of kernel_metrics.py, whose compiled code the kernels below embed.
#: numba keys a cached kernel by the content of its own file only, so an edit of kernel_metrics.py
#: alone would leave stale metrics in the cache; tests/test_move_metrics.py checks this is current,
#: so such an edit changes this file too and the cache is rebuilt.
KERNEL_METRICS_SHA256 = "97fc62c36de44e3b"

#: sha256 (first 16 hex digits) of the system.py constants imported above (state layout, kinds,
#: regimes), which numba freezes into the compiled kernels as literals: a change of their values
#: in system.py alone would run stale cached kernels; tests/test_move_metrics.py checks this is
#: current, so such a change edits this file too and the cache is rebuilt.
SYSTEM_CONSTANTS_SHA256 = "c82eeb7e19d87bc6"

__all__ = [
    "KIND_CLOSED",
    "KIND_DISCRETE",
    "KIND_IDEAL",
    "KIND_OPEN",
    "KIND_SERVO",
    "STATUS_NAMES",
    "build_tables",
    "run_batch",
    "run_mixed",
    "run_single",
]

MAX_EVENTS_PER_STEP = 64
EXIT_CHECK_EVERY = 4  # grid steps between "stuck for good?" tests (a later exit is still exact)
SUB_NEAR = 2  # near a possible stick/breakaway, check the state at 2**SUB_NEAR points per step
#: the tables' extra levels past ``levels``: the probe rows at the 2**SUB_NEAR − 1 inner check points of a
#: step near a stick (:func:`_fill_probes`)
N_PROBES = 2**SUB_NEAR - 1
SERVO_SUB_NEAR = 2  # near a servo clamp, check at 2**SERVO_SUB_NEAR points per step
SERVO_MARGIN = 0.02  # "near a clamp": within 2 % of the limit plus what the current rate covers in 2 steps
STATUS_OK, STATUS_EVENTS, STATUS_NONFINITE = 0, 1, 2
STATUS_NAMES = {
    STATUS_OK: "ok",
    STATUS_EVENTS: f"more than {MAX_EVENTS_PER_STEP} switching events in one step",
    STATUS_NONFINITE: "non-finite state",
}

# Threads. With the module compiled ahead of time (the default after `make`, sloshshaper.simulate.backend)
# a batch's blocks run on Python threads (its functions release the GIL; each waits on a future, no
# spinning barrier). Under numba's JIT (SLOSHSHAPER_ENGINE=jit, or a source edited since the build):
# numba's workqueue threading layer unless the user chose one (NUMBA_THREADING_LAYER). Measured on
# this 2-core machine under load (5 other busy processes), the GA ZVD design (87 calls of ~60 moves):
# OpenMP 1.55-2.50 s (each call waits at OpenMP's barrier for a descheduled thread), TBB 1.17 s (and
# it needs a 20 MB wheel plus LD_LIBRARY_PATH), workqueue 0.57-0.99 s, one thread 0.80 s; the ZV grid
# (3 876 moves) the same within the noise (0.59-0.98 s). Set before the first parallel launch.
if backend.numba is not None and "NUMBA_THREADING_LAYER" not in os.environ:
    backend.numba.config.THREADING_LAYER = "workqueue"
#: the workqueue layer aborts the process on concurrent launches from two Python threads (a threaded
#: Dask scheduler): the batched kernel's launches are serialized (it uses every core already)
_LAUNCH = threading.Lock()
#: a batch of fewer time steps (moves × steps per move) runs on one thread: waking the second thread
#: and joining it cost more than it saves (measured: one thread as fast or faster up to 64 moves of
#: 6 s; 32 kept as the bound since a quiet machine gains from the second thread sooner)
SERIAL_STEPS = 32 * 600

# reassociation lets LLVM vectorize the dot products; no assumptions about NaN/inf are made.
# Measured and not adopted (issue 18): "contract" (fused multiply-adds) on _simulate_one, so on every
# helper inlined into it, gave 0.983x and 0.998x the thesis ZV grid's kernel time, with "arcp" and "nsz"
# as well 1.002x (one thread, interleaved best of 7; metrics within 1.1e-13 relative): within the noise
_FAST = {"reassoc", "contract"}

#: The per-step helpers are compiled without numba's reference counting (``_nrt=False``): each array
#: argument of a non-inlined call otherwise costs an atomic incref/decref pair, which was 44 % of the
#: kernel's time (issue 18's profile). Such a function cannot allocate; it works in the arrays it is
#: given (views of per-thread work arrays), so nothing is created inside the time loop.
_HOT = dict(cache=True, error_model="numpy", _nrt=False)
#: The small per-step checks are inlined instead (``_INLINE``: _base_cap, _inconsistent, _prop_stuck,
#: _near_step_whole): a call passes each array as its whole struct (a 1-D array is 7 words, a 4-D one
#: 13), 30-60 words on the stack for a few dozen flops. Measured on the thesis ZV grid (bench/simulate.py
#: --against): the first three 0.85x the kernel time (median of 8), _near_step_whole 0.96x more (median
#: of 5), bit-identical. Not _probe or the loops of _rows_loop: an inlined function loses its fastmath
#: flags, and their dot products are vectorized only with reassociation (_prop is inlined since its row
#: sums are vector code with explicit FMAs).
_INLINE = dict(cache=True, error_model="numpy", inline="always")


# ---------------------------------------------------------------------------- vector row sums
#: state sizes D whose row sums are straight-line vector code (:func:`_row_sums_ir`): 4 + 2n for a
#: dc-motor or ideal axis with n modes, 6 + 2n for a servo; others run numba's loop
ROW_SUM_SIZES = tuple(range(8, 33, 2))


def _row_sums_ir(skip):
    """A numba intrinsic ``(phi, g, regime, lev, y, f, out, d) -> bool``: for D = ``d`` in
    :data:`ROW_SUM_SIZES`, out[i] = g[regime, lev, i]·f + Σ_j phi[regime, lev, i, j]·y[j] for the rows
    i < d − ``skip``, and True; else nothing, and False (the caller loops).

    Each size is straight-line LLVM vector code: y loaded once into 4-wide registers, two FMA chains
    and one reduction a row. numba's loop over a run-time D reloads y for every row and pays a loop
    and a reduction's set-up per row: a chained 16-state step took 44 ns with it and 25 ns like this
    (gcc -O2 of the same instructions: 25 ns). bench/simulate.py --against the loop: the thesis ZV grid's
    kernel 0.85-0.94x (0.84x without friction), belt-servo's 0.75x, gantry-ideal's (no dense step) 1.01x.
    The sum's order differs from the loop's: the metrics by up to 1e-12 relative.
    """
    from llvmlite import ir
    from numba.core import cgutils, types
    from numba.extending import intrinsic

    i64, i32, dbl = ir.IntType(64), ir.IntType(32), ir.DoubleType()
    v4, v2 = ir.VectorType(dbl, 4), ir.VectorType(dbl, 2)
    lo, hi = ir.Constant(ir.VectorType(i32, 2), [0, 1]), ir.Constant(ir.VectorType(i32, 2), [2, 3])

    def emit(builder, fma4, fma2, row_ptr, y0, g0, out0, f, nd):
        nvec, tail = divmod(nd, 4)
        assert nvec >= 1 and tail in (0, 2), nd  # the states are even-sized (ROW_SUM_SIZES)

        def vload(ptr, off, vt):
            q = builder.bitcast(builder.gep(ptr, [ir.Constant(i64, off)]), vt.as_pointer())
            return builder.load(q, align=8)

        ys = [vload(y0, 4 * k, v4) for k in range(nvec)]
        yt = vload(y0, 4 * nvec, v2) if tail else None
        for i in range(nd - skip):
            row = row_ptr(i)
            acc = [None, None]
            for k in range(nvec):
                p, prev = vload(row, 4 * k, v4), acc[k % 2]
                acc[k % 2] = builder.fmul(p, ys[k]) if prev is None else builder.call(fma4, [p, ys[k], prev])
            a = acc[0] if acc[1] is None else builder.fadd(acc[0], acc[1])
            s2 = builder.fadd(builder.shuffle_vector(a, a, lo), builder.shuffle_vector(a, a, hi))
            if tail:
                s2 = builder.call(fma2, [vload(row, 4 * nvec, v2), yt, s2])
            s = builder.fadd(builder.extract_element(s2, ir.Constant(i64, 0)),
                             builder.extract_element(s2, ir.Constant(i64, 1)))
            gi = builder.load(builder.gep(g0, [ir.Constant(i64, i)]))
            builder.store(builder.fadd(builder.fmul(gi, f), s), builder.gep(out0, [ir.Constant(i64, i)]))

    @intrinsic
    def row_sums(typingctx, phi, g, regime, lev, y, f, out, d):
        sig = types.boolean(phi, g, regime, lev, y, f, out, d)
        if not (all(isinstance(t, types.Array) and t.layout == "C" and t.dtype == types.float64
                    for t in (phi, g, y, out)) and isinstance(f, (types.Float, types.Integer))):
            # the vector loads read float64 and step through a row and y by one element: for another
            # dtype or a strided array the caller loops
            return sig, lambda context, builder, signature, args: context.get_constant(types.boolean, False)

        def codegen(context, builder, signature, args):
            a_phi, a_g, a_reg, a_lev, a_y, a_f, a_out, a_d = args
            t_phi, t_g, t_reg, t_lev, t_y, _, t_out, t_d = signature.args
            # regime and lev index as given (no wraparound: the engine's indices are never negative)
            reg = context.cast(builder, a_reg, t_reg, types.intp)
            lev_ = context.cast(builder, a_lev, t_lev, types.intp)
            nd = context.cast(builder, a_d, t_d, types.intp)
            fv = context.cast(builder, a_f, signature.args[5], types.float64)
            arr_phi, arr_g, arr_y, arr_out = (context.make_array(t)(context, builder, v) for v, t in (
                (a_phi, t_phi), (a_g, t_g), (a_y, t_y), (a_out, t_out)))

            def item(arr, ty, idx):
                return cgutils.get_item_pointer2(
                    context, builder, arr.data, cgutils.unpack_tuple(builder, arr.shape, ty.ndim),
                    cgutils.unpack_tuple(builder, arr.strides, ty.ndim), ty.layout,
                    [ir.Constant(i64, k) if isinstance(k, int) else k for k in idx],
                    wraparound=False, boundscheck=False)

            mod = builder.module
            fma4 = cgutils.get_or_insert_function(mod, ir.FunctionType(v4, [v4, v4, v4]), "llvm.fma.v4f64")
            fma2 = cgutils.get_or_insert_function(mod, ir.FunctionType(v2, [v2, v2, v2]), "llvm.fma.v2f64")
            y0, out0 = item(arr_y, t_y, [0]), item(arr_out, t_out, [0])
            g0 = item(arr_g, t_g, [reg, lev_, 0])
            done = cgutils.alloca_once_value(builder, ir.Constant(ir.IntType(1), 0))
            end = builder.append_basic_block("row_sums.end")
            switch = builder.switch(nd, end)
            for size in ROW_SUM_SIZES:
                block = builder.append_basic_block(f"row_sums.d{size}")
                switch.add_case(ir.Constant(i64, size), block)
                builder.position_at_end(block)
                emit(builder, fma4, fma2, lambda i: item(arr_phi, t_phi, [reg, lev_, i, 0]), y0, g0, out0, fv,
                     size)
                builder.store(ir.Constant(ir.IntType(1), 1), done)
                builder.branch(end)
            builder.position_at_end(end)
            return builder.load(done)

        return sig, codegen

    return row_sums


#: the vector row sums run under numba (JIT or the ahead-of-time build); as plain Python (the AOT module
#: loaded, so these functions are never run, or NUMBA_DISABLE_JIT) the loops below run instead
_ROWS = backend.numba is not None and not backend.numba.config.DISABLE_JIT
_row_sums2 = _row_sums_ir(2) if _ROWS else None  # all but the channel rows (_prop)
_row_sums3 = _row_sums_ir(3) if _ROWS else None  # all but the feed-forward and channel rows (_prop3)


# ---------------------------------------------------------------------------- propagators
@njit(cache=True, error_model="numpy")
def _matmul(a, b, out):
    n = a.shape[0]
    for i in range(n):
        for j in range(n):
            s = 0.0
            for k in range(n):
                s += a[i, k] * b[k, j]
            out[i, j] = s


@njit(cache=True, error_model="numpy", inline="always")
def _damping_coef(prm, coef, zeta, omega, i):
    """d_n = c_n·2ζ_n/ω_n, N·s/m: the force of mode n's damping on the cart (zero unless P_DAMP_CART)."""
    return prm[P_DAMP_CART] * coef[i] * 2.0 * zeta[i] / omega[i]


@njit(cache=True, error_model="numpy")
def _regime_matrix(regime, prm, omega, zeta, gamma, coef, kp, out_aug):
    """Fill the augmented (D+1)x(D+1) matrix [[A, b], [0, 0]] of one regime (system.py).

    For the servo axis (prm[P_AXIS]) the (D+2)x(D+2) matrix [[A, b_f, b_u], [0, 0, 0]] with the
    force and velocity-reference input columns (:func:`_servo_matrix`).
    """
    if prm[P_AXIS] == AXIS_SERVO:
        _servo_matrix(regime, prm, omega, zeta, gamma, coef, out_aug)
        return
    n = omega.size
    d = 4 + 2 * n
    ie = 2
    idd = 2 + n
    ic = 2 + 2 * n
    icd = 3 + 2 * n
    out_aug[:, :] = 0.0
    out_aug[ic, icd] = 1.0
    for i in range(n):
        out_aug[ie + i, idd + i] = 1.0
        out_aug[idd + i, ie + i] = -omega[i] ** 2
        out_aug[idd + i, idd + i] = -2.0 * zeta[i] * omega[i]
    if regime == STUCK:
        return
    c1 = prm[P_C1]
    mass = prm[P_MASS]
    if regime == LIN:
        kc = c1 * kp
        kx = c1 * kp
    elif regime == OPEN:
        kc = c1
        kx = 0.0
    else:
        kc = 0.0
        kx = 0.0
    acc = np.zeros(d + 1)
    acc[0] = -kx / mass
    acc[1] = -prm[P_C2] / mass
    for i in range(n):
        acc[ie + i] = -coef[i] / mass
        # the modes' damping force acts on the cart too: d_n = c_n·2ζ_n/ω_n (momentum balance)
        acc[idd + i] = -_damping_coef(prm, coef, zeta, omega, i) / mass
    acc[ic] = kc / mass
    acc[d] = 1.0 / mass  # the constant force column
    out_aug[0, 1] = 1.0
    for j in range(d + 1):
        out_aug[1, j] += acc[j]
    for i in range(n):
        for j in range(d + 1):
            out_aug[idd + i, j] += gamma[i] * acc[j]


@njit(cache=True, error_model="numpy")
def _servo_matrix(regime, prm, omega, zeta, gamma, coef, out_aug):
    """[[A, b_f, b_u, b_a], [0, 0, 0, 0]] of a servo regime; state [x, ẋ, η, η̇, z, w, c, ċ] (system.py).

    The equations of :mod:`sloshshaper.rig.axis`: column D is the constant force f, N (feed-forward,
    clamped drive force, Coulomb friction), column D+1 the clamped velocity reference u, m/s, column
    D+2 the velocity feed-forward's ramp rate a_k, m/s² (ẇ = a_k in every regime: w is the command's).
    """
    n = omega.size
    d = 6 + 2 * n
    ie = 2
    idd = 2 + n
    iz = 2 + 2 * n
    iw = 3 + 2 * n
    ic = 4 + 2 * n
    icd = 5 + 2 * n
    jf = d
    ju = d + 1
    ja = d + 2
    out_aug[:, :] = 0.0
    out_aug[ic, icd] = 1.0
    out_aug[iw, ja] = 1.0
    for i in range(n):
        out_aug[ie + i, idd + i] = 1.0
        out_aug[idd + i, ie + i] = -omega[i] ** 2
        out_aug[idd + i, idd + i] = -2.0 * zeta[i] * omega[i]
    kv, kp, ki, kfv = prm[P_KV], prm[P_KPV], prm[P_KIV], prm[P_KFV]
    if regime == STUCK:
        return
    if regime == SERVO_STUCK_LIN:
        out_aug[iz, 0] = -kv
        out_aug[iz, ic] = kv
        out_aug[iz, iw] = kfv
        return
    if regime == SERVO_STUCK_VLIM:
        out_aug[iz, ju] = 1.0
        return
    mass = prm[P_MASS]
    ml = prm[P_MLOAD] / mass
    acc = np.zeros(d + 3)
    acc[1] = -prm[P_C2] / mass
    for i in range(n):
        acc[ie + i] = -coef[i] / mass
        acc[idd + i] = -_damping_coef(prm, coef, zeta, omega, i) / mass
    acc[jf] = 1.0 / mass
    if regime == SERVO_LIN:
        acc[0] += -ml * kp * kv
        acc[1] += -ml * kp
        acc[iz] += ml * ki
        acc[ic] += ml * kp * kv
        acc[iw] += ml * kp * kfv
        out_aug[iz, 0] = -kv
        out_aug[iz, 1] = -1.0
        out_aug[iz, ic] = kv
        out_aug[iz, iw] = kfv
    elif regime == SERVO_VLIM:
        acc[1] += -ml * kp
        acc[iz] += ml * ki
        acc[ju] += ml * kp
        out_aug[iz, 1] = -1.0
        out_aug[iz, ju] = 1.0
    elif regime == SERVO_SLIDE or regime == SERVO_SLIDE_V:
        # the clamped force; ż = (K_P/K_I)(ẍ − v̇_ref) keeps a_cmd on the clamp,
        # v̇_ref = K_v(ċ − ẋ) + k_fv·a_k
        r = kp / ki
        for j in range(d + 3):
            out_aug[iz, j] = r * acc[j]
        if regime == SERVO_SLIDE:
            out_aug[iz, 1] += r * kv
            out_aug[iz, icd] -= r * kv
            out_aug[iz, ja] -= r * kfv
    # SERVO_FLIM: the force is the constant column only, the integrator is frozen
    out_aug[0, 1] = 1.0
    for j in range(d + 3):
        out_aug[1, j] += acc[j]
    for i in range(n):
        for j in range(d + 3):
            out_aug[idd + i, j] += gamma[i] * acc[j]


@njit(cache=True, error_model="numpy")
def _fill_regime(regime, prm, omega, zeta, gamma, coef, kp, levels, phi, g):
    """phi[regime, j] = exp(A h/2^j), g[regime, j] = ∫ exp(A s) ds b, j = 0..levels.

    With several input columns (servo: three, g is (R, levels+1+N_PROBES, 3D)) g[regime, j, cD:(c+1)D]
    holds column c. With one (dc-motor, ideal) the probe levels follow (:func:`_fill_probes`).
    """
    d = phi.shape[2]
    ncol = g.shape[2] // d
    d1 = d + ncol
    aug = np.zeros((d1, d1))
    _regime_matrix(regime, prm, omega, zeta, gamma, coef, kp, aug)
    dt = prm[P_H] / 2.0**levels
    norm = 0.0
    for j in range(d1):
        s = 0.0
        for i in range(d1):
            s += abs(aug[i, j])
        norm = max(norm, s)
    norm *= dt
    sq = 0
    while norm > 0.125:
        norm *= 0.5
        sq += 1
    scale = dt / 2.0**sq
    e = aug * scale
    # Taylor series of exp(e)
    x = np.eye(d1)
    term = np.eye(d1)
    tmp = np.zeros((d1, d1))
    for k in range(1, 18):
        _matmul(term, e, tmp)
        term[:, :] = tmp / k
        x += term
    for _ in range(sq):
        _matmul(x, x, tmp)
        x[:, :] = tmp
    quarter = np.zeros((d1, d1))
    for lev in range(levels, -1, -1):
        phi[regime, lev, :, :] = x[:d, :d]
        for col in range(ncol):
            for i in range(d):
                g[regime, lev, col * d + i] = x[i, d + col]
        if lev == SUB_NEAR:
            quarter[:, :] = x
        if lev > 0:
            _matmul(x, x, tmp)
            x[:, :] = tmp
    if ncol == 1 and levels >= SUB_NEAR:
        _fill_probes(regime, prm, omega, zeta, coef, levels, quarter, phi, g)


@njit(cache=True, error_model="numpy")
def _fill_probes(regime, prm, omega, zeta, coef, levels, quarter, phi, g):
    """The probe rows of a regime of the dc-motor and ideal axes: level levels + j holds, at
    s_j = j·h/2**SUB_NEAR (j = 1 .. N_PROBES), the rows of exp(A s_j) and ∫ exp(A s) ds b that give x
    (row 0), ẋ (row 1) and the liquid's force on the cart Σ c_n η_n + d_n η̇_n (row 2), and the
    channel row (row D − 2), so that :func:`_near_step_whole` can check the regime at those points
    from the step's start state without propagating the whole state there."""
    d = phi.shape[2]
    n = omega.size
    d1 = d + 1
    power = quarter.copy()
    tmp = np.zeros((d1, d1))
    damp = np.empty(n)
    for i in range(n):
        damp[i] = _damping_coef(prm, coef, zeta, omega, i)  # as _simulate_one's dcoef
    for j in range(1, N_PROBES + 1):
        lev = levels + j
        for k in range(d1):
            s = 0.0
            for i in range(n):
                s += coef[i] * power[2 + i, k] + damp[i] * power[2 + n + i, k]
            for row, val in ((0, power[0, k]), (1, power[1, k]), (2, s), (d - 2, power[d - 2, k])):
                if k < d:
                    phi[regime, lev, row, k] = val
                else:
                    g[regime, lev, row] = val
        _matmul(power, quarter, tmp)
        power[:, :] = tmp


@njit(cache=True, error_model="numpy")
def _build_tables(prm, omega, zeta, gamma, coef, kp, levels, phi, g):
    for r in range(phi.shape[0]):
        if prm[P_AXIS] == AXIS_IDEAL and r != STUCK:
            continue  # the ideal axis propagates the modes' free decay only
        _fill_regime(r, prm, omega, zeta, gamma, coef, kp, levels, phi, g)


def build_tables(prm, omega, zeta, gamma, coef, levels):
    """Propagator tables (R, L, D, D) and (R, L, D), L = levels + 1 + N_PROBES, for the rig gain prm[P_KP].

    R = 4 regimes for the dc-motor and ideal axes (the ideal axis fills STUCK only); the servo
    (prm[P_AXIS]) has R = 8, D = 6 + 2n and three input columns (force, velocity reference, the
    velocity feed-forward's ramp rate), g of shape (8, levels+1+N_PROBES, 3D); its probe levels are
    zero (the servo's steps do not read them).

    Parameters
    ----------
    prm : (N_PARAMS,) array
        The parameter vector (P_C1 ... P_H; P_H is the step h).
    omega, zeta, gamma, coef : (n,) arrays
        Modal frequencies, rad/s, damping ratios, wall participations and force coefficients, N/m.
    levels : int
        Sub-steps h/2**j, j = 0..levels.

    Returns
    -------
    tuple of numpy.ndarray
        ``phi[regime, j] = exp(A h/2^j)`` and ``g[regime, j] = ∫ exp(A s) ds b``, j = 0..levels, then
        the N_PROBES probe levels of the dc-motor's and ideal axis's regimes (:func:`_fill_probes`);
        cached by the bytes of the inputs (the last 64), so do not modify them.
    """
    # C-contiguous float64 at this boundary: the compiled module's wrappers check neither layout nor dtype
    prm, omega, zeta, gamma, coef = (np.ascontiguousarray(a, dtype=np.float64)
                                     for a in (prm, omega, zeta, gamma, coef))
    levels = int(levels)
    if omega.size == 0 or levels < SUB_NEAR:  # the probe rows need a mode (row 2 is the force's) and h/4
        raise ValueError(f"propagator tables need at least one mode and levels >= {SUB_NEAR}, got "
                         f"{omega.size} modes and levels = {levels}")
    key = (prm.tobytes(), omega.tobytes(), zeta.tobytes(), gamma.tobytes(), coef.tobytes(), levels)
    hit = _TABLES.get(key)
    if hit is not None:  # a design or sweep asks for the same (rig, fill) again: ~0.2 ms saved per call
        _TABLES.move_to_end(key)
        return hit
    if prm[P_AXIS] == AXIS_SERVO:
        d, nreg, ncol = 6 + 2 * omega.size, N_SERVO_REGIMES, 3
    else:
        d, nreg, ncol = 4 + 2 * omega.size, 4, 1
    phi = np.zeros((nreg, levels + 1 + N_PROBES, d, d))
    g = np.zeros((nreg, levels + 1 + N_PROBES, ncol * d))
    _build_tables(prm, omega, zeta, gamma, coef, prm[P_KP], levels, phi, g)
    _TABLES[key] = (phi, g)
    if len(_TABLES) > TABLE_CACHE_SIZE:
        _TABLES.popitem(last=False)
    return phi, g


#: propagator tables by the exact bytes of everything they are built from (parameters, modes, levels):
#: a changed rig or fill is a new key, never a stale table. The cached arrays are shared: read only.
TABLE_CACHE_SIZE = 64
_TABLES: OrderedDict = OrderedDict()


# ---------------------------------------------------------------------------- dynamics helpers
# The helpers called once or more per (sub-)step take scalars where they can: every array
# argument of a non-inlined call costs an atomic reference-count pair, which dominated the
# step time before.
@njit(cache=True, error_model="numpy")
def _volt(x, c, kind, vsat, kp, vheld):
    """Motor voltage, V: saturated P control, the held sample, or the open-loop channel."""
    if kind == KIND_CLOSED:
        v = kp * (c - x)
        if v > vsat:
            return vsat
        if v < -vsat:
            return -vsat
        return v
    if kind == KIND_DISCRETE:
        return vheld
    return c


@njit(cache=True, error_model="numpy")
def _sat(x, c, kind, vsat, kp):
    """Saturation state of the continuous controller: +1, −1 or 0."""
    if kind != KIND_CLOSED:
        return 0
    e = kp * (c - x)
    if e > vsat:
        return 1
    if e < -vsat:
        return -1
    return 0


@njit(**_HOT)
def _voltage(y, kind, prm, kp, vheld, ic):
    return _volt(y[0], y[ic], kind, prm[P_VSAT], kp, vheld)


@njit(**_HOT)
def _sat_state(y, kind, prm, kp, ic):
    return _sat(y[0], y[ic], kind, prm[P_VSAT], kp)


@njit(**_INLINE)
def _held(y, kind, c1, vsat, kp, vheld, coef, dcoef, n, ic):
    """Force the static friction must hold at ẋ = 0: C1·V − Σ (c_n η_n + d_n η̇_n), N."""
    f = c1 * _volt(y[0], y[ic], kind, vsat, kp, vheld)
    for i in range(n):
        f -= coef[i] * y[2 + i] + dcoef[i] * y[2 + n + i]
    return f


@njit(**_HOT)
def _hold_force(y, kind, prm, kp, vheld, coef, dcoef, n, ic):
    """:func:`_held` with the rig's parameters ``prm``, N."""
    return _held(y, kind, prm[P_C1], prm[P_VSAT], kp, vheld, coef, dcoef, n, ic)


@njit(**_INLINE)
def _stick(y, flags, gamma, n):
    """Stick the cart: ẋ = 0, and the modes feel the velocity jump (η̇_n −= Γ_n ẋ)."""
    v = y[1]
    for i in range(n):
        y[2 + n + i] -= gamma[i] * v
    y[1] = 0.0
    flags[0] = 1


@njit(**_INLINE)
def _inconsistent(y, stuck, sigma, sat, kind, c1, vsat, fs, vstick, kp, vheld, coef, dcoef, n, ic, fric):
    """True when the regime (stuck, sigma, sat) no longer holds at state y."""
    if fric:
        v = y[1]
        if stuck == 0:
            if v * sigma < 0.0:
                return True
            if abs(v) >= vstick:
                fric = False  # cannot stick: skip the force
        if fric:
            f = _held(y, kind, c1, vsat, kp, vheld, coef, dcoef, n, ic)
            if stuck == 1:
                return abs(f) > fs
            if abs(f) < fs:
                return True
    elif stuck == 1:
        return True
    if kind == KIND_CLOSED and _sat(y[0], y[ic], kind, vsat, kp) != sat:
        return True
    return False


@njit(**_INLINE)
def _swapped(slow0, weak0, weak1):
    """Between two check points at which |ẋ| < v_stick changed (``slow0`` before), did |F| < μ_s·N change
    the other way? Then the stick condition (both) may have held between them though neither point shows
    it: a window shorter than the check spacing (thesis-lab, A1 = 0.655, t2 = 1.0 s: 0.94 ms between
    probes 2.5 ms apart, the residual 13.72 mm instead of 17.27)."""
    return weak0 != weak1 and slow0 != weak0


@njit(**_INLINE)
def _stick_window(y0, y1, kind, c1, vsat, fs, vstick, kp, vheld, coef, dcoef, n, ic):
    """:func:`_swapped` between the sliding states y0 and y1 (a trial step's start and end)."""
    slow0 = abs(y0[1]) < vstick
    if slow0 == (abs(y1[1]) < vstick):
        return False
    return _swapped(slow0, abs(_held(y0, kind, c1, vsat, kp, vheld, coef, dcoef, n, ic)) < fs,
                    abs(_held(y1, kind, c1, vsat, kp, vheld, coef, dcoef, n, ic)) < fs)


@njit(**_INLINE)
def _window_inside(y0, y1, kind, c1, vsat, fs, vstick, kp, vheld, coef, dcoef, n, ic):
    """For one sub-step whose ends :func:`_swapped`: with |ẋ| − v_stick and |F| − μ_s·N linear across it,
    did the one condition turn on before the other turned off (a stick window inside)?"""
    s0 = abs(y0[1]) - vstick
    s1 = abs(y1[1]) - vstick
    w0 = abs(_held(y0, kind, c1, vsat, kp, vheld, coef, dcoef, n, ic)) - fs
    w1 = abs(_held(y1, kind, c1, vsat, kp, vheld, coef, dcoef, n, ic)) - fs
    at_slow = s0 / (s0 - s1)  # the two crossings, as fractions of the sub-step (the signs differ)
    at_weak = w0 / (w0 - w1)
    return at_slow < at_weak if s0 >= 0.0 else at_weak < at_slow


@njit(**_HOT)
def _switch(y, flags, kind, prm, kp, vheld, coef, dcoef, gamma, n, ic, fric):
    """Apply the regime transitions at state y (may change y: the stick velocity reset)."""
    for _ in range(4):
        if not _inconsistent(y, flags[0], flags[1], flags[2], kind, prm[P_C1], prm[P_VSAT], prm[P_FS],
                             prm[P_VSTICK], kp, vheld, coef, dcoef, n, ic, fric):
            return
        fh = _hold_force(y, kind, prm, kp, vheld, coef, dcoef, n, ic)
        if flags[0] == 1:
            flags[0] = 0
            flags[1] = 1 if fh > 0.0 else -1
        elif fric and abs(fh) < prm[P_FS] and (abs(y[1]) < prm[P_VSTICK] or y[1] * flags[1] < 0.0):
            _stick(y, flags, gamma, n)
        elif fric and y[1] * flags[1] < 0.0:
            flags[1] = -flags[1]
        flags[2] = _sat(y[0], y[ic], kind, prm[P_VSAT], kp)


@njit(cache=True, error_model="numpy")
def _regime_force(stuck, sigma, sat, kind, c1, vsat, fc, vheld):
    """(regime, constant force f) for the current regime flags."""
    if stuck == 1:
        return STUCK, 0.0
    fr = -sigma * fc
    if kind == KIND_CLOSED:
        if sat == 0:
            return LIN, fr
        return CONST, sat * c1 * vsat + fr
    if kind == KIND_DISCRETE:
        return CONST, c1 * vheld + fr
    return OPEN, fr


@njit(**_HOT, fastmath=_FAST)
def _rows_loop(phi, g, regime, lev, y, f, out, d, m):
    """The row sums of :func:`_row_sums_ir` for the first m rows by numba's loop (a state size it does not
    cover; reassociation lets LLVM vectorize each row's dot product)."""
    for i in range(m):
        s = g[regime, lev, i] * f
        for j in range(d):
            s += phi[regime, lev, i, j] * y[j]
        out[i] = s


#: The rows but the channel's by :func:`_row_sums_ir`'s vector code (a state size it covers), else by
#: :func:`_rows_loop`, one row at a time, each a vectorized dot product.
#:
#: Inlined since the vector code (an inlined function loses its fastmath flags, but the intrinsic's FMAs
#: are explicit; the loop for other sizes stays a call): the call passed the arrays' structs, ~40 words,
#: for ~30 ns of work. The thesis ZV grid's kernel 0.91-0.94x (bench/simulate.py --against, and one
#: thread: 0.88-0.90x without friction). The servo's _prop3 inlined was 1.04x on belt-servo's grid: a call.
#:
#: Measured and not adopted (thesis ZV grid, one thread, interleaved best of 7, before the vector code): a
#: column form for D = 16 (tables transposed, 14 scalar accumulators) was 1.08x the kernel time, and
#: 0.996-0.998x once numba's SLP vectorizer (off by default, NUMBA_SLP_VECTORIZE=1) packed them into 4-wide
#: FMAs; the rows with D fixed at 16 (scalar code) were 1.16x. A column form as vector code (two chains of
#: 16 broadcast FMAs on 4-wide columns) took 27.8 ns a chained step against the rows' 31 ns in the same
#: numba benchmark: not worth transposing the tables. Measured again in the engine (issue 18): the stacked
#: tables carried a transposed copy and the rows came from columns (y[j] broadcast, two 4-wide FMA chains
#: per four rows; a chained 16-state step 14.6 ns against these rows' 23 ns in C): the thesis ZV grid's
#: kernel 0.984x, belt-servo's 0.945x, gantry-ideal's 1.009x (bench/simulate.py --against, two threads):
#: the step's latency hides behind the checks beside it (bench/lineprofile.py). 1.6 % on the grid issue 18
#: times did not pay for a second copy of every table.
@njit(**_INLINE)
def _prop(phi, g, regime, lev, y, f, out, d):
    # the channel rows are trivial: c += ċ·h_lev, ċ constant
    # (no array views here: each view would cost an atomic reference-count pair per call)
    if not (_ROWS and _row_sums2(phi, g, regime, lev, y, f, out, d)):
        _rows_loop(phi, g, regime, lev, y, f, out, d, d - 2)
    out[d - 2] = y[d - 2] + phi[regime, lev, d - 2, d - 1] * y[d - 1]
    out[d - 1] = y[d - 1]


@njit(**_INLINE)
def _prop_stuck(phi, lev, y, out, n):
    """Stuck cart: x, ẋ = 0 fixed, the channel ramps, each mode decays freely (2×2 blocks)."""
    out[0] = y[0]
    out[1] = 0.0
    for i in range(n):
        a = y[2 + i]
        b = y[2 + n + i]
        out[2 + i] = phi[STUCK, lev, 2 + i, 2 + i] * a + phi[STUCK, lev, 2 + i, 2 + n + i] * b
        out[2 + n + i] = phi[STUCK, lev, 2 + n + i, 2 + i] * a + phi[STUCK, lev, 2 + n + i, 2 + n + i] * b
    ic = 2 + 2 * n
    out[ic] = y[ic] + phi[STUCK, lev, ic, ic + 1] * y[ic + 1]
    out[ic + 1] = y[ic + 1]


@njit(**_INLINE)
def _base_cap(
    y, stuck, sigma, kind, c1, c2, vsat, fc, fs, vstick, mass, h, kp, vheld, coef, dcoef, capk, n, ic, full,
    fric,
):
    """Largest trial sub-step: a full step, or 1/2**SUB_NEAR of it when a stick or breakaway
    could begin *and end* inside one step (the end-of-step check alone would miss it).

    The test is a Taylor bound over one step h of the force the static friction must hold,
    ``|F(t+s)| ≤ |F| + h|F'| + h²/2·Σ|c_n|ω_n²R_n·2`` (and likewise for ẋ when sliding).
    ``capk`` holds the move's per-mode factors (:func:`_simulate_one`): d_n·ω_n², then
    1.5·(|c_n| + |d_n|ω_n)·ω_n² and 2·(|c_n| + |d_n|ω_n)·ω_n, the weights of |η_n| and |η̇_n| in the bound.
    """
    if not fric:
        return full
    f = c1 * _volt(y[0], y[ic], kind, vsat, kp, vheld)
    df = 0.0
    d2 = 0.0
    for i in range(n):
        f -= coef[i] * y[2 + i] + dcoef[i] * y[2 + n + i]
        df -= coef[i] * y[2 + n + i] - capk[i] * y[2 + i]
        # ω²R_n without a square root: R_n ≤ |η|(1 + σ/ω_d) + |η̇|/ω_d, with ω_d ≥ ω/2 for ζ < 0.86;
        # the damping force d_n·η̇_n (d_n = 2ζ_n c_n/ω_n) adds at most d_n ω_n³ R_n, the factor (1 + 2ζ_n);
        # the per-mode factors are the move's constants (computed in _simulate_one)
        d2 += capk[n + i] * abs(y[2 + i]) + capk[2 * n + i] * abs(y[2 + n + i])
    if kind == KIND_CLOSED and _sat(y[0], y[ic], kind, vsat, kp) == 0:
        df += c1 * kp * (y[ic + 1] - y[1])
    elif kind == KIND_OPEN:
        df += c1 * y[ic + 1]
    reach = 2.0 * (h * abs(df) + h * h * d2)
    if stuck == 1:
        return full >> SUB_NEAR if abs(f) + reach >= fs else full
    v = y[1]
    acc = f - c2 * v - sigma * fc
    acc /= mass
    near_v = abs(v) < vstick + 2.0 * abs(acc) * h + 4.0 * reach / mass * h
    if near_v and abs(f) - reach < fs:
        return full >> SUB_NEAR
    return full


@njit(**_HOT, fastmath=_FAST)
def _probe(phi, g, regime, lev, row, y, f, d):
    """Row ``row`` of the probe level ``lev`` applied to the start state y and the force f."""
    s = g[regime, lev, row] * f
    for j in range(d):
        s += phi[regime, lev, row, j] * y[j]
    return s


@njit(**_INLINE)
def _probe_force(phi, g, regime, lev, y, f, d, kind, c1, vsat, kp, vheld, coef, dcoef, n, ic):
    """The held force at probe level ``lev`` of the step from y (level 0: at y itself), N."""
    if lev == 0:
        return _held(y, kind, c1, vsat, kp, vheld, coef, dcoef, n, ic)
    x = _probe(phi, g, regime, lev, 0, y, f, d)
    c = y[ic] + phi[regime, lev, ic, ic + 1] * y[ic + 1]
    return c1 * _volt(x, c, kind, vsat, kp, vheld) - _probe(phi, g, regime, lev, 2, y, f, d)


@njit(**_INLINE)
def _near_step_whole(phi, g, regime, f, y, out, stuck, sigma, sat, kind, c1, vsat, fs, vstick, kp, vheld,
                     coef, dcoef, n, ic, levels, fric):
    """Propagate a step whole into ``out`` if its regime holds at the 2**SUB_NEAR − 1 inner check points
    (probe rows, :func:`_fill_probes`) and at its end; False (``out`` undefined) if it may not.

    The checks are :func:`_inconsistent`'s, on x, ẋ, the channel and the liquid's force at each point,
    and :func:`_swapped` between consecutive points: the same tests the sub-stepped path makes at its
    sub-step ends.
    """
    d = y.size
    if stuck == 1:  # x and ẋ = 0 held: a breakaway is the force's (_inconsistent), no saturation test
        if not fric:
            return False
        for j in range(1, N_PROBES + 1):
            lev = levels + j
            c = y[ic] + phi[STUCK, lev, ic, ic + 1] * y[ic + 1]
            force = c1 * _volt(y[0], c, kind, vsat, kp, vheld) - _probe(phi, g, STUCK, lev, 2, y, 0.0, d)
            if abs(force) > fs:
                return False
        _prop_stuck(phi, 0, y, out, n)
        return not _inconsistent(out, 1, sigma, sat, kind, c1, vsat, fs, vstick, kp, vheld, coef, dcoef, n,
                                 ic, fric)
    slow0 = abs(y[1]) < vstick  # |ẋ| < v_stick at the last check point (first the start, probe level 0)
    lev0 = 0
    for j in range(1, N_PROBES + 1):
        lev = levels + j
        v = _probe(phi, g, regime, lev, 1, y, f, d)
        need_f = fric and abs(v) < vstick
        turned = fric and need_f != slow0
        if fric and v * sigma < 0.0:
            return False
        if need_f or turned or kind == KIND_CLOSED:
            x = _probe(phi, g, regime, lev, 0, y, f, d)
            c = y[ic] + phi[regime, lev, ic, ic + 1] * y[ic + 1]
            if need_f or turned:
                force = c1 * _volt(x, c, kind, vsat, kp, vheld) - _probe(phi, g, regime, lev, 2, y, f, d)
                if need_f and abs(force) < fs:
                    return False
                if turned:
                    f0 = _probe_force(phi, g, regime, lev0, y, f, d, kind, c1, vsat, kp, vheld, coef, dcoef,
                                      n, ic)
                    if _swapped(slow0, abs(f0) < fs, abs(force) < fs):
                        return False
            if kind == KIND_CLOSED and _sat(x, c, kind, vsat, kp) != sat:
                return False
        slow0 = need_f
        lev0 = lev
    _prop(phi, g, regime, 0, y, f, out, d)
    if _inconsistent(out, 0, sigma, sat, kind, c1, vsat, fs, vstick, kp, vheld, coef, dcoef, n, ic, fric):
        return False
    if fric and (abs(out[1]) < vstick) != slow0:
        f0 = _probe_force(phi, g, regime, lev0, y, f, d, kind, c1, vsat, kp, vheld, coef, dcoef, n, ic)
        f1 = _held(out, kind, c1, vsat, kp, vheld, coef, dcoef, n, ic)
        return not _swapped(slow0, abs(f0) < fs, abs(f1) < fs)
    return True


@njit(cache=True, error_model="numpy", inline="always")
def _advance(y, flags, kind, prm, kp, vheld, phi, g, coef, dcoef, gamma, capk, n, levels, fric, ytmp):
    """Advance y by one grid step with located switching; return the number of events (or -1)."""
    d = y.size
    ic = 2 + 2 * n
    full = 1 << levels
    left = full
    stuck, sigma, sat = flags[0], flags[1], flags[2]
    c1, vsat, fc, fs, vstick = prm[P_C1], prm[P_VSAT], prm[P_FC], prm[P_FS], prm[P_VSTICK]
    c2, mass, h = prm[P_C2], prm[P_MASS], prm[P_H]
    cap = _base_cap(
        y, stuck, sigma, kind, c1, c2, vsat, fc, fs, vstick, mass, h, kp, vheld, coef, dcoef, capk, n, ic,
        full, fric,
    )
    cap_lev = 0 if cap == full else SUB_NEAR
    if cap != full:
        # a step near a possible stick or breakaway: most do not switch (thesis ZV grid, per move: 37 of
        # 45 sliding, 49 of 56 stuck). Check the regime at the inner points from the probe rows and take
        # the step whole, one propagation instead of 2**SUB_NEAR (sliding: 0.89-0.97x the kernel time,
        # stuck: 0.83-0.99x more); else sub-step as before
        regime, f = _regime_force(stuck, sigma, sat, kind, c1, vsat, fc, vheld)
        if _near_step_whole(phi, g, regime, f, y, ytmp, stuck, sigma, sat, kind, c1, vsat, fs, vstick, kp,
                            vheld, coef, dcoef, n, ic, levels, fric):
            for i in range(d):
                y[i] = ytmp[i]
            return 0
    events = 0
    bad_end = -1  # where the last rejected trial ended (in sub-steps h/2**levels from the step start)
    while left > 0:
        p = cap
        lev = cap_lev
        while p > left:
            p >>= 1
            lev += 1
        if p > 1 and full - left + p == bad_end:
            # the bisection's second half ends where the rejected trial ended: its state is that trial's
            # (to round-off), so it is rejected too; halve at once. Saves ~2.7 of the ~13 sub-steps an
            # event cost (thesis ZV grid: 51 of 959 per move); the results are bit-identical there. An
            # event is still applied at a propagated sub-step (p == 1).
            cap = p >> 1
            cap_lev = lev + 1
            continue
        regime, f = _regime_force(stuck, sigma, sat, kind, c1, vsat, fc, vheld)
        if regime == STUCK:
            _prop_stuck(phi, lev, y, ytmp, n)
        else:
            _prop(phi, g, regime, lev, y, f, ytmp, d)
        bad = _inconsistent(ytmp, stuck, sigma, sat, kind, c1, vsat, fs, vstick, kp, vheld, coef, dcoef, n,
                            ic, fric)
        inside = False  # a stick window inside this one sub-step (then taken as an event at its end)
        if (not bad and fric and stuck == 0
                and _stick_window(y, ytmp, kind, c1, vsat, fs, vstick, kp, vheld, coef, dcoef, n, ic)):
            if p > 1:
                # both ends consistent, but the stick condition may have held between them: halve and look
                # (bad_end is kept: this trial ends before it)
                cap = p >> 1
                cap_lev = lev + 1
                continue
            # a window shorter than one sub-step, h/2**levels (39 us on a 10 ms grid; thesis-lab A1 = 0.535,
            # t2 = 0.96 s: 30 us, the residual 7.22 mm against the reference's 8.45)
            inside = _window_inside(y, ytmp, kind, c1, vsat, fs, vstick, kp, vheld, coef, dcoef, n, ic)
            bad = inside
        if not bad:
            for i in range(d):
                y[i] = ytmp[i]
            left -= p
            continue
        if p == 1:
            for i in range(d):
                y[i] = ytmp[i]
            left -= 1
            if inside:  # stick at the sub-step's end; _switch then breaks away if |F| > μ_s·N there
                _stick(y, flags, gamma, n)
            _switch(y, flags, kind, prm, kp, vheld, coef, dcoef, gamma, n, ic, fric)
            stuck, sigma, sat = flags[0], flags[1], flags[2]
            events += 2 if inside and stuck == 0 else 1
            if events > MAX_EVENTS_PER_STEP:
                return -1
            bad_end = -1  # a new regime: nothing is known about its trials
            cap = _base_cap(
                y, stuck, sigma, kind, c1, c2, vsat, fc, fs, vstick, mass, h, kp, vheld, coef, dcoef, capk,
                n, ic, full, fric,
            )
            cap_lev = 0 if cap == full else SUB_NEAR
            continue
        bad_end = full - left + p
        cap = p >> 1
        cap_lev = lev + 1
    return events


# ---------------------------------------------------------------------------- servo axis
# Flags of a servo run: [stuck, friction sign σ, velocity clamp ±1/0, force clamp ±1/0]. ``ak`` is
# the command's second difference a_k = (ċ_k − ċ_{k−1})/h, m/s², held over the grid step: the
# acceleration feed-forward is k_fa·a_k and the velocity feed-forward w (state y[ic − 1]) ramps at
# ẇ = a_k (see _simulate_one). ``ic`` is the channel's index, the integrator z sits at ``iz``.
@njit(cache=True, error_model="numpy", inline="always")
def _clamp_state(u, lim):
    if u > lim:
        return 1
    if u < -lim:
        return -1
    return 0


@njit(cache=True, error_model="numpy", inline="always")
def _servo_drive(y, prm, ak, iz, ic, v):
    """(velocity clamp, force clamp, drive force F, N) at state y with the axis speed v (rig/axis.py)."""
    u = prm[P_KV] * (y[ic] - y[0]) + prm[P_KFV] * y[ic - 1]
    vmax = prm[P_VMAX]
    vs = _clamp_state(u, vmax)
    vref = vs * vmax if vs != 0 else u
    a = prm[P_KPV] * (vref - v) + prm[P_KIV] * y[iz] + prm[P_KFA] * ak
    amax = prm[P_AMAX]
    fsat = _clamp_state(a, amax)
    return vs, fsat, prm[P_MLOAD] * (fsat * amax if fsat != 0 else a)


@njit(cache=True, error_model="numpy", inline="always")
def _servo_acmd(y, prm, ak, iz, ic, vs):
    """The acceleration command a_cmd, m/s², with the velocity clamp state vs."""
    if vs != 0:
        vref = vs * prm[P_VMAX]
    else:
        vref = prm[P_KV] * (y[ic] - y[0]) + prm[P_KFV] * y[ic - 1]
    return prm[P_KPV] * (vref - y[1]) + prm[P_KIV] * y[iz] + prm[P_KFA] * ak


@njit(cache=True, error_model="numpy", inline="always")
def _servo_hold(y, prm, ak, coef, dcoef, gamma, n, iz, ic):
    """Force the static friction must hold once stuck, N: F − Σ (c_n η_n + d_n η̇_n) evaluated at the
    state the stick leaves, ẋ = 0 and η̇_n − Γ_n ẋ (the velocity loop's K_P·M_load·ẋ is of the order of
    F_c near the stick speed, so the force at the sliding state would make stick and breakaway disagree).
    """
    _, _, f = _servo_drive(y, prm, ak, iz, ic, 0.0)
    v = y[1]
    for i in range(n):
        f -= coef[i] * y[2 + i] + dcoef[i] * (y[2 + n + i] - gamma[i] * v)
    return f


@njit(cache=True, error_model="numpy", inline="always")
def _servo_rates(y, s, vsat, sigma, prm, ak, coef, dcoef, n, ic):
    """(da_cmd/dt with the integrator frozen, K_I·(v_ref − ẋ)) with the force clamped at s·M_load·a_max.

    The first is the clamped field's rate, the sum of both the unclamped one's (the force, and so ẍ,
    is the same on the clamp): they decide between FLIM, SLIDE and LIN at the clamp.
    """
    v = y[1]
    f = s * prm[P_MLOAD] * prm[P_AMAX] - prm[P_C2] * v - sigma * prm[P_FC]
    for i in range(n):
        f -= coef[i] * y[2 + i] + dcoef[i] * y[2 + n + i]
    acc = f / prm[P_MASS]
    vmax = prm[P_VMAX]
    if vsat != 0:
        vref = vsat * vmax
        dvref = 0.0
    else:
        vref = prm[P_KV] * (y[ic] - y[0]) + prm[P_KFV] * y[ic - 1]
        dvref = prm[P_KV] * (y[ic + 1] - v) + prm[P_KFV] * ak
    return prm[P_KPV] * (dvref - acc), prm[P_KIV] * (vref - v)


@njit(cache=True, error_model="numpy", inline="always")
def _servo_inconsistent(y, stuck, sigma, vsat, fsat, prm, ak, coef, dcoef, gamma, n, iz, ic, fric):
    """True when the servo regime (stuck, σ, clamps) no longer holds at state y."""
    vs, fl, _ = _servo_drive(y, prm, ak, iz, ic, y[1])
    if fsat == 2 or fsat == -2:
        # sliding on the clamp: while the clamped field points inside and the unclamped one outside
        s = fsat // 2
        rf, ri = _servo_rates(y, s, vsat, sigma, prm, ak, coef, dcoef, n, ic)
        if s * rf >= 0.0 or s * (rf + ri) <= 0.0:
            return True
        fl = fsat
    if fric:
        v = y[1]
        check = True
        if stuck == 0:
            if v * sigma < 0.0:
                return True
            if abs(v) >= prm[P_VSTICK]:
                check = False
        if check:
            f = _servo_hold(y, prm, ak, coef, dcoef, gamma, n, iz, ic)
            if stuck == 1:
                if abs(f) > prm[P_FS]:
                    return True
            elif abs(f) < prm[P_FS]:
                return True
    elif stuck == 1:
        return True
    return vs != vsat or fl != fsat


@njit(**_INLINE)
def _servo_stick_window(y0, y1, prm, ak, coef, dcoef, gamma, n, iz, ic):
    """:func:`_swapped` between the servo's sliding states y0 and y1 (a trial step's start and end)."""
    vst, fs = prm[P_VSTICK], prm[P_FS]
    slow0 = abs(y0[1]) < vst
    if slow0 == (abs(y1[1]) < vst):
        return False
    return _swapped(slow0, abs(_servo_hold(y0, prm, ak, coef, dcoef, gamma, n, iz, ic)) < fs,
                    abs(_servo_hold(y1, prm, ak, coef, dcoef, gamma, n, iz, ic)) < fs)


@njit(**_HOT)
def _servo_switch(y, flags, prm, ak, coef, dcoef, gamma, n, iz, ic, fric, tol_t):
    """Apply the servo's regime transitions at y (the stick velocity reset as for the dc-motor)."""
    for _ in range(4):
        if not _servo_inconsistent(y, flags[0], flags[1], flags[2], flags[3], prm, ak, coef, dcoef, gamma, n,
                                   iz, ic, fric):
            return
        fh = _servo_hold(y, prm, ak, coef, dcoef, gamma, n, iz, ic)
        if flags[0] == 1:
            if not fric or abs(fh) > prm[P_FS]:
                flags[0] = 0
                flags[1] = 1 if fh > 0.0 else -1
        elif fric and abs(fh) < prm[P_FS] and (abs(y[1]) < prm[P_VSTICK] or y[1] * flags[1] < 0.0):
            _stick(y, flags, gamma, n)
        elif fric and y[1] * flags[1] < 0.0:
            flags[1] = -flags[1]
        vs, fl, _ = _servo_drive(y, prm, ak, iz, ic, y[1])
        prev = flags[3]
        flags[2] = vs
        if flags[0] == 0:
            # on the clamp (a_cmd within the event resolution of ±a_max) the two fields decide:
            # the clamped one pointing outwards holds it (FLIM), the unclamped one pointing inwards
            # releases it (LIN), otherwise it slides (SLIDE); away from it the state decides
            sgn = prev // 2 if (prev == 2 or prev == -2) else (prev if prev != 0 else fl)
            if sgn != 0:
                rf, ri = _servo_rates(y, sgn, vs, flags[1], prm, ak, coef, dcoef, n, ic)
                amax = prm[P_AMAX]
                a = _servo_acmd(y, prm, ak, iz, ic, vs)
                if abs(a - sgn * amax) <= 1e-9 * amax + 2.0 * tol_t * (abs(rf) + abs(ri)):
                    if sgn * rf >= 0.0:
                        fl = sgn
                    elif sgn * (rf + ri) <= 0.0:
                        fl = 0
                    else:
                        fl = 2 * sgn
        flags[3] = fl


@njit(cache=True, error_model="numpy", inline="always")
def _servo_regime(stuck, sigma, vsat, fsat, prm, ak):
    """(regime, constant force f, N, velocity reference u, m/s) for the servo's flags."""
    vmax = prm[P_VMAX]
    if stuck == 1:
        if fsat != 0:
            return STUCK, 0.0, 0.0
        if vsat != 0:
            return SERVO_STUCK_VLIM, 0.0, vsat * vmax
        return SERVO_STUCK_LIN, 0.0, 0.0
    fr = -sigma * prm[P_FC]
    if fsat == 2 or fsat == -2:
        regime = SERVO_SLIDE if vsat == 0 else SERVO_SLIDE_V
        return regime, (fsat // 2) * prm[P_MLOAD] * prm[P_AMAX] + fr, 0.0
    if fsat != 0:
        return SERVO_FLIM, fsat * prm[P_MLOAD] * prm[P_AMAX] + fr, 0.0
    if vsat != 0:
        return SERVO_VLIM, prm[P_MLOAD] * prm[P_KFA] * ak + fr, vsat * vmax
    return SERVO_LIN, prm[P_MLOAD] * prm[P_KFA] * ak + fr, 0.0


@njit(**_HOT, fastmath=_FAST)
def _prop3(phi, g, regime, lev, y, f, u, a, out, d):
    """One (sub-)step with three constant inputs (force f, velocity reference u, ramp rate a).

    The feed-forward row w (d − 3: ẇ = a) and the channel rows are trivial; the u and a columns are
    skipped when their input is zero (u outside the velocity clamp, a after the move), which adds
    exact zeros only.
    """
    d2 = 2 * d
    if not (_ROWS and _row_sums3(phi, g, regime, lev, y, f, out, d)):  # vector code, as _prop
        _rows_loop(phi, g, regime, lev, y, f, out, d, d - 3)
    if u != 0.0:
        for i in range(d - 3):
            out[i] += g[regime, lev, d + i] * u
    if a != 0.0:
        for i in range(d - 3):
            out[i] += g[regime, lev, d2 + i] * a
    out[d - 3] = y[d - 3] + g[regime, lev, d2 + d - 3] * a
    out[d - 2] = y[d - 2] + phi[regime, lev, d - 2, d - 1] * y[d - 1]
    out[d - 1] = y[d - 1]


@njit(cache=True, error_model="numpy", inline="always")
def _servo_near_clamp(y, flags, prm, ak, coef, dcoef, n, iz, ic):
    """True when a clamp could be reached (or left) within about a step: the end-of-step check alone
    would miss an excursion of a_cmd beyond ±a_max (or of the velocity reference beyond ±v_max) that
    begins and ends inside the step (the velocity loop is faster than the grid)."""
    h = prm[P_H]
    vmax = prm[P_VMAX]
    u = prm[P_KV] * (y[ic] - y[0]) + prm[P_KFV] * y[ic - 1]
    du = prm[P_KV] * (y[ic + 1] - y[1]) + prm[P_KFV] * ak
    if abs(vmax - abs(u)) < 2.0 * h * abs(du) + SERVO_MARGIN * vmax:
        return True
    fl = flags[3]
    if fl == 2 or fl == -2:
        return True
    amax = prm[P_AMAX]
    a = _servo_acmd(y, prm, ak, iz, ic, flags[2])
    if fl != 0:
        rf, ri = _servo_rates(y, fl, flags[2], flags[1], prm, ak, coef, dcoef, n, ic)
        rate = abs(rf)
    else:
        # the unclamped rate: ȧ_cmd = K_P(v̇_ref − ẍ) + K_I(v_ref − ẋ) with the force M_load·a_cmd
        rf, ri = _servo_rates(y, 0, flags[2], flags[1], prm, ak, coef, dcoef, n, ic)
        rate = abs(rf + ri - prm[P_KPV] * prm[P_MLOAD] * a / prm[P_MASS])
    return abs(amax - abs(a)) < 2.0 * h * rate + SERVO_MARGIN * amax


@njit(cache=True, error_model="numpy", inline="always")
def _servo_cap(y, flags, prm, ak, coef, dcoef, gamma, omega, n, iz, ic, full, fric):
    """Largest trial sub-step of the servo: 1/2**SUB_NEAR of the step near a stick or breakaway,
    1/2**SERVO_SUB_NEAR near a clamp (:func:`_servo_near_clamp`)."""
    if flags[0] == 0 and _servo_near_clamp(y, flags, prm, ak, coef, dcoef, n, iz, ic):
        return full >> SERVO_SUB_NEAR
    if not fric:
        return full
    f = _servo_hold(y, prm, ak, coef, dcoef, gamma, n, iz, ic)
    h = prm[P_H]
    if flags[0] == 1:
        # the drive force ramps with the integrator: K_I·M_load·|v_ref| per second, plus the slosh force
        rate = prm[P_MLOAD] * (prm[P_KIV] * (prm[P_KV] * abs(y[ic] - y[0]) + prm[P_KFV] * abs(y[ic - 1]))
                               + prm[P_KPV] * (prm[P_KV] * abs(y[ic + 1]) + prm[P_KFV] * abs(ak)))
        for i in range(n):
            rate += (abs(coef[i]) + abs(dcoef[i]) * omega[i]) * (
                omega[i] * abs(y[2 + i]) + 2.0 * abs(y[2 + n + i]))
        return full >> SUB_NEAR if abs(f) + 2.0 * h * rate >= prm[P_FS] else full
    acc = (f - prm[P_C2] * y[1] - flags[1] * prm[P_FC]) / prm[P_MASS]
    if abs(y[1]) < prm[P_VSTICK] + 2.0 * abs(acc) * h:
        return full >> SUB_NEAR
    return full


@njit(cache=True, error_model="numpy", inline="always")
def _level(cap, full):
    lev = 0
    while (cap << lev) < full:
        lev += 1
    return lev


@njit(**_HOT)
def _advance_servo(y, flags, prm, ak, phi, g, coef, dcoef, gamma, omega, n, levels, fric, ytmp):
    """The servo's :func:`_advance`: one grid step with located switching; the events (or -1)."""
    d = y.size
    iz = 2 + 2 * n
    ic = 4 + 2 * n
    full = 1 << levels
    left = full
    cap = _servo_cap(y, flags, prm, ak, coef, dcoef, gamma, omega, n, iz, ic, full, fric)
    cap_lev = _level(cap, full)
    events = 0
    bad_end = -1  # as in _advance: a second half ending where a rejected trial ended is rejected too
    while left > 0:
        p = cap
        lev = cap_lev
        while p > left:
            p >>= 1
            lev += 1
        if p > 1 and full - left + p == bad_end:
            cap = p >> 1
            cap_lev = lev + 1
            continue
        regime, f, u = _servo_regime(flags[0], flags[1], flags[2], flags[3], prm, ak)
        _prop3(phi, g, regime, lev, y, f, u, ak, ytmp, d)
        if flags[0] == 1:
            ytmp[1] = 0.0
        bad = _servo_inconsistent(ytmp, flags[0], flags[1], flags[2], flags[3], prm, ak, coef, dcoef, gamma,
                                  n, iz, ic, fric)
        if (not bad and p > 1 and fric and flags[0] == 0
                and _servo_stick_window(y, ytmp, prm, ak, coef, dcoef, gamma, n, iz, ic)):
            cap = p >> 1  # a stick window may lie inside (as in _advance): halve and look
            cap_lev = lev + 1
            continue
        if not bad:
            for i in range(d):
                y[i] = ytmp[i]
            left -= p
            continue
        if p == 1:
            for i in range(d):
                y[i] = ytmp[i]
            left -= 1
            _servo_switch(y, flags, prm, ak, coef, dcoef, gamma, n, iz, ic, fric, prm[P_H] / full)
            events += 1
            if events > MAX_EVENTS_PER_STEP:
                return -1
            bad_end = -1  # a new regime: nothing is known about its trials
            cap = _servo_cap(y, flags, prm, ak, coef, dcoef, gamma, omega, n, iz, ic, full, fric)
            cap_lev = _level(cap, full)
            continue
        bad_end = full - left + p
        cap = p >> 1
        cap_lev = lev + 1
    return events


# ---------------------------------------------------------------------------- ideal axis
@njit(**_HOT)
def _ideal_jump(y, gamma, omega, zeta, n, ic, samples):
    """The ideal axis at a grid point: x := c; the modes take the command's jumps exactly.

    A velocity jump Δċ (the piecewise-linear command's kink) is an acceleration impulse:
    η̇_n += Γ_n·Δċ. A position jump Δ (a step command) is a doublet Γ_nΔ·δ'(t) on the right of
    η̈_n + 2ζ_nω_nη̇_n + ω_n²η_n = Γ_n ẍ; integrating across it gives η_n += Γ_nΔ and
    η̇_n −= 2ζ_nω_nΓ_nΔ (the response Γ_nΔ·ḣ_n of the impulse response h_n, ḣ_n(0+) = 1,
    ḧ_n(0+) = −2ζ_nω_n).
    """
    if samples:
        dv = y[ic + 1] - y[1]
        if dv != 0.0:
            for i in range(n):
                y[2 + n + i] += gamma[i] * dv
    else:
        dx = y[ic] - y[0]
        if dx != 0.0:
            for i in range(n):
                y[2 + i] += gamma[i] * dx
                y[2 + n + i] -= 2.0 * zeta[i] * omega[i] * gamma[i] * dx
    y[0] = y[ic]
    y[1] = y[ic + 1]


@njit(**_HOT)
def _advance_ideal(phi, y, n, ic):
    """One grid step of the ideal axis: free decay of each mode (STUCK blocks), x = c ramps."""
    for i in range(n):
        a = y[2 + i]
        b = y[2 + n + i]
        y[2 + i] = phi[STUCK, 0, 2 + i, 2 + i] * a + phi[STUCK, 0, 2 + i, 2 + n + i] * b
        y[2 + n + i] = phi[STUCK, 0, 2 + n + i, 2 + i] * a + phi[STUCK, 0, 2 + n + i, 2 + n + i] * b
    y[ic] = y[ic] + phi[STUCK, 0, ic, ic + 1] * y[ic + 1]
    y[0] = y[ic]


@njit(cache=True, error_model="numpy")
def _env(eta, etad, om, ze):
    """R with |η(t0 + τ)| ≤ R·e^{−ζωτ} for the free decay from (η, η̇) (Cauchy–Schwarz)."""
    sig = ze * om
    wd = om * math.sqrt(1.0 - ze * ze)
    q = (etad + sig * eta) / wd
    return math.sqrt(eta * eta + q * q)


@njit(**_HOT)
def _envelope(y, n, omega, zeta, i):
    return _env(y[2 + i], y[2 + n + i], omega[i], zeta[i])


@njit(**_HOT)
def _node_peak(y, n, shapes, smax, peak):
    bound = 0.0
    for i in range(n):
        bound += abs(y[2 + i]) * smax[i]
    if bound <= peak:
        return peak
    m = shapes.shape[1]
    for j in range(m):
        s = 0.0
        for i in range(n):
            s += shapes[i, j] * y[2 + i]
        a = abs(s)
        if a > peak:
            peak = a
    return peak


# ---------------------------------------------------------------------------- one move
@njit(**_HOT)
def _simulate_one(
    kind, prm, kp, phi, g, omega, zeta, gamma, coef, shapes, smax, levels, nsteps, ctrl_every,
    cmd_idx, cmd_val, cmd_samples, last_change, early_exit,
    x_hist, wall_hist, v_hist, c_hist, volt_hist, nodes_hist, out, work, flags, k_start, ck_at, ck,
):
    """Simulate one move on the grid t_k = k·h, k = 0..nsteps.

    ``work`` (at least 2D + 6n floats) and ``flags`` (4 ints) are the caller's scratch arrays: this
    function allocates nothing (``_HOT``), so a batch reuses one set per thread.

    Command: either step changes (``cmd_idx`` ascending grid indices, ``cmd_val`` increments,
    channel piecewise constant) or ``cmd_samples`` (nsteps+1 values, channel piecewise linear).
    Fills x_hist, wall_hist (always) and v/c/volt/nodes histories when their length > 0.
    out = [settling_time, residual, peak, final_x, settled, sat_time, status, exit_time, events, stuck_end].

    Resuming: at the top of grid step ``ck_at`` (before its command update) the run's state is saved
    in ``ck`` (D + N_CK floats; its last one is set to ``ck_at`` then). With ``k_start > 0`` the run
    starts from the state ``ck`` holds, saved at step ``k_start`` by a run of the same table whose
    command before ``k_start`` was this one (the same steps before it, or the same samples up to and
    including it), with ``x_hist``/``wall_hist`` still holding that run's grid points before it
    (:func:`_batch_block`). The arithmetic from there is the same, so is every result, bit for bit.
    """
    n = omega.size
    servo = kind == KIND_SERVO
    ideal = kind == KIND_IDEAL
    d = 6 + 2 * n if servo else 4 + 2 * n
    ic = d - 2  # the channel is always the last two entries (the servo's z and w sit before it)
    icd = d - 1
    iz = 2 + 2 * n
    iw = 3 + 2 * n
    h = prm[P_H]
    fric = prm[P_FC] > 0.0 or prm[P_FS] > 0.0
    record = v_hist.size > 0
    keep_nodes = nodes_hist.size > 0
    y = work[0:d]
    ytmp = work[d:2 * d]
    dcoef = work[2 * d:2 * d + n]  # the modes' damping force on the cart, N·s/m: d_n = c_n·2ζ_n/ω_n
    env = work[2 * d + n:2 * d + 2 * n]  # the free decay after an early exit
    decay = work[2 * d + 2 * n:2 * d + 3 * n]
    capk = work[2 * d + 3 * n:2 * d + 6 * n]  # _base_cap's per-mode factors, constant over the move
    for i in range(2 * d):
        work[i] = 0.0
    for i in range(4):  # stuck, sigma, sat (servo: velocity clamp), servo force clamp
        flags[i] = 0
    for i in range(n):
        dcoef[i] = _damping_coef(prm, coef, zeta, omega, i)
        # the dc-motor step cap's factors (_base_cap), once a move instead of once a step: the thesis ZV
        # grid's kernel 0.88-0.97x, median 0.93x (bench/simulate.py --against, six runs). The bound's sum is
        # reassociated, so it may differ by an ulp; no cap decision changed on the benched grids
        # (every row bit-identical), and either decision is exact (it only sets the trial sub-step)
        w = omega[i]
        cw = (abs(coef[i]) + abs(dcoef[i]) * w) * w
        capk[i] = dcoef[i] * w * w
        capk[n + i] = cw * w * 1.5
        capk[2 * n + i] = cw * 2.0
    use_samples = cmd_samples.size > 0
    ptr = 0
    chan = 0.0
    vheld = 0.0
    ak = 0.0  # servo: the command's second difference over the coming step, m/s² (feed-forward rate)
    slope_prev = 0.0
    peak = 0.0
    sat_steps = 0
    status = STATUS_OK
    total_events = 0
    exit_k = nsteps
    if k_start > 0:  # the state a run with the same command up to k_start saved there
        for i in range(d):
            y[i] = ck[i]
        for i in range(4):
            flags[i] = int(ck[d + i])
        vheld = ck[d + 4]
        peak = ck[d + 5]
        sat_steps = int(ck[d + 6])
        total_events = int(ck[d + 7])
        slope_prev = ck[d + 8]
        while ptr < cmd_idx.size and cmd_idx[ptr] < k_start:  # the same sums, in the same order
            chan += cmd_val[ptr]
            ptr += 1
    for k in range(k_start, nsteps + 1):
        if k == ck_at:  # everything the steps carry from one to the next (ak is recomputed below)
            for i in range(d):
                ck[i] = y[i]
            for i in range(4):
                ck[d + i] = flags[i]
            ck[d + 4] = vheld
            ck[d + 5] = peak
            ck[d + 6] = sat_steps
            ck[d + 7] = total_events
            ck[d + 8] = slope_prev
            ck[ck.size - 1] = k  # saved (the caller's marker)
        # ---- command and controller update at grid point k
        changed = k == 0 or use_samples
        if use_samples:
            y[ic] = cmd_samples[k]
            y[icd] = (cmd_samples[k + 1] - cmd_samples[k]) / h if k < nsteps else 0.0
            if servo:
                # the drive's interpolator: the position loop sees the piecewise-linear c; the
                # acceleration feed-forward is the second difference a_k = (ċ_k − ċ_{k−1})/h held over
                # the step and the velocity feed-forward its integral, w = ċ_{k−1} + a_k·(t − t_k),
                # continuous at every sample (w' = a_ff exactly). A velocity feed-forward equal to the
                # step's slope would jump by Δċ at each sample, and the velocity loop's K_P·Δċ kick
                # (≈ 14 m/s² on belt-servo's 10 ms grid) would clamp the force after every sample.
                # w is reset to ċ_{k−1}, the value the propagation reaches, so no round-off drifts.
                y[iw] = slope_prev
                ak = (y[icd] - slope_prev) / h
                slope_prev = y[icd]
        else:
            while ptr < cmd_idx.size and cmd_idx[ptr] <= k:
                chan += cmd_val[ptr]
                ptr += 1
                changed = True
            y[ic] = chan
            y[icd] = 0.0
        if kind == KIND_DISCRETE and k % ctrl_every == 0:
            changed = True
            e = kp * (y[ic] - y[0])
            vs = prm[P_VSAT]
            vheld = vs if e > vs else (-vs if e < -vs else e)
        if ideal:
            _ideal_jump(y, gamma, omega, zeta, n, ic, use_samples)
        elif servo:
            if k == 0:
                if fric:
                    fh = _servo_hold(y, prm, ak, coef, dcoef, gamma, n, iz, ic)
                    if abs(fh) <= prm[P_FS]:
                        flags[0] = 1
                    else:
                        flags[1] = 1 if fh > 0.0 else -1
                vs0, fl0, _ = _servo_drive(y, prm, ak, iz, ic, y[1])
                flags[2] = vs0
                flags[3] = fl0
            if changed:
                _servo_switch(y, flags, prm, ak, coef, dcoef, gamma, n, iz, ic, fric, h / 2.0**levels)
        else:
            if k == 0:
                if fric:
                    fh = _hold_force(y, kind, prm, kp, vheld, coef, dcoef, n, ic)
                    if abs(fh) <= prm[P_FS]:
                        flags[0] = 1
                    else:
                        flags[1] = 1 if fh > 0.0 else -1
                flags[2] = _sat_state(y, kind, prm, kp, ic)
            if changed:  # otherwise the state left by _advance is consistent already
                _switch(y, flags, kind, prm, kp, vheld, coef, dcoef, gamma, n, ic, fric)
        # ---- record grid point k
        x_hist[k] = y[0]
        w = 0.0
        for i in range(n):
            w += y[2 + i]
        wall_hist[k] = w
        bound = 0.0
        for i in range(n):
            bound += abs(y[2 + i]) * smax[i]
        if bound > peak:
            peak = _node_peak(y, n, shapes, smax, peak)
        if servo:
            _, _, vnow = _servo_drive(y, prm, ak, iz, ic, y[1])  # servo: the drive force, N
            if flags[2] != 0 or flags[3] != 0:
                sat_steps += 1
        elif ideal:
            vnow = 0.0
        else:
            vnow = _volt(y[0], y[ic], kind, prm[P_VSAT], kp, vheld)
        if kind == KIND_CLOSED:
            if abs(kp * (y[ic] - y[0])) > prm[P_VSAT]:
                sat_steps += 1
        elif kind == KIND_DISCRETE:
            if abs(kp * (y[ic] - y[0])) > prm[P_VSAT] and k % ctrl_every == 0:
                sat_steps += ctrl_every
        if record:
            v_hist[k] = y[1]
            c_hist[k] = y[ic]
            volt_hist[k] = vnow
        if keep_nodes:
            for j in range(shapes.shape[1]):
                s = 0.0
                for i in range(n):
                    s += shapes[i, j] * y[2 + i]
                nodes_hist[k, j] = s
        if k == nsteps:
            break
        # ---- early exit: stuck for good with a constant command
        # (dc-motor only: a stuck servo's integrator builds up force until breakaway)
        if (early_exit and kind <= KIND_OPEN and flags[0] == 1 and k >= last_change
                and k % EXIT_CHECK_EVERY == 0):
            bound = abs(prm[P_C1] * vnow)
            if kind == KIND_DISCRETE:
                e = kp * (y[ic] - y[0])
                vs = prm[P_VSAT]
                vf = vs if e > vs else (-vs if e < -vs else e)
                bound = max(bound, abs(prm[P_C1] * vf))
            for i in range(n):
                # |c_n η_n + d_n η̇_n| ≤ (|c_n| + |d_n| ω_n) R_n (|η̇_n| ≤ ω_n R_n on the decay envelope)
                bound += (abs(coef[i]) + abs(dcoef[i]) * omega[i]) * _env(y[2 + i], y[2 + n + i], omega[i],
                                                                        zeta[i])
            if bound < prm[P_FS]:
                exit_k = k
                break
        # ---- advance to grid point k+1
        if servo:
            ev = _advance_servo(y, flags, prm, ak, phi, g, coef, dcoef, gamma, omega, n, levels, fric, ytmp)
        elif ideal:
            _advance_ideal(phi, y, n, ic)
            ev = 0
        else:
            ev = _advance(y, flags, kind, prm, kp, vheld, phi, g, coef, dcoef, gamma, capk, n, levels, fric,
                          ytmp)
        if ev < 0:
            status = STATUS_EVENTS
            exit_k = k
            break
        total_events += ev
        finite = True
        for i in range(d):
            if not math.isfinite(y[i]):
                finite = False
        if not finite:
            status = STATUS_NONFINITE
            exit_k = k
            break
    # ---- settling time and residual by the rig's rule (kernel_metrics; out[10:13] carry them in)
    x_final = x_hist[exit_k]
    tol = out[11]
    t_settle, resid, k0 = settle_residual(
        x_hist, wall_hist, exit_k, last_change, h, int(out[12]), tol, out[10]
    )
    w_m2 = wall_hist[exit_k - 1] if exit_k - 1 >= k0 else math.nan
    w_m1 = wall_hist[exit_k]
    # ---- closed-form free decay after an early exit
    if exit_k < nsteps and status == STATUS_OK:
        for i in range(n):
            env[i] = _envelope(y, n, omega, zeta, i)
            decay[i] = math.exp(-zeta[i] * omega[i] * h)
        for _k in range(exit_k + 1, nsteps + 1):
            ew = 0.0
            ep = 0.0
            for i in range(n):
                ew += env[i]
                ep += env[i] * smax[i]
                env[i] *= decay[i]
            if ew <= resid and ep <= peak:
                break
            # exact free decay of each mode over one grid step (STUCK propagator blocks)
            for i in range(n):
                a = y[2 + i]
                b = y[2 + n + i]
                y[2 + i] = phi[STUCK, 0, 2 + i, 2 + i] * a + phi[STUCK, 0, 2 + i, 2 + n + i] * b
                y[2 + n + i] = phi[STUCK, 0, 2 + n + i, 2 + i] * a + phi[STUCK, 0, 2 + n + i, 2 + n + i] * b
            w = 0.0
            for i in range(n):
                w += y[2 + i]
            if abs(w) > resid:
                resid = abs(w)
            if not math.isnan(w_m2):
                a = _vertex(w_m2, w_m1, w)
                if a > resid:
                    resid = a
            w_m2 = w_m1
            w_m1 = w
            peak = _node_peak(y, n, shapes, smax, peak)
    stuck_end = flags[0] == 1 or exit_k < nsteps
    t_final = nsteps * h
    v_rest = max(prm[P_VSTICK], 1e-6)  # metrics.rest_speed / MIN_REST_SPEED
    settled = settled_flag(int(out[12]), tol, out[10], x_final, y[1], stuck_end, t_settle, t_final, v_rest)
    if not use_samples and last_change > nsteps:
        settled = False  # the command was not complete by the end of the run
    peak = wall_peak(wall_hist, exit_k, peak, resid)
    out[0] = t_settle
    out[1] = resid
    out[2] = peak
    out[3] = x_final
    out[4] = 1.0 if settled else 0.0
    out[5] = sat_steps * h  # saturation time on the grid, s (none after an early exit: |V| is tiny)
    out[6] = status
    out[7] = exit_k * h
    out[8] = total_events
    out[9] = 1.0 if stuck_end else 0.0
    out[13] = min(last_change, nsteps) * h  # the move end, s


#: out[0:10] metrics, out[10:13] carry the target, settling band and rule in, out[13] the move end
N_OUT = 14
#: floats of a resume checkpoint beyond the state: the 4 flags, held voltage, peak, saturation steps,
#: events and the carried slope, then (its last float) the "saved" marker (:func:`_simulate_one`)
N_CK = 10
#: time steps (moves × steps per move) per compiled call of :func:`run_batch` (see the comment there)
CHUNK_STEPS = 2048 * 600


@njit(**_HOT)
def _last_change(samples):
    """First grid index from which ``samples`` stay at their final value (the move end)."""
    last = samples.size - 1
    fin = samples[last]
    while last > 0 and samples[last - 1] == fin:
        last -= 1
    return last


@njit(**_HOT)
def _shaped_samples(unit, idx, amp, out):
    """``out[k] = Σ_j amp[j]·unit[k − idx[j]]`` (unit = 0 before its start): a profile shaped by
    whole-sample delays, as :func:`~sloshshaper.shapers.shape_profile` streams it."""
    out[:] = 0.0
    n = out.size
    for j in range(idx.size):
        a = amp[j]
        if a != 0.0:
            d0 = idx[j]
            for k in range(d0, n):
                out[k] += a * unit[k - d0]


def _work_size(n):
    """Scratch floats per move of :func:`_simulate_one`: 2D + 6n with D ≤ 6 + 2n."""
    return 2 * (6 + 2 * n) + 6 * n


@njit(**_HOT)
def _same_head(a, b, k):
    """True when a[0..k] == b[0..k]."""
    for i in range(k + 1):
        if a[i] != b[i]:
            return False
    return True


@njit(**_HOT)
def _same_steps_before(cmd_idx, cmd_val, a, b, k):
    """True when candidates a and b have the same command steps (grid index and size) before step k."""
    for j in range(cmd_idx.shape[1]):
        ia = cmd_idx[a, j]
        ib = cmd_idx[b, j]
        if ia >= k and ib >= k:
            return True
        if ia != ib or cmd_val[a, j] != cmd_val[b, j]:
            return False
    return True


@njit(cache=True, error_model="numpy", parallel=True)
def _batch_kernel(
    kind, prms, phis, gs, omegas, zetas, gammas, coefs, shapes_all, smaxs, nmodes, kts, levels, nsteps,
    ctrl_every, tab, cmd_idx, cmd_val, unit, distance, band, rule, out, nblk,
):
    """:func:`_batch_block` for every block of the batch, one block per thread (numba's prange).

    ``nblk`` = the threads (numba.get_num_threads() in here would make the kernel uncacheable)."""
    nblk = min(cmd_idx.shape[0], nblk)
    for blk in prange(nblk):
        _batch_block(kind, prms, phis, gs, omegas, zetas, gammas, coefs, shapes_all, smaxs, nmodes, kts,
                     levels, nsteps, ctrl_every, tab, cmd_idx, cmd_val, unit, distance, band, rule, out,
                     blk, nblk)


@njit(cache=True, error_model="numpy")
def _batch_block(
    kind, prms, phis, gs, omegas, zetas, gammas, coefs, shapes_all, smaxs, nmodes, kts, levels, nsteps,
    ctrl_every, tab, cmd_idx, cmd_val, unit, distance, band, rule, out, blk, nblk,
):
    """The candidates of block ``blk`` of ``nblk``, a contiguous range of the batch; b runs with table
    tab[b]: its parameters, propagators, modes (the first nmodes[t] of the padded rows) and gain kts[t];
    so one call covers a batch mixing fills and gains. The block's work arrays are allocated once (not
    per move).

    Contiguous, not dealt round-robin: a candidate resumes from the state its predecessor in the block
    saved at that one's last command step, so neighbours in the sorted batch (a ZV grid's next t2, one
    grid step later) share the most. Dealt round-robin over 16 blocks, each t2 would resume from the one
    16 steps back: ~15 more of a move's ~325 steps (the kernel measured 2-4 % slower). The compiled
    module's threads take the blocks from a shared counter, which evens the load instead
    (:data:`BLOCKS_PER_THREAD`); numba's ``prange`` (:func:`_batch_kernel`, the JIT path) runs one
    block per thread."""
    nb = cmd_idx.shape[0]
    nmax = omegas.shape[1]
    empty1 = np.zeros(0)
    empty_i = np.zeros(0, dtype=np.int64)
    empty2 = np.zeros((0, 0))
    profile = unit.size > 0
    x_hist = np.empty(nsteps + 1)
    wall_hist = np.empty(nsteps + 1)
    samples = np.empty(nsteps + 1 if profile else 0)
    prev_samples = np.empty(nsteps + 1 if profile else 0)  # the last candidate's
    o = np.zeros(N_OUT)
    work = np.empty(2 * (6 + 2 * nmax) + 6 * nmax)  # _work_size(nmax)
    flags = np.zeros(4, dtype=np.int64)
    ck = np.empty(6 + 2 * nmax + N_CK)  # the last candidate's state at its last command step
    prev = -1  # that candidate, while ck and x_hist/wall_hist before that step are its own
    k_prev = 0
    # early exits on, as a plain bool: the literal True would make numba compile _simulate_one a second
    # time, beside run_single's (bool) instance
    early = nb > 0
    for b in range(blk * nb // nblk, (blk + 1) * nb // nblk):
        t = tab[b]
        n = nmodes[t]
        for j in range(N_OUT):
            o[j] = 0.0
        o[10] = distance
        o[11] = band
        o[12] = rule
        # Shared prefix: a candidate whose command before the last candidate's last step (or impulse)
        # K is that candidate's (a ZV grid's next t2 at the same A1; run_mixed sorts the batch so)
        # starts at K from the state saved there: until K both runs are the same arithmetic. Its own
        # move must not end before K (no early exit before it in either run). Saves ~t2 of each ~4 s
        # move on the thesis ZV grid, the same results bit for bit.
        kl = 0  # the last step's grid index, or the last impulse's delay
        for j in range(cmd_idx.shape[1]):
            if cmd_val[b, j] != 0.0 and cmd_idx[b, j] > kl:
                kl = cmd_idx[b, j]
        if profile:  # cmd_val holds the amplitudes: the command is the unit profile shaped by them
            _shaped_samples(unit, cmd_idx[b], cmd_val[b], samples)
            last = _last_change(samples)
            c_idx, c_val, c_samples = empty_i, empty1, samples
        else:
            last = kl
            c_idx, c_val, c_samples = cmd_idx[b], cmd_val[b], empty1
        # a profile's samples with the same earlier impulses agree up to K (unit[0] = 0): all that the
        # steps before K read
        same = prev >= 0 and tab[prev] == t and 0 < k_prev <= last and (
            _same_head(samples, prev_samples, k_prev) if profile
            else _same_steps_before(cmd_idx, cmd_val, prev, b, k_prev))
        start = k_prev if same else 0
        ck_at = kl if 0 < kl <= min(last, nsteps) else -1
        ck[ck.size - 1] = -1.0
        _simulate_one(
            kind, prms[t], kts[t], phis[t], gs[t], omegas[t, :n], zetas[t, :n], gammas[t, :n],
            coefs[t, :n], shapes_all[t, :n], smaxs[t, :n], levels, nsteps,
            ctrl_every, c_idx, c_val, c_samples, last, early,
            x_hist, wall_hist, empty1, empty1, empty1, empty2, o, work, flags, start, ck_at, ck,
        )
        # the state at K was saved if the run got there (one that stopped before did not)
        prev = b if ck_at >= 0 and ck[ck.size - 1] == ck_at else -1
        k_prev = ck_at
        if profile:
            samples, prev_samples = prev_samples, samples
        for j in range(N_OUT):
            out[b, j] = o[j]


@njit(cache=True, error_model="numpy")
def _gain_table(prm, omega, zeta, gamma, coef, kp, levels, phi, g, phi_out, g_out):
    """The tables of gain kp: phi/g with the LIN regime rebuilt (the others do not depend on it)."""
    phi_out[:] = phi
    g_out[:] = g
    _fill_regime(LIN, prm, omega, zeta, gamma, coef, kp, levels, phi_out, g_out)


#: at most this many tables (fills × gains) per kernel call; more are run in groups (memory: a
#: table is R·(levels+1+N_PROBES)·D² floats, ~0.25 MB for 10 modes)
MAX_TABLES = 64


def _check_levels(phi, g, levels):
    """Raise unless ``phi`` and ``g`` have the levels 0..``levels`` and the probe levels
    (:func:`build_tables`), with ``levels`` ≥ SUB_NEAR: the compiled kernel does not check its indices,
    so a table built for other levels would be read past, and below SUB_NEAR there are no probe rows."""
    want = int(levels) + 1 + N_PROBES
    if (int(levels) < SUB_NEAR or np.ndim(phi) != 4 or np.ndim(g) != 3 or np.shape(phi)[1] != want
            or np.shape(g)[:2] != np.shape(phi)[:2]):
        raise ValueError(f"propagator tables of shapes {np.shape(phi)}, {np.shape(g)} are not those of "
                         f"build_tables(..., levels={int(levels)}): expected (R, {want}, D, D) and "
                         f"(R, {want}, k·D) with levels >= {SUB_NEAR}")


def run_batch(kind, prm, phi, g, omega, zeta, gamma, coef, shapes, levels, nsteps, ctrl_every,
              cmd_idx, cmd_val, kps, distance, band=None, rule=RULE_FRACTION, unit=None):
    """Metrics of B moves (rows of cmd_idx/cmd_val); returns the (B, N_OUT) output array.

    Parameters
    ----------
    kind : int
        KIND_CLOSED, KIND_DISCRETE, KIND_OPEN, KIND_SERVO or KIND_IDEAL.
    prm : (N_PARAMS,) array
        The parameter vector (P_C1 ... P_H).
    phi, g : arrays
        The tables of :func:`build_tables`.
    omega, zeta, gamma, coef : (n,) arrays
        Modal frequencies, rad/s, damping ratios, wall participations and force coefficients, N/m.
    shapes : (n, nodes) array
        Mode shapes at the surface nodes.
    levels : int
        Dyadic sub-step levels of the tables.
    nsteps, ctrl_every : int
        Steps of the run; steps between discrete controller updates.
    cmd_idx, cmd_val : (B, K) arrays
        Grid indices and sizes, m, of each candidate's command steps; with ``unit``, the grid
        delays and amplitudes of each candidate's impulses.
    kps : (B,) array
        Controller gain per candidate, V/m.
    distance : float
        The move distance (the target), m.
    band : float, optional
        The settling band, m (default: 2 % of the distance, the thesis's).
    rule : int
        ``kernel_metrics.RULE_FRACTION`` (thesis) or ``RULE_TOLERANCE``.
    unit : (nsteps + 1,) array, optional
        The unshaped profile on the grid, relative to its start (held at its end): each
        candidate's command is then ``Σ_j cmd_val[b, j]·unit[k − cmd_idx[b, j]]``,
        synthesized inside the compiled loop.

    Returns
    -------
    numpy.ndarray
        (B, N_OUT): settling time, residual, peak, final position, settled, saturation time,
        status, exit time, events, stuck, then the inputs target, band, rule, and the move end, s.
    """
    system = (prm, phi, g, omega, zeta, gamma, coef, shapes)
    return run_mixed(kind, [system], levels, nsteps, ctrl_every, np.zeros(len(kps), dtype=np.int64),
                     cmd_idx, cmd_val, kps, distance, band=band, rule=rule, unit=unit)


def run_mixed(kind, systems, levels, nsteps, ctrl_every, sys_idx, cmd_idx, cmd_val, kps, distance,
              band=None, rule=RULE_FRACTION, unit=None):
    """:func:`run_batch` for a batch mixing systems (fills, axis parameters) and gains, in one call.

    Parameters
    ----------
    kind : int
        The engine kind, one for the whole batch.
    systems : sequence of tuple
        ``(prm, phi, g, omega, zeta, gamma, coef, shapes)`` per system, as :func:`run_batch` takes
        them (one step ``prm[P_H]`` and one axis model for all).
    levels, nsteps, ctrl_every : int
        As :func:`run_batch`.
    sys_idx : (B,) int array
        The system of each candidate (an index into ``systems``).
    cmd_idx, cmd_val, kps, distance, band, rule, unit
        As :func:`run_batch`.

    Returns
    -------
    numpy.ndarray
        (B, N_OUT), as :func:`run_batch`; each candidate's row equals the one :func:`run_batch`
        gives with its own system (bit for bit).
    """
    for system in systems:
        _check_levels(system[1], system[2], levels)
    cmd_idx = np.ascontiguousarray(cmd_idx, dtype=np.int64)
    cmd_val = np.ascontiguousarray(cmd_val, dtype=np.float64)
    kps = np.ascontiguousarray(kps, dtype=np.float64)
    sys_idx = np.asarray(sys_idx, dtype=np.int64)
    nb = cmd_idx.shape[0]
    out = np.zeros((nb, N_OUT))
    band = 0.02 * abs(float(distance)) if band is None else float(band)
    unit = np.zeros(0) if unit is None else np.ascontiguousarray(unit, dtype=np.float64)
    # the tables: one per distinct (system, gain); a gain other than the system's own rebuilds LIN only
    if nb and np.all(sys_idx == sys_idx[0]) and np.all(kps == kps[0]):  # one (np.unique: ~1 ms per 4 000)
        pairs, tab = np.array([[float(sys_idx[0]), kps[0]]]), np.zeros(nb, dtype=np.int64)
    else:
        pairs, tab = np.unique(np.stack([sys_idx.astype(np.float64), kps], axis=1), axis=0,
                               return_inverse=True)
        tab = np.ascontiguousarray(tab.ravel(), dtype=np.int64)
    for t0 in range(0, pairs.shape[0], MAX_TABLES):
        group = pairs[t0:t0 + MAX_TABLES]
        sel = np.flatnonzero((tab >= t0) & (tab < t0 + group.shape[0]))
        sel = sel[_prefix_order(tab[sel], cmd_idx[sel], cmd_val[sel])]  # the same first steps together
        stack = _stack_tables(systems, group, levels)
        _launch(kind, stack, levels, nsteps, ctrl_every, tab[sel] - t0, cmd_idx[sel], cmd_val[sel], unit,
                float(distance), band, int(rule), out, sel)
    return out


def _prefix_order(tab, cmd_idx, cmd_val):
    """The candidates sorted by table, then by their command steps (index, size) in order: a
    candidate then mostly follows one with the same first steps, whose run it resumes
    (:func:`_batch_block`; each row of the result is the same in any order)."""
    keys = []
    for j in range(cmd_idx.shape[1] - 1, -1, -1):
        keys += [cmd_val[:, j], cmd_idx[:, j]]
    return np.lexsort([*keys, tab])


def _stack_tables(systems, group, levels):
    """The padded (T, ...) arrays of the kernel for the (system, gain) pairs of ``group`` (tables of
    ``levels``, checked by :func:`run_mixed`)."""
    nt = group.shape[0]
    chosen = [systems[int(s)] for s in group[:, 0]]
    nmax = max(int(np.asarray(c[3]).size) for c in chosen)
    mmax = max(int(np.asarray(c[7]).shape[1]) for c in chosen)
    ph0, g0 = np.asarray(chosen[0][1]), np.asarray(chosen[0][2])
    dmax = ph0.shape[2] - 2 * np.asarray(chosen[0][3]).size + 2 * nmax
    ncol = g0.shape[2] // ph0.shape[2]
    prms = np.zeros((nt, np.asarray(chosen[0][0]).size))
    phis = np.zeros((nt, ph0.shape[0], ph0.shape[1], dmax, dmax))
    gs = np.zeros((nt, g0.shape[0], g0.shape[1], ncol * dmax))
    modal = np.zeros((4, nt, nmax))  # omega, zeta, gamma, coef (padding never read: n = nmodes[t])
    modal[0] = 1.0
    shapes = np.zeros((nt, nmax, mmax))  # zero columns add nothing to a node's maximum
    smax = np.zeros((nt, nmax))
    nmodes = np.zeros(nt, dtype=np.int64)
    kts = np.ascontiguousarray(group[:, 1])
    for t, (prm, phi, g, omega, zeta, gamma, coef, sh) in enumerate(chosen):
        n = np.asarray(omega).size
        d = np.asarray(phi).shape[2]
        prms[t] = prm
        if kts[t] != prm[P_KP]:
            prm_c, phi_c, g_c, om, ze, ga, co = (np.ascontiguousarray(a, dtype=np.float64)
                                                 for a in (prm, phi, g, omega, zeta, gamma, coef))
            phi_k, g_k = np.empty(phi_c.shape), np.empty(g_c.shape)
            _gain_table(prm_c, om, ze, ga, co, float(kts[t]), int(levels), phi_c, g_c, phi_k, g_k)
            phi, g = phi_k, g_k
        phis[t, :, :, :d, :d] = phi
        gs[t, :, :, :ncol * d] = g  # input column c at [c·D, (c+1)·D) of this system's own D
        for row, a in enumerate((omega, zeta, gamma, coef)):
            modal[row, t, :n] = a
        sh = np.asarray(sh)
        shapes[t, :n, :sh.shape[1]] = sh
        smax[t, :n] = np.abs(sh).max(axis=1) if sh.size else 0.0
        nmodes[t] = n
    return prms, phis, gs, modal, shapes, smax, nmodes, kts


def _launch(kind, stack, levels, nsteps, ctrl_every, tab, cmd_idx, cmd_val, unit, distance, band, rule, out,
            rows):
    """The kernel over the candidates ``rows`` of ``out`` (their tables ``tab`` in ``stack``)."""
    prms, phis, gs, modal, shapes, smax, nmodes, kts = stack
    part = np.zeros((rows.size, N_OUT))
    # A compiled call cannot be interrupted: Python runs a signal handler only between
    # bytecodes. Cutting a large batch into chunks of about CHUNK_STEPS time steps (~0.2-0.3 s
    # on this machine; 2048 moves of 6 s, fewer of longer moves, at least 4 to keep both
    # threads busy) lets SIGINT/SIGTERM end a long design or sweep within a second; every
    # candidate is independent, so the results are the same bit for bit.
    chunk = max(4, CHUNK_STEPS // max(int(nsteps), 1))
    # numba's workqueue needs its launches serialized; the compiled module's blocks do not
    with _LAUNCH if _AOT is None else contextlib.nullcontext():
        threads = 1 if rows.size * int(nsteps) < SERIAL_STEPS else backend.get_threads()
        for lo in range(0, rows.size, chunk):
            hi = lo + chunk
            args = (kind, prms, phis, gs, modal[0], modal[1], modal[2], modal[3], shapes, smax, nmodes, kts,
                    levels, nsteps, ctrl_every, tab[lo:hi], cmd_idx[lo:hi], cmd_val[lo:hi], unit, distance,
                    band, rule, part[lo:hi])
            if _AOT is None:
                _jit_blocks(args, threads)
            else:
                _aot_blocks(args, threads, min(hi, rows.size) - lo, int(nsteps))
    out[rows] = part


def _jit_blocks(args, threads):
    """The kernel's blocks on numba's threads (``threads`` of them for this call)."""
    import numba

    before = numba.get_num_threads()
    numba.set_num_threads(threads)
    try:
        _batch_kernel(*args, threads)
    finally:
        numba.set_num_threads(before)


_POOL = []  # the worker threads of the compiled module's blocks (one pool, started on first use)
_POOL_LOCK = threading.Lock()


def _after_fork_in_child():
    """A forked child has none of its parent's threads: a new pool and launch lock on first use."""
    global _LAUNCH, _POOL_LOCK
    _POOL.clear()
    _LAUNCH, _POOL_LOCK = threading.Lock(), threading.Lock()


os.register_at_fork(after_in_child=_after_fork_in_child)

#: blocks per thread with the compiled module (the threads take the next block as they finish one).
#: Eight: beside one busy process, our two threads and the competitor share two CPUs, and the thread
#: that shares its CPU runs at about half speed; with one block each, the call waits for that thread's
#: half, with eight each the other thread takes over its blocks. bench/design.py (quiet and loaded runs
#: alternating, best of 8, against one block per thread in the same run, seven runs): design zv at
#: h = 4 cm beside one busy process 1.34-1.44x its quiet time against 1.48-1.71x (two runs of a later
#: stop: 1.62, 1.67x against 1.59, 1.63x, no gain there); quiet and beside two busy processes the same
#: within the noise. The blocks are contiguous (_batch_block), so the smaller blocks lose no shared
#: prefix.
BLOCKS_PER_THREAD = 8
#: ... and fewer when a block would hold fewer grid steps than this (64 moves of 600 steps; at least
#: one block per thread): each block costs its threads a GIL hand-off, and a thread descheduled while
#: holding the GIL stalls the other for a time slice. A GA generation (~180 moves of 600 steps) stays
#: at one block per thread: eight gained nothing there beside one busy process, and beside two their
#: medians were slower in four of five runs of bench/design.py (1.74-2.11x the quiet time against
#: 1.46-1.85x).
BLOCK_MIN_STEPS = 64 * 600


def _pool():
    with _POOL_LOCK:
        if not _POOL:
            from concurrent.futures import ThreadPoolExecutor

            _POOL.append(ThreadPoolExecutor(max_workers=max(1, backend.max_threads() - 1),
                                            thread_name_prefix="sloshshaper-engine"))
        return _POOL[0]


def _aot_blocks(args, threads, nb, nsteps):
    """The compiled module's blocks of ``nb`` moves of ``nsteps`` grid steps (``args``, as
    :func:`_launch` packs them) on ``threads`` threads: this one and ``threads - 1`` pool threads.

    Its functions release the GIL; a thread waits on a future, not at a spinning barrier, and
    takes the next block from a shared counter, so under load a descheduled thread costs only
    its own share (issue 18). On an interrupt (SIGINT raises between two of this thread's
    blocks) the pool threads finish the block they are in and take no other."""
    if threads <= 1 or nb <= 1:
        _AOT.batch_block(*args, 0, 1)
        return
    import itertools
    from concurrent.futures import wait

    # a multiple of the threads (3 blocks on 2 threads would leave one thread 2/3 of the work)
    per_thread = min(BLOCKS_PER_THREAD, nb * nsteps // (threads * BLOCK_MIN_STEPS))
    nblk = min(nb, threads * max(1, per_thread))
    counter = itertools.count()  # next() on it is atomic under the GIL: each block is taken once
    stop = []

    def work():
        blk = next(counter)
        while blk < nblk and not stop:
            _AOT.batch_block(*args, blk, nblk)
            blk = next(counter)

    futures = [_pool().submit(work) for _ in range(threads - 1)]
    try:
        work()
    finally:
        stop.append(True)
        wait(futures)
    for f in futures:
        f.result()  # a pool thread's error, raised here


def run_single(kind, prm, phi, g, omega, zeta, gamma, coef, shapes, levels, nsteps, ctrl_every,
               cmd_idx, cmd_val, cmd_samples, distance, keep_nodes, early_exit=False, band=None,
               rule=RULE_FRACTION):
    """One move with time series; returns (out, x, v, c, volt, wall, nodes).

    Parameters
    ----------
    kind : int
        KIND_CLOSED, KIND_DISCRETE, KIND_OPEN, KIND_SERVO or KIND_IDEAL.
    prm : (N_PARAMS,) array
        The parameter vector (P_C1 ... P_H).
    phi, g : arrays
        The tables of :func:`build_tables`.
    omega, zeta, gamma, coef : (n,) arrays
        Modal frequencies, rad/s, damping ratios, wall participations and force coefficients, N/m.
    shapes : (n, nodes) array
        Mode shapes at the surface nodes.
    levels : int
        Dyadic sub-step levels of the tables.
    nsteps, ctrl_every : int
        Steps of the run; steps between discrete controller updates.
    cmd_idx, cmd_val : arrays
        Grid indices and sizes of the command steps (empty with samples).
    cmd_samples : array
        The input channel on the grid (empty for steps).
    distance : float
        The move distance (the target), m.
    keep_nodes : bool
        Record every surface node.
    early_exit : bool
        Stop integrating once the cart is stuck for good.
    band : float, optional
        The settling band, m (default: 2 % of the distance, the thesis's).
    rule : int
        ``kernel_metrics.RULE_FRACTION`` (thesis) or ``RULE_TOLERANCE``.

    Returns
    -------
    tuple of numpy.ndarray
        ``out`` (N_OUT,) as :func:`run_batch`, then the series x, v, c, voltage, wall, nodes.
    """
    # C-contiguous float64 at this boundary: the compiled module's wrappers check neither layout nor dtype
    _check_levels(phi, g, levels)
    prm, phi, g, omega, zeta, gamma, coef = (np.ascontiguousarray(a, dtype=np.float64)
                                             for a in (prm, phi, g, omega, zeta, gamma, coef))
    shapes = np.ascontiguousarray(shapes, dtype=np.float64)
    smax = np.abs(shapes).max(axis=1) if shapes.size else np.zeros(omega.size)
    m = shapes.shape[1]
    x = np.zeros(nsteps + 1)
    wall = np.zeros(nsteps + 1)
    v = np.zeros(nsteps + 1)
    c = np.zeros(nsteps + 1)
    volt = np.zeros(nsteps + 1)
    nodes = np.zeros((nsteps + 1, m)) if keep_nodes else np.zeros((0, 0))
    out = np.zeros(N_OUT)
    out[10] = distance
    out[11] = 0.02 * abs(float(distance)) if band is None else float(band)
    out[12] = rule
    cmd_samples = np.ascontiguousarray(cmd_samples, dtype=np.float64)
    cmd_idx = np.ascontiguousarray(cmd_idx, dtype=np.int64)
    cmd_val = np.ascontiguousarray(cmd_val, dtype=np.float64)
    if cmd_samples.size:  # the move ends when the samples reach their final value
        last = int(_last_change(cmd_samples))
    else:
        last = int(cmd_idx[cmd_val != 0.0].max()) if np.any(cmd_val != 0.0) else 0
    _simulate_one(
        int(kind), prm, float(prm[P_KP]), phi, g, omega, zeta, gamma, coef, shapes, smax,
        int(levels), int(nsteps), int(ctrl_every), cmd_idx, cmd_val, cmd_samples,
        last, bool(early_exit), x, wall, v, c, volt, nodes, out, np.zeros(_work_size(omega.size)),
        np.zeros(4, dtype=np.int64), 0, -1, np.zeros(phi.shape[2] + N_CK),
    )
    return out, x, v, c, volt, wall, nodes


_AOT = backend.aot_module()
if _AOT is not None:  # the same functions compiled ahead of time (backend's docstring); the batch: _launch
    _build_tables = _AOT.build_tables
    _gain_table = _AOT.gain_table
    _simulate_one = _AOT.simulate_one
    _last_change = _AOT.last_change
