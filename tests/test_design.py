"""Design machinery on an independent problem: the linear second-order model (thesis eq. 1-5).

On :class:`LinearPlant` the residual of a shaped move is the closed-form eq. 1-5, so the
optimum of every driver must be the closed-form ZV / ZVD of Singer & Seering (1990)
(thesis eq. 1-9, 1-10). These tests exercise the real drivers, problem and objectives;
only the plant differs from the coupled rig (tests/test_design_rig.py).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sloshshaper import SloshshaperError
from sloshshaper.design import (
    BAND_WEIGHTS,
    DesignProblem,
    LinearPlant,
    Objective,
    build_problem,
    design,
    grid_axes,
)
from sloshshaper.shapers import Shaper, residual_vibration, zv, zvd

F40 = LinearPlant().frequency_hz(0.04)  # analytic first mode at 4 cm: 2.5762 Hz (thesis table 2-1)
ZV_WINDOW = (0.05, 0.40)  # holds T_d/2 = 0.194 s but not the next ZV solution 3 T_d/2


class CountingPlant:
    """A LinearPlant that counts its batched calls (to check populations are not split)."""

    def __init__(self, inner: LinearPlant) -> None:
        self.inner = inner
        self.calls: list[int] = []
        self.label = "counting"

    def __getattr__(self, name):
        return getattr(self.inner, name)

    def run_batch(self, amplitudes, times, fills_m, kp, duration_s):
        self.calls.append(int(amplitudes.shape[0]))
        return self.inner.run_batch(amplitudes, times, fills_m, kp, duration_s)


def test_linear_plant_frequency_matches_analytic():
    # thesis table 2-1 analytic column: 2.5762 Hz at L = 0.1 m, h = 0.04 m
    assert F40 == pytest.approx(2.5762, abs=1e-4)


@settings(max_examples=40, deadline=None)
@given(
    a=st.lists(st.floats(0.05, 1.0), min_size=1, max_size=4),
    dt=st.lists(st.floats(0.01, 0.5), min_size=3, max_size=3),
    zeta=st.floats(0.0, 0.2),
    fill=st.floats(0.01, 0.07),
)
def test_linear_plant_residual_is_eq_1_5(a, dt, zeta, fill):
    """The plant's batched residual equals the shaper library's residual_vibration (eq. 1-5)."""
    amps = np.array(a) / np.sum(a)
    times = np.concatenate([[0.0], np.cumsum(dt)[: amps.size - 1]])
    plant = LinearPlant(zeta=zeta)
    out = plant.run_batch(amps[None, :], times[None, :], np.array([fill]), None, 6.0)
    v = residual_vibration(Shaper(amps, times), plant.frequency_hz(fill), zeta)
    assert out["residual_slosh_m"][0] == pytest.approx(plant.amplitude_m * v, rel=1e-9, abs=1e-15)
    assert out["settling_time_s"][0] == pytest.approx(plant.move_time_s + times[-1])
    assert out["peak_slosh_m"][0] >= out["residual_slosh_m"][0]


@pytest.mark.parametrize("zeta", [0.0, 0.02, 0.1])
def test_grid_finds_closed_form_zv(zeta):
    plant = LinearPlant(zeta=zeta, time_resolution_s=0.001)
    r = design(plant, "zv", time_bounds_s=(0.1, 0.3), grid_steps=(0.005, 0.001), robustness_points=0)
    ref = zv(F40, zeta)  # Singer & Seering 1990; thesis eq. 1-9, 1-10
    assert r.shaper.times_s[1] == pytest.approx(ref.times_s[1], abs=0.001)
    assert r.shaper.amplitudes[0] == pytest.approx(ref.amplitudes[0], abs=0.0026)
    assert r.residual_ratio < 0.01
    assert r.surface is not None and r.surface.residual_m.shape == (201, 101)
    # the settling-time increase is the shaper's length on an ideal cart
    assert r.settling_increase_s == pytest.approx(r.shaper.duration)


@pytest.mark.parametrize("method", ["ga", "de"])
def test_ga_and_de_find_closed_form_zv(method):
    plant = LinearPlant(zeta=0.02)  # continuous times
    r = design(plant, "zv", method=method, time_bounds_s=ZV_WINDOW, seed=3, robustness_points=0)
    ref = zv(F40, 0.02)
    assert r.shaper.times_s[1] == pytest.approx(ref.times_s[1], abs=0.002)
    assert r.shaper.amplitudes[0] == pytest.approx(ref.amplitudes[0], abs=0.02)
    assert r.residual_ratio < 0.01
    assert len(r.history) == 20  # one row per generation (thesis appendix B: 20 generations)


def test_de_polish_finds_closed_form_zvd():
    """Minimax residual over a ±10 % fill band within one damped period is the ZVD shape."""
    plant = LinearPlant(zeta=0.02)
    r = design(
        plant,
        "zvd",
        method="de",
        fill_range_m=(0.036, 0.044),
        weights=(0, 1, 0, 0),
        time_bounds_s=ZV_WINDOW,
        seed=1,
        generations=60,
        polish=True,
        robustness_points=0,
    )
    ref = zvd(F40, 0.02)  # Singer & Seering 1990
    np.testing.assert_allclose(r.shaper.times_s, ref.times_s, atol=0.004)
    np.testing.assert_allclose(r.shaper.amplitudes, ref.amplitudes, atol=0.01)


def test_ga_is_deterministic_for_a_seed():
    plant = LinearPlant(zeta=0.02, time_resolution_s=0.01)
    kw = dict(method="ga", time_bounds_s=(0.05, 0.8), robustness_points=0, generations=8)
    a = design(plant, "zvd", seed=7, **kw)
    b = design(plant, "zvd", seed=7, **kw)
    c = design(plant, "zvd", seed=8, **kw)
    assert a.shaper == b.shaper and a.objective == b.objective
    assert [h["best_objective"] for h in a.history] == [h["best_objective"] for h in b.history]
    assert not (c.shaper == a.shaper and c.history == a.history)


def test_ga_finds_the_enumeration_optimum_on_zv():
    plant = LinearPlant(zeta=0.02, time_resolution_s=0.01)
    g = design(plant, "zv", method="grid", robustness_points=0, time_bounds_s=(0.05, 0.8))
    ga = design(plant, "zv", method="ga", robustness_points=0, time_bounds_s=(0.05, 0.8), seed=0)
    assert ga.shaper.times_s[1] == pytest.approx(g.shaper.times_s[1], abs=1e-9)
    assert ga.objective <= g.objective * 1.02 + 1e-9


def test_one_plant_call_per_population():
    plant = CountingPlant(LinearPlant(time_resolution_s=0.01))
    prob = build_problem(plant, "zvd", time_bounds_s=(0.05, 0.8))
    assert plant.calls == [3]  # unshaped reference at the three eq. 4-4 heights
    plant.calls.clear()
    r = design(plant, "zvd", method="ga", problem=prob, generations=5, robustness_points=0)
    # 5 generations + the final re-evaluation of the best point; each a whole population × 3 heights
    assert len(plant.calls) == 6
    assert all(c % 3 == 0 and c > 3 for c in plant.calls[:-1])
    assert r.evaluations == sum(plant.calls) + 3


def test_unshaped_candidate_scores_sum_of_weights():
    """Eq. 4-4 at the unshaped move: every ratio is 1 and ΔT_s = 0, so J = k1 + k2 + k3."""
    plant = LinearPlant(time_resolution_s=0.01)
    p = DesignProblem(
        plant, fill_m=0.05, n_impulses=3, objective=Objective.zvd(), amplitude_bounds=(0.0, 1.0)
    )
    ev = p.evaluate(np.array([[1.0, 0.0, 0.3, 0.6]]))
    assert ev.objective[0] == pytest.approx(3 + 2 + 2)
    assert sum(w * v[0] for w, v in ev.terms.values()) == pytest.approx(ev.objective[0])
    d = ev.to_dict()
    assert d["residual_slosh_m"].shape == (1, 3) and d["term_settling_increase_ratio"][0] == 0.0
    np.testing.assert_allclose(p.heights_m, [0.05, 0.0375, 0.025])


def test_peak_limit_is_a_penalty_and_says_when_infeasible():
    plant = LinearPlant(time_resolution_s=0.01)
    r = design(plant, "dl", peak_limit_m=1e-5, time_bounds_s=(0.05, 0.8), generations=5, robustness_points=0)
    assert not r.feasible
    assert "could not meet" in r.message and "best peak reached" in r.message
    assert r.terms["constraint_penalty"]["contribution"] > 0
    ok = design(
        plant, "dl", peak_limit_m=0.009, time_bounds_s=(0.05, 0.8), generations=10, robustness_points=0
    )
    assert ok.feasible and max(m["peak_slosh_m"] for m in ok.metrics_by_height) <= 0.009


def test_peak_limit_scope_design_fill_or_every_fill():
    # peak (P=2 candidates, H=3 fills; column 0 is the design fill)
    m = {
        "peak_slosh_m": np.array([[0.010, 0.020, 0.012], [0.016, 0.011, 0.009]]),
        "spill": np.array([[False, False, False], [False, True, False]]),
        "settled": np.ones((2, 3), dtype=bool),
    }
    design_only = Objective.dl(peak_limit_m=0.015).violations(m)
    np.testing.assert_allclose(design_only["peak_excess_m"], [-0.005, 0.001])
    every = Objective.dl(peak_limit_m=0.015, peak_scope="all").violations(m)
    np.testing.assert_allclose(every["peak_excess_m"], [0.005, 0.001])
    # spill counts at every fill whatever the scope
    np.testing.assert_array_equal(design_only["spill"], [0.0, 1.0])
    with pytest.raises(SloshshaperError, match="peak scope"):
        Objective.dl(peak_scope="worst")


def test_nsga2_front_is_nondominated_and_feasible():
    plant = LinearPlant(time_resolution_s=0.01)
    r = design(
        plant,
        "dl",
        method="nsga2",
        peak_limit_m=0.008,
        time_bounds_s=(0.05, 0.8),
        generations=10,
        robustness_points=0,
    )
    front = r.pareto
    assert front.feasible and len(front) >= 3
    assert front.names == ("residual_slosh_m", "settling_increase_s", "worst_residual_m", "peak_slosh_m")
    assert np.all(front.peak_slosh_m <= 0.008 + 1e-12)
    F = front.F
    for i in range(len(F)):
        dominated = np.all(F <= F[i], axis=1) & np.any(F < F[i], axis=1)
        assert not dominated.any()


@settings(max_examples=50, deadline=None)
@given(
    x=st.lists(st.floats(0.0, 1.0), min_size=4, max_size=4),
    neg=st.booleans(),
)
def test_decode_gives_valid_shapers(x, neg):
    plant = LinearPlant(time_resolution_s=0.01)
    p = DesignProblem(
        plant,
        n_impulses=3,
        allow_negative=neg,
        time_bounds_s=(0.0, 1.0),
        amplitude_bounds=(-1.0, 1.0) if neg else (0.0, 1.0),
    )
    X = np.array([x])
    a, t, _ = p.decode(X)
    assert a.sum() == pytest.approx(1.0)
    assert np.all(np.diff(t) >= 0) and t[0, 0] == 0.0
    np.testing.assert_allclose(t, np.round(t / 0.01) * 0.01, atol=1e-12)
    if not neg:
        assert np.all(a >= -1e-12)
    s = p.shaper(X[0])
    assert s.amplitudes.sum() == pytest.approx(1.0)


@settings(max_examples=100, deadline=None)
@given(
    n=st.integers(3, 5),
    data=st.data(),
)
def test_stick_breaking_decode_covers_the_simplex_without_a_flat_face(n, data):
    """x ∈ [0, 1]^{n−1} → A ≥ 0, Σ A = 1, and A_n > 0 whenever every x_i < 1 (problem.py docstring)."""
    x = data.draw(st.lists(st.floats(0.0, 1.0), min_size=n - 1, max_size=n - 1))
    plant = LinearPlant(time_resolution_s=0.01)
    p = DesignProblem(plant, n_impulses=n, time_bounds_s=(0.0, 1.0))
    times = 0.1 * np.arange(1, n)  # distinct, increasing, on the grid: decode keeps them
    X = np.array([[*x, *times]])
    a, t, _ = p.decode(X)
    assert np.all(a >= 0.0) and a.sum() == pytest.approx(1.0, abs=1e-12)
    if all(v < 1.0 for v in x):
        assert a[0, -1] > 0.0  # the last amplitude vanishes only on the faces x_i = 1
    # encode inverts decode: the shaper always round-trips; the box point does where it is
    # well conditioned (x_i = A_i / (1 - ΣA_<i) divides by the remaining stick, so next to the
    # faces x_i -> 1 a rounding of 1e-16 in A becomes 1e-16 / stick in x)
    x_back = p.encode(a[0], t[0])
    a2, t2, _ = p.decode(np.atleast_2d(x_back))
    np.testing.assert_allclose(a2, a, atol=1e-12)
    np.testing.assert_array_equal(t2, t)
    if all(1e-6 < v <= 0.9 for v in x):
        np.testing.assert_allclose(x_back, X[0], atol=1e-9)


def test_variable_names_say_what_the_entries_are():
    plant = LinearPlant(time_resolution_s=0.01)
    zvp = DesignProblem(plant, time_bounds_s=(0.05, 0.4))
    assert zvp.variable_names == ("A1", "t2") and zvp.variable_kinds == ("amplitude", "time")
    p = DesignProblem(plant, n_impulses=3, time_bounds_s=(0.0, 1.0))
    assert p.variable_names == ("A1", "f2", "t2", "t3")
    assert p.variable_kinds == ("amplitude", "amplitude", "time", "time")
    # f2 is the share of what A1 left: A1 = 0.2, f2 = 0.5 -> A2 = 0.4, A3 = 0.4
    a, _, _ = p.decode(np.array([[0.2, 0.5, 0.3, 0.6]]))
    np.testing.assert_allclose(a[0], [0.2, 0.4, 0.4], atol=1e-12)
    signed = DesignProblem(plant, n_impulses=3, allow_negative=True, time_bounds_s=(0.0, 1.0))
    assert signed.variable_names == ("A1", "A2", "t2", "t3")  # signed entries are the amplitudes
    a, _, _ = signed.decode(np.array([[0.2, 0.5, 0.3, 0.6]]))
    np.testing.assert_allclose(a[0], [0.2, 0.5, 0.3], atol=1e-12)


def test_encode_rejects_what_is_not_a_shaper_of_the_problem():
    p = DesignProblem(LinearPlant(time_resolution_s=0.01), n_impulses=3, time_bounds_s=(0.05, 1.0))
    with pytest.raises(SloshshaperError, match="sum to 1"):
        p.encode([0.5, 0.5, 0.5], [0.0, 0.2, 0.4])
    with pytest.raises(SloshshaperError, match=">= 0"):
        p.encode([1.5, -0.5, 0.0], [0.0, 0.2, 0.4])
    with pytest.raises(SloshshaperError, match="outside the design bounds in t3"):
        p.encode([0.2, 0.2, 0.6], [0.0, 0.2, 2.0])
    with pytest.raises(SloshshaperError, match=r"amplitude bounds reach 1\.5 > 1"):
        DesignProblem(LinearPlant(), n_impulses=3, amplitude_bounds=(0.0, 1.5))


def test_band_worst_term_is_the_absolute_worst_residual():
    """The band's worst term orders candidates by their worst residual in metres, not by the worst
    of per-fill ratios: a fill whose unshaped move sloshes more must not hide a larger residual."""
    obj = Objective.band(0.08, 0.12, band_points=7)
    h = obj.heights(0.12)
    ru = np.where(h < 0.1, 143e-3, 95e-3)  # unshaped, m (belt-servo: 143 mm at 0.08 m, 95 at 0.12)
    a = np.full(h.size, 10e-3)
    a[np.argmin(h)] = 14e-3  # 14 mm at 0.08 m: ratio 0.098 there
    b = np.full(h.size, 12e-3)  # 12 mm everywhere: ratio 0.126 at 0.12 m
    ones = np.ones((2, h.size))
    metrics = {"residual_slosh_m": np.vstack([a, b]), "settling_time_s": ones, "peak_slosh_m": ones * 0.05,
               "spill": ones < 0, "settled": ones > 0}
    unshaped = {"residual_slosh_m": ru, "settling_time_s": np.ones(h.size)}
    _J, terms, _f = obj.terms(metrics, unshaped, h)
    worst = terms["worst_residual_band_ratio"][1]
    assert worst.tolist() == pytest.approx([14e-3 / ru.max(), 12e-3 / ru.max()])
    assert worst[1] < worst[0]  # b is the better band design, though a's largest per-fill ratio is lower
    assert np.max(a / ru) < np.max(b / ru)
    mean = terms["mean_residual_band_ratio"][1]
    assert mean.tolist() == pytest.approx([a.mean() / ru.mean(), b.mean() / ru.mean()])


@pytest.mark.parametrize("kind", ["zv", "zvd", "dl", "custom"])
def test_band_default_weights_are_one_constant(kind):
    """Objective.band and build_problem(fill_range_m=...) share BAND_WEIGHTS = (1, 2, 1, 0.5)."""
    assert BAND_WEIGHTS == (1.0, 2.0, 1.0, 0.5)  # objectives.py: the documented band default
    assert Objective.band(0.03, 0.05).weights == BAND_WEIGHTS
    p = build_problem(LinearPlant(), kind, fill_m=0.05, fill_range_m=(0.03, 0.05), time_bounds_s=(0.05, 0.8))
    assert p.objective.mode == "band" and p.objective.weights == BAND_WEIGHTS
    explicit = build_problem(
        LinearPlant(), kind, fill_m=0.05, fill_range_m=(0.03, 0.05), weights=(1, 0, 0, 0),
        time_bounds_s=(0.05, 0.8),
    )
    assert explicit.objective.weights == (1.0, 0.0, 0.0, 0.0)


def test_grid_axes_are_the_thesis_grid():
    plant = LinearPlant(time_resolution_s=0.01, move_time_s=1.24)
    p = DesignProblem(plant, time_bounds_s=(0.2, 1.24))
    a, t = grid_axes(p)
    # thesis §4.3: A1 0.25..0.75 step 0.015 (34 values) × t2 0.2..1.24 s step 0.01 (105 values) = 3570
    assert a.size == 34 and t.size == 105 and a.size * t.size == 3570
    assert a[0] == 0.25 and t[0] == 0.2 and t[-1] == pytest.approx(1.24)


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        (dict(time_bounds_s=(0.8, 0.2)), "Did you swap the bounds"),
        (dict(amplitude_bounds=(0.7, 0.3)), "Did you swap the bounds"),
        (dict(time_bounds_s=(0.3, 0.3)), "empty"),
        (dict(fill_m=0.09), "inside the tank"),
        (dict(fill_m=0.04, objective=Objective.band(0.02, 0.085)), "inside the tank"),
        (dict(time_bounds_s=(0.2, 7.0), duration_s=6.0), "each move is simulated for 6 s"),
        (dict(time_bounds_s=(0.2, 2.0), max_duration_s=1.0), "beyond the longest shaper"),
        (dict(duration_s=1e9), r"duration must be in \(0, 600\] s, got 1e\+09"),  # was a MemoryError
        (dict(duration_s=0.0), r"duration must be in \(0, 600\] s"),
        (dict(amplitude_bounds=(-0.5, 1.0)), "allow_negative"),
        (dict(time_bounds_s=(0.201, 0.209)), "grid"),
    ],
)
def test_bad_problems_are_refused(kw, match):
    with pytest.raises(SloshshaperError, match=match):
        DesignProblem(LinearPlant(time_resolution_s=0.01), **kw)


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        (dict(weights=(3, 2, 2)), "weights must have 4 values"),
        (dict(weights=(3, 2, 2, 1), height_factors=(1, 0.5)), "weights must have 3 values"),
        (dict(weights=(0, 0, 0, 0)), "at least one weight"),
        (dict(weights=(3, -1, 2, 1)), ">= 0"),
        (dict(mode="band", fill_range_m=(0.05, 0.03)), "Did you swap"),
        (dict(peak_limit_m=0.0), "peak limit must be > 0"),
        (dict(peak_limit_m=-0.01), "peak limit must be > 0"),
        (dict(height_factors=(1, -0.5, 0.5)), "height factors"),
    ],
)
def test_bad_objectives_are_refused(kw, match):
    with pytest.raises(SloshshaperError, match=match):
        Objective(**kw)


def test_kind_rules():
    plant = LinearPlant()
    with pytest.raises(SloshshaperError, match="2 impulses"):
        build_problem(plant, "zv", n_impulses=3)
    with pytest.raises(SloshshaperError, match="not both"):
        build_problem(plant, "zvd", heights=(1, 0.5), fill_range_m=(0.03, 0.05))
    with pytest.raises(SloshshaperError, match="method"):
        build_problem(plant, "zvd", method="annealing")
    with pytest.raises(SloshshaperError, match="Kp"):
        build_problem(plant, "zvd", kp_bounds_v_per_m=(10, 40))  # the linear model has no controller


def test_result_round_trips_and_reports():
    plant = LinearPlant(time_resolution_s=0.01)
    r = design(plant, "zvd", method="ga", generations=4, time_bounds_s=(0.05, 0.8))
    d = r.to_dict()
    for key in ("shaper", "objective", "terms", "metrics", "unshaped", "evaluations"):
        assert key in d
    assert set(d["metrics"]) == {
        "settling_time_s",
        "residual_slosh_m",
        "peak_slosh_m",
        "final_position_m",
        "spill",
    }
    assert Shaper.from_dict(r.shaper_dict()) == r.shaper
    assert sum(t["contribution"] for t in d["terms"].values()) == pytest.approx(d["objective"])
    assert r.history_csv().splitlines()[0].startswith("generation,moves,best_objective")
    assert len(r.history_csv().splitlines()) == len(r.history) + 1
    assert r.robustness is not None and r.robustness.fills_m.size >= 21
    figs = r.plot("all")
    assert set(figs) == {"convergence", "robustness"}


def test_de_and_nsga2_are_deterministic_for_a_seed():
    plant = LinearPlant(time_resolution_s=0.01)
    for method in ("de", "nsga2"):
        kw = dict(method=method, time_bounds_s=(0.05, 0.8), generations=5, robustness_points=0, seed=11)
        a, b = design(plant, "dl", **kw), design(plant, "dl", **kw)
        assert a.shaper == b.shaper and a.objective == b.objective, method


def test_out_dir_is_written_whole_or_not_at_all(tmp_path, monkeypatch):
    from sloshshaper.design.output import write_outputs
    from sloshshaper.design.result import DesignResult

    r = design(LinearPlant(time_resolution_s=0.01), "zv", time_bounds_s=(0.05, 0.4))
    target = tmp_path / "out"
    write_outputs(r, target)
    assert {"shaper.json", "result.json", "history.csv", "surface.png", "slice.png"} <= {
        p.name for p in target.iterdir()
    }

    def boom(self, which="all"):
        raise RuntimeError("renderer failed")

    monkeypatch.setattr(DesignResult, "plot", boom)
    fresh = tmp_path / "fresh"
    with pytest.raises(RuntimeError):
        write_outputs(r, fresh)
    assert not fresh.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]  # no temporary directory left


def test_the_progress_bar_is_drawn_when_asked_and_tqdm_not_imported_when_not():
    """``progress=True`` draws tqdm's bar on stderr; without a bar tqdm is not even imported (start-up)."""
    import subprocess
    import sys

    code = (
        "import sys\n"
        "from sloshshaper.design._recorder import progress_bar\n"
        "with progress_bar(3, 'gens', {enabled}) as bar:\n"
        "    for _ in range(3):\n"
        "        bar.update(1)\n"
        "print('tqdm' in sys.modules)\n"
    )
    off = subprocess.run([sys.executable, "-c", code.format(enabled=False)], capture_output=True, text=True,
                         check=True)
    assert (off.stdout.strip(), off.stderr) == ("False", "")
    on = subprocess.run([sys.executable, "-c", code.format(enabled=True)], capture_output=True, text=True,
                        check=True)
    assert on.stdout.strip() == "True"
    assert "gens:" in on.stderr and "/3 " in on.stderr  # tqdm redraws at most every 0.1 s: the first frame
