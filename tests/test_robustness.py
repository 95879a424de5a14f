"""Robustness to the fill level (sloshshaper.analysis.robustness; thesis Figs. 4-9 to 4-12)."""

from __future__ import annotations

import importlib

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sloshshaper import SloshshaperError
from sloshshaper.analysis.robustness import RobustnessCurve, fill_frequency_curve, robustness
from sloshshaper.liquid.analytic import rectangular_frequencies_hz, rectangular_modes
from sloshshaper.rig import preset
from sloshshaper.shapers import Shaper
from sloshshaper.simulate.result import BatchMetrics

# the subpackage (``sloshshaper.simulate`` as an attribute is the function ss.simulate)
simulate_pkg = importlib.import_module("sloshshaper.simulate")

L = 0.1  # lab tank length, m (thesis table 2-1)


class FakeRig:
    """Just what robustness() reads from a rig: with_fill() and modes() (analytic theory)."""

    def __init__(self, fill: float = 0.04) -> None:
        if not 0 < fill < 0.08:
            raise SloshshaperError(f"fill must be in (0, 0.08) m, got {fill}")
        self.fill = fill

    def with_fill(self, fill: float) -> FakeRig:
        return FakeRig(fill)

    def modes(self):
        return rectangular_modes(L, 0.1, self.fill, count=4)


def _fake_residual(amps: np.ndarray, times: np.ndarray, fill: float) -> float:
    """A stand-in plant: linear residual vibration (thesis eq. 1-5, ζ = 0) at the first mode, scaled
    by the fill so that every (shaper, fill) pair gives its own number."""
    w = 2 * np.pi * rectangular_frequencies_hz(L, fill, 1)[0]
    return float(abs(np.sum(amps * np.exp(1j * w * times)))) * (1.0 + 10.0 * fill)


def _batch(res: np.ndarray, ts: np.ndarray, pk: np.ndarray, fills: np.ndarray) -> BatchMetrics:
    """The stand-in plant's metrics as the batched simulator returns them (every move settled)."""
    zero = np.zeros(res.size)
    return BatchMetrics(
        settling_time_s=ts, residual_slosh_m=res, peak_slosh_m=pk, final_position_m=zero,
        final_error_m=zero, freeboard_margin_m=zero, spill=zero.astype(bool),
        settled=np.ones(res.size, dtype=bool), saturation_time_s=zero, exit_time_s=zero,
        fill_m=np.asarray(fills, dtype=float), kp_v_per_m=zero, dt_s=0.001, duration_s=6.0,
    )


@pytest.fixture
def fake_batch(monkeypatch):
    calls: list[dict] = []

    def simulate_batch(rig, amplitudes, times, *, fills_m=None, duration_s=6.0, **_kw):
        a, t, f = np.asarray(amplitudes), np.asarray(times), np.asarray(fills_m)
        assert a.shape == t.shape and a.ndim == 2 and f.shape == (a.shape[0],)
        calls.append({"k": a.shape[1], "fills": f.copy(), "duration": duration_s})
        res = np.array([_fake_residual(a[b], t[b], f[b]) for b in range(a.shape[0])])
        return _batch(res, 1.0 + t[:, -1], 2.0 * res, f)

    monkeypatch.setattr(simulate_pkg, "simulate_batch", simulate_batch)
    return calls


def test_plumbing_maps_every_shaper_and_fill(fake_batch):
    zv = Shaper([0.5, 0.5], [0.0, 0.2], name="zv")
    zvd = Shaper([0.25, 0.5, 0.25], [0.0, 0.2, 0.4], name="zvd")
    curve = robustness(
        FakeRig(), {"ZVD": zvd, "unshaped": None, "ZV": zv}, normalized_fills=[1.0, 0.5, 0.75], duration_s=4.0
    )
    assert curve.names == ("ZVD", "unshaped", "ZV")
    np.testing.assert_allclose(curve.normalized_fill, [0.5, 0.75, 1.0])  # sorted, unique
    for name, sh in (("ZV", zv), ("ZVD", zvd)):
        want = [_fake_residual(sh.amplitudes, sh.times_s, h) for h in curve.fills_m]
        np.testing.assert_allclose(curve.residual(name), want, rtol=1e-12)
        np.testing.assert_allclose(curve.settling_time_s[curve.index(name)], 1.0 + sh.times_s[-1])
    np.testing.assert_allclose(curve.residual("unshaped"), curve.unshaped_residual_slosh_m)
    np.testing.assert_allclose(curve.percent_of_unshaped("unshaped"), 100.0)
    # one batched call per impulse count, moves at one fill contiguous (grouped by their modes)
    assert sorted(c["k"] for c in fake_batch) == [1, 2, 3]
    for c in fake_batch:
        assert np.all(np.diff(c["fills"]) >= 0) and c["duration"] == 4.0
    assert curve.worst_residual_m("ZV", 0.5, 1.0) == pytest.approx(np.max(curve.residual("ZV")))
    assert curve.settled.all()


def test_frequencies_follow_the_analytic_law(fake_batch):
    curve = robustness(FakeRig(), {"x": None}, fills_m=[0.02, 0.04, 0.06])
    want = [rectangular_frequencies_hz(L, h, 1)[0] for h in (0.02, 0.04, 0.06)]
    np.testing.assert_allclose(curve.analytic_frequency_hz, want)
    np.testing.assert_allclose(curve.natural_frequency_hz, want)  # the fake rig is analytic


@settings(max_examples=25, deadline=None)
@given(
    data=st.lists(
        st.tuples(st.integers(1, 4), st.floats(0.05, 0.6), st.integers(0, 10**6)), min_size=1, max_size=4
    ),
    fills=st.lists(st.sampled_from([0.5, 0.6, 0.75, 0.9, 1.0, 1.25, 1.5]), min_size=1, max_size=5),
)
def test_any_mix_of_shapers_lands_in_its_own_row(data, fills):
    calls: list[int] = []

    def simulate_batch(rig, amplitudes, times, *, fills_m=None, duration_s=6.0, **_kw):
        calls.append(1)
        a, t, f = np.asarray(amplitudes), np.asarray(times), np.asarray(fills_m)
        res = np.array([_fake_residual(a[b], t[b], f[b]) for b in range(a.shape[0])])
        return _batch(res, 1.0 + t[:, -1], res, f)

    mp = pytest.MonkeyPatch()
    mp.setattr(simulate_pkg, "simulate_batch", simulate_batch)
    try:
        shapers = {}
        for i, (k, span, seed) in enumerate(data):
            rng = np.random.default_rng(seed)
            a = rng.uniform(0.1, 1.0, k)
            shapers[f"s{i}"] = Shaper(a / a.sum(), np.r_[0.0, np.sort(rng.uniform(0.01, span, k - 1))])
        curve = robustness(FakeRig(), shapers, normalized_fills=fills)
    finally:
        mp.undo()
    for name, sh in shapers.items():
        want = [_fake_residual(sh.amplitudes, sh.times_s, h) for h in curve.fills_m]
        np.testing.assert_allclose(curve.residual(name), want, rtol=1e-12)
        unshaped = [_fake_residual(np.array([1.0]), np.array([0.0]), h) for h in curve.fills_m]
        np.testing.assert_allclose(curve.percent_of_unshaped(name), 100 * np.array(want) / unshaped)
    assert len(calls) == 1 + len({len(s) for s in shapers.values()} - {1})


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"shapers": {}}, "non-empty"),
        ({"shapers": {"a": [0.5, 0.5]}}, "must be a Shaper or None"),
        ({"fills_m": [0.04], "normalized_fills": [1.0]}, "exactly one"),
        ({"fills_m": None}, "exactly one"),
        ({"fills_m": [0.0, 0.04]}, "> 0"),
        ({"fills_m": [0.09]}, "fill must be"),  # the rig's own check (above the wall) passes through
    ],
)
def test_bad_input_names_the_value(fake_batch, kwargs, match):
    args = {"shapers": {"unshaped": None}, "fills_m": [0.04]}
    args.update(kwargs)
    with pytest.raises(SloshshaperError, match=match):
        robustness(FakeRig(), args.pop("shapers"), **args)


def test_curve_exports_and_plots(fake_batch, tmp_path):
    zv = Shaper([0.5, 0.5], [0.0, 0.2])
    curve = robustness(FakeRig(), {"ZV (enumeration)": zv, "DL (GA)": zv}, normalized_fills=[0.5, 1.0, 1.5])
    header, rows = curve.to_rows()
    assert len(rows) == 3 and all(len(r) == len(header) for r in rows)
    assert curve.to_csv().splitlines()[0].split(",") == header
    d = curve.to_dict()
    assert d["shapers"]["ZV (enumeration)"]["shaper"] == zv.to_dict()
    for kind, ylabel in (("absolute", "mm"), ("percent", "%"), ("frequency", "Hz")):
        fig = curve.plot(kind)
        ax = fig.axes[0]
        assert ylabel in ax.get_ylabel() and "h_design" in ax.get_xlabel() and ax.get_title()
        assert ax.get_legend() is not None
        fig.savefig(tmp_path / f"{kind}.png")
    colours = {ln.get_label(): ln.get_color() for ln in curve.plot("absolute").axes[0].lines}
    assert colours["ZV (enumeration)"] == "tab:blue" and colours["DL (GA)"] == "tab:green"
    assert colours["unshaped"] == "tab:gray"
    with pytest.raises(SloshshaperError, match="kind"):
        curve.plot("log")


def test_fill_frequency_curve_marks_fills_beyond_the_wall():
    c = fill_frequency_curve(FakeRig(), [0.5, 1.0, 1.5, 2.5], max_fill_m=0.076)
    assert np.isnan(c.model_hz[-1]) and np.all(np.isfinite(c.model_hz[:3]))
    assert np.all(np.diff(c.analytic_hz) > 0)  # thesis Fig. 4-9: rises and saturates
    deep = np.sqrt(9.81 * np.pi / L) / (2 * np.pi)  # tanh -> 1, deep-water limit
    assert c.analytic_hz[-1] < deep and c.analytic_hz[-1] > 0.99 * deep


def test_robustness_curve_validates_shapes():
    with pytest.raises(SloshshaperError, match="entries"):
        RobustnessCurve(
            names=("a",),
            shapers=(None,),
            design_fill_m=0.04,
            fills_m=np.array([0.04, 0.05]),
            natural_frequency_hz=np.array([2.5]),
            analytic_frequency_hz=np.array([2.5, 2.6]),
            residual_slosh_m=np.zeros((1, 2)),
            settling_time_s=np.zeros((1, 2)),
            peak_slosh_m=np.zeros((1, 2)),
            unshaped_residual_slosh_m=np.ones(2),
            unshaped_settling_time_s=np.ones(2),
            unshaped_peak_slosh_m=np.ones(2),
            duration_s=6.0,
        )


# ---------------------------------------------------------------------- the real coupled rig
def _rig():
    return preset("thesis-lab")


def test_batched_robustness_equals_single_moves_on_the_lab_rig():
    from sloshshaper.simulate import simulate

    rig = _rig()
    zv = Shaper([0.4, 0.6], [0.0, 0.52])  # thesis appendix C, ZV by enumeration at 4 cm
    curve = robustness(rig, {"ZV": zv}, fills_m=[0.03, 0.04])
    for j, h in enumerate(curve.fills_m):
        one = simulate(rig.with_fill(float(h)), zv, duration_s=6.0)
        assert curve.residual("ZV")[j] == pytest.approx(one.residual_slosh_m, rel=1e-6, abs=1e-9)
        assert curve.settling_time_s[0, j] == pytest.approx(one.settling_time_s, rel=1e-6)
        un = simulate(rig.with_fill(float(h)), None, duration_s=6.0)
        assert curve.unshaped_residual_slosh_m[j] == pytest.approx(un.residual_slosh_m, rel=1e-6, abs=1e-9)


def test_zv_loses_its_grip_below_the_design_fill():
    # thesis §4.3.3, Figs. 4-9 to 4-11: the first frequency falls steeply below the design height,
    # and the ZV shaper's residual relative to the unshaped move grows as the fill drops.
    rig = _rig()
    zv = Shaper([0.4, 0.6], [0.0, 0.52])
    curve = robustness(rig, {"unshaped": None, "ZV": zv}, normalized_fills=[0.5, 0.75, 1.0])
    assert np.all(np.diff(curve.natural_frequency_hz) > 0)
    # FE first mode vs eq. 2-7 within 0.5 % (thesis table 2-1: 2.5783 vs 2.5762 Hz at 4 cm)
    np.testing.assert_allclose(curve.natural_frequency_hz, curve.analytic_frequency_hz, rtol=5e-3)
    pct = curve.percent_of_unshaped("ZV")
    assert pct[-1] < 100.0
    assert pct[0] > pct[-1]
