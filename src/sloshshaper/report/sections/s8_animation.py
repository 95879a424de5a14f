"""Section 8: the free-surface animation of the unshaped, ZV and DL moves (shared designs)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from sloshshaper.report.render import Pending, gif_of, submit
from sloshshaper.report.sections.common import (
    NAME_DL,
    NAME_UNSHAPED,
    NAME_ZV,
    Prose,
    ProseWriter,
    SectionSpec,
    SummaryRow,
)

if TYPE_CHECKING:
    from sloshshaper.analysis.animation import SloshAnimation
    from sloshshaper.report.sections.inputs import SectionInput

__all__ = ["SECTION", "AnimationValues", "compute", "prose"]


@dataclass(frozen=True)
class AnimationValues:
    """The animation and its GIF.

    Parameters
    ----------
    names : tuple of str
        The moves side by side.
    animation : SloshAnimation
        Their frames.
    gif : Pending
        The GIF's bytes, drawn by the render worker (:mod:`sloshshaper.report.render`).
    summary : tuple of SummaryRow
        None.
    """

    names: tuple[str, ...]
    animation: SloshAnimation
    gif: Pending
    summary: tuple[SummaryRow, ...] = ()


def compute(inp: SectionInput) -> AnimationValues:
    """Animate the unshaped move and the moves with the shared ZV and DL shapers.

    Parameters
    ----------
    inp : SectionInput
        The rig, the settings and the shared designs (reads the shared ``zv``, ``dl``).

    Returns
    -------
    AnimationValues
        Frozen; worded by :func:`prose`.
    """
    from sloshshaper.analysis.animation import free_surface_animation

    st = inp.settings
    shapers = {NAME_UNSHAPED: None, NAME_ZV: inp.shared.zv_shaper, NAME_DL: inp.shared.dl_design.shaper}
    prof = inp.rig.command.profile()
    longest = max(float(sh.duration) for sh in shapers.values() if sh is not None)
    # a profile move must fit with its longest shaper (and one second to show the slosh after it)
    need = 0.0 if prof is None else float(prof.duration_s) + longest + 1.0
    duration = max(st.animation_duration_s, need)
    anim = free_surface_animation(inp.rig, shapers, duration_s=duration, fps=st.animation_fps)
    # the GIF is drawn by the render worker while the other sections compute (report/render.py)
    return AnimationValues(names=tuple(shapers), animation=anim, gif=submit(gif_of, anim))


def prose(v: AnimationValues, inp: SectionInput) -> Prose:
    """The GIF, its caption and one paragraph naming the moves.

    Parameters
    ----------
    v : AnimationValues
        What :func:`compute` returned.
    inp : SectionInput
        The input :func:`compute` read (the settings, the rig, whether to show the thesis's numbers).

    Returns
    -------
    Prose
        The section's paragraphs, values, figures, tables and curves.
    """
    st = inp.settings
    s = ProseWriter(st.figure_dpi, st.figures)
    s.animation(
        v.gif,
        "The free surface to true scale through the finite element surface nodes, and the cart on "
        "its track with its command (triangle), for {n_moves} moves at the design fill; "
        "{fps:.0f} frames per second over {dur_s:.1f} s. The dashed red line is the rim; where the "
        "surface reaches it, red triangles sit on the rim and the column says when it first spilled.",
    )
    s.v(
        n_moves=len(v.names),
        fps=st.animation_fps,
        dur_s=float(v.animation.t_s[-1]),
        frames=int(v.animation.t_s.size),
        gif_kb=v.gif.map(lambda gif: len(gif) / 1024),
    )
    s.p(
        "Side by side: " + ", ".join(v.names) + ". {frames} frames, {gif_kb:.0f} kB; the same file is "
        "animation.gif next to this report."
    )
    fb = inp.rig.tank.freeboard_m
    spilled = [n for n, p in zip(v.names, v.animation.peak_slosh_m, strict=True) if p >= fb]
    if spilled:
        s.p("Spills (the surface reaches the rim): " + ", ".join(spilled) + ".")
    return s.done()


SECTION = SectionSpec(
    number=8,
    key="animation",
    title="Free-surface animation",
    needs=frozenset({"zv", "dl"}),
    compute=compute,
    prose=prose,
)
