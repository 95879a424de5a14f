"""The report's figures encoded in forked children (plotting.report.figure_png_later) are the bytes the
in-process encoder gives, and a child that fails is replaced by encoding in this process."""

from __future__ import annotations

import os

import numpy as np
import pytest

import sloshshaper.plotting.report as plotting_report
from sloshshaper.plotting.figure import new_subplots

pytestmark = pytest.mark.skipif(not hasattr(os, "fork") or (os.cpu_count() or 1) < 2,
                                reason="figures are encoded in this process without fork or a second core")


def _figure(k: int):
    fig, ax = new_subplots(figsize=(4.0, 3.0), layout="constrained")
    t = np.linspace(0.0, 6.0, 600)
    ax.plot(t, np.sin((k + 1) * t), label=f"mode {k}")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("elevation [mm]")
    ax.legend()
    return fig


def test_forked_encoding_gives_the_same_bytes_in_order(monkeypatch):
    monkeypatch.delenv(plotting_report.SERIAL_ENV, raising=False)
    later = [plotting_report.figure_png_later(_figure(k), dpi=60) for k in range(4)]
    direct = [plotting_report.figure_png(_figure(k), dpi=60) for k in range(4)]
    got = [f() for f in later]
    assert got == direct
    assert len(set(got)) == 4  # four different figures, not one repeated
    assert [f() for f in later] == got  # reading again gives the same bytes, no second child
    assert plotting_report._pending == []


def test_a_failing_child_is_replaced_by_encoding_here(monkeypatch):
    monkeypatch.delenv(plotting_report.SERIAL_ENV, raising=False)
    parent, encode = os.getpid(), plotting_report.figure_png

    def broken_in_child(fig, *, dpi=90):
        if os.getpid() != parent:
            raise RuntimeError("renderer crashed in the child")
        return encode(fig, dpi=dpi)

    monkeypatch.setattr(plotting_report, "figure_png", broken_in_child)
    png = plotting_report.figure_png_later(_figure(0), dpi=60)()
    assert png == encode(_figure(0), dpi=60)
