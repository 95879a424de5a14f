"""GIF of the free surface: one column per move (unshaped and shaped side by side).

Each column shows the tank to true scale with the liquid surface through the FE surface
nodes, the wall the slosh is measured at and its rim, and below it the cart on its track with
the position command. The surface is drawn whole, also above the rim; where it reaches the rim
red markers sit on the rim and the column says "SPILL now" and, from then on, when it first
spilled. Frames are drawn on an Agg canvas of their own (the user's backend is
not touched), their changing texts stamped by pillow in matplotlib's font, and assembled with pillow.
"""

from __future__ import annotations

import io
from typing import Any

import numpy as np

from sloshshaper._errors import SloshshaperError
from sloshshaper.plotting.analysis import shaper_style
from sloshshaper.plotting.figure import agg_canvas, new_subplots

__all__ = ["animation_gif"]

#: the largest frame resolution, dots per inch: the frames are held in memory until the GIF is
#: written, and at 200 dpi the report's 76 frames of three columns are ~400 MB of RGB pixels
MAX_DPI = 200


def animation_gif(anim: Any, *, dpi: int = 72, colors: int = 64) -> bytes:
    """Render a :class:`~sloshshaper.analysis.animation.SloshAnimation` to GIF bytes.

    One column per move: the tank to true scale with its free surface (top) and the cart
    on its track with the command marked (bottom), one frame per ``anim.t_s`` sample.

    Parameters
    ----------
    anim : SloshAnimation
        The frames (:func:`~sloshshaper.analysis.free_surface_animation`).
    dpi : int
        Resolution of the frames, dots per inch (default 72: 777 × 302 pixels for three columns).
    colors : int
        Size of the GIF palette, taken from the first frame (default 64, at most 256).

    Returns
    -------
    bytes
        An animated GIF that loops, ``1000 / anim.fps`` ms per frame.

    Raises
    ------
    SloshshaperError
        If ``dpi`` is not an integer from 10 to :data:`MAX_DPI` (200).
    """
    from matplotlib.patches import Polygon, Rectangle

    dpi = _checked_dpi(dpi)
    s_count = len(anim.names)
    L = anim.length_m * 1e3
    h = anim.fill_m * 1e3
    wall = anim.wall_height_m * 1e3
    x_nodes = anim.surface_x_m * 1e3
    dist = anim.distance_m
    fig, axes = new_subplots(2, s_count, figsize=(3.6 * s_count, 4.2), dpi=dpi, squeeze=False,
                             gridspec_kw={"height_ratios": [3.2, 1.0]}, layout="constrained")
    agg_canvas(fig)  # frames are read back as pixels
    surf_polys, surf_lines, labels, carts, cmds, spills, spill_marks = [], [], [], [], [], [], []
    rim = wall - h  # the rim above the still surface, mm
    top = max(rim, float(np.max(anim.elevation_m)) * 1e3)  # the surface is drawn whole, above the rim too
    track_hi = max(dist * 1.15, float(np.max(anim.cart_x_m)) + anim.length_m)
    for i, name in enumerate(anim.names):
        col = shaper_style(name)["color"]
        ax = axes[0, i]
        ax.plot([0, 0, L, L], [wall - h, -h, -h, wall - h], color="k", lw=2)
        ax.axhline(0.0, color="k", lw=0.6, ls=":", alpha=0.6)
        ax.axhline(wall - h, color="tab:red", lw=0.8, ls="--", alpha=0.7)
        poly = Polygon(np.zeros((4, 2)), closed=True, facecolor=col, alpha=0.45, edgecolor="none")
        ax.add_patch(poly)
        (line,) = ax.plot([], [], color=col, lw=2)
        ax.set_xlim(-0.05 * L, 1.05 * L)
        ax.set_ylim(-h - 0.05 * L, top + 0.05 * L)
        ax.set_aspect("equal")
        ax.set_xlabel("x in tank [mm]")
        if i == 0:
            ax.set_ylabel("z [mm] (0 = still surface)")
        ax.set_title(name, color=col, fontsize=11, fontweight="bold")
        ax.text(0.98 * L, wall - h - 0.02 * L, "rim", color="tab:red", fontsize=7, ha="right", va="top")
        lab = ax.text(0.03 * L, -h + 0.03 * L, "", fontsize=8, va="bottom")
        spill = ax.text(
            0.03 * L, -h + 0.13 * L, "", color="tab:red", fontsize=8, fontweight="bold", va="bottom"
        )
        (mark,) = ax.plot([], [], ls="none", marker="^", color="tab:red", ms=6)
        tax = axes[1, i]
        tax.axhline(0.0, color="k", lw=1)
        cart = Rectangle((0.0, 0.0), anim.length_m, 1.0, facecolor=col, alpha=0.7)
        tax.add_patch(cart)
        (cmd,) = tax.plot([], [], marker="v", color="k", ms=7, ls="none")
        tax.axvline(dist, color="k", lw=0.8, ls="--", alpha=0.6)
        tax.set_xlim(-0.02, track_hi)
        tax.set_ylim(-0.3, 1.8)
        tax.set_yticks([])
        tax.set_xlabel("cart position [m]   (▼ command)")
        surf_polys.append(poly)
        surf_lines.append(line)
        labels.append(lab)
        carts.append(cart)
        cmds.append(cmd)
        spills.append(spill)
        spill_marks.append(mark)
    title = fig.suptitle("Free surface to true scale, t = 0.00 s", fontsize=11)
    # Solve the constrained layout without rendering a frame nobody keeps (a full draw did
    # both before: ~0.1-0.2 s; the GIF bytes are identical), then freeze it: the constrained
    # solver per frame costs ~10x.
    fig.get_layout_engine().execute(fig)
    fig.set_layout_engine("none")
    # Blitting: draw the static parts once, then only the moving artists on each frame. The
    # changing texts are stamped on each frame by pillow (_Stamp), where matplotlib took half the GIF's time.
    moving = [*surf_polys, *surf_lines, *carts, *cmds, *spill_marks]
    spilled_at: list[float | None] = [None] * s_count
    for a in [*moving, *labels, *spills, title]:
        a.set_animated(True)
    fig.canvas.draw()
    background = fig.canvas.copy_from_bbox(fig.bbox)
    stamp_title = _Stamp(title, fig.canvas)
    stamp_labels = [_Stamp(a, fig.canvas) for a in labels]
    stamp_spills = [_Stamp(a, fig.canvas) for a in spills]
    frames: list[Any] = []  # PIL images
    for k, t in enumerate(anim.t_s):
        texts = [(stamp_title, f"Free surface to true scale, t = {t:4.2f} s")]
        for i in range(s_count):
            eta = anim.elevation_m[i, k] * 1e3
            pts = np.column_stack([np.r_[x_nodes, L, 0.0], np.r_[eta, -h, -h]])
            surf_polys[i].set_xy(pts)
            surf_lines[i].set_data(x_nodes, eta)
            texts.append((stamp_labels[i], f"wall η = {eta[0] + 0.0:+.1f} mm".replace("-0.0 ", "+0.0 ")))
            carts[i].set_x(float(anim.cart_x_m[i, k]))
            cmds[i].set_data([float(anim.command_x_m[i, k]) + 0.5 * anim.length_m], [1.35])
            over = eta >= rim  # the liquid reaches the rim here: it spills (the marker stays once it did)
            if over.any() and spilled_at[i] is None:
                spilled_at[i] = float(t)
            spill_marks[i].set_data(x_nodes[over], np.full(int(over.sum()), rim))
            if spilled_at[i] is not None:
                now = "SPILL now — " if over.any() else ""
                texts.append((stamp_spills[i], f"{now}spilled at t = {spilled_at[i]:.2f} s"))
        fig.canvas.restore_region(background)
        for a in moving:
            fig.draw_artist(a)
        frames.append(_frame(fig.canvas, texts))
    return _gif(frames, colors, anim.fps)


def _checked_dpi(dpi: Any) -> int:
    """``dpi`` if it is an integer from 10 to MAX_DPI, else a one-line SloshshaperError."""
    if not (isinstance(dpi, (int, np.integer)) and not isinstance(dpi, bool) and 10 <= dpi <= MAX_DPI):
        shown = repr(dpi) if np.ndim(dpi) == 0 else f"an array of shape {np.shape(dpi)}"
        raise SloshshaperError(f"dpi must be an integer from 10 to {MAX_DPI}, got {shown}")
    return int(dpi)


def _frame(canvas: Any, texts: list[tuple[_Stamp, str]]) -> Any:
    """The canvas's pixels as an RGB image (RGBA -> RGB in pillow's C code, the same pixels as
    slicing and copying with numpy, ~2 ms less per frame), with ``texts`` stamped on it."""
    from PIL import Image, ImageDraw

    image = Image.frombuffer("RGBA", canvas.get_width_height(), canvas.buffer_rgba(), "raw", "RGBA", 0, 1
                             ).convert("RGB")
    draw = ImageDraw.Draw(image)
    for stamp, text in texts:
        stamp.draw(draw, text)
    return image


class _Stamp:
    """Where and how a ``Text`` of the frozen layout is drawn: changing strings are drawn by pillow.

    matplotlib lays out a Text whose string changes and renders its glyphs afresh on every frame: the
    title and each column's label (and spill line) of the thesis-lab report's GIF, 76 frames, took
    1.34-1.55 s of CPU that way against 0.76-0.82 s stamped, both at 100 dpi (``bench/animation.py``).
    Pillow draws the same font file (matplotlib's ``findfont``) at the same size and colour from the same
    anchor: the baseline follows from ``va`` with the line height and descent of ``"lp"``, as in
    ``Text._get_layout``. Its strings come out ~2 % narrower than matplotlib's, so only left and centred
    texts are stamped (a right-aligned one would shift by that), and only opaque ones (the colour's alpha
    is not used).
    """

    def __init__(self, text: Any, canvas: Any) -> None:
        from matplotlib.colors import to_rgb
        from matplotlib.font_manager import findfont
        from PIL import ImageFont

        self.text = text  # the Text it stands for (bench/animation.py has matplotlib draw it, as before)
        prop = text.get_fontproperties()
        dpi = canvas.figure.dpi
        self.font = ImageFont.truetype(findfont(prop), prop.get_size_in_points() * dpi / 72.0)
        self.fill = tuple(round(255 * c) for c in to_rgb(text.get_color()))
        x, y = text.get_transform().transform(text.get_unitless_position())
        _, lp_h, lp_d = canvas.get_renderer().get_text_width_height_descent("lp", prop, ismath=False)
        baseline = {"bottom": y + lp_d, "baseline": y, "top": y - lp_h + lp_d, "center": y - lp_h / 2 + lp_d}
        self.xy = (float(x), canvas.get_width_height()[1] - float(baseline[text.get_va()]))
        self.anchor = {"left": "l", "center": "m"}[text.get_ha()] + "s"

    def draw(self, draw: Any, text: str) -> None:
        """Draw ``text`` on a pillow ``ImageDraw``."""
        draw.text(self.xy, text, font=self.font, fill=self.fill, anchor=self.anchor)


def _gif(frames: list[Any], colors: int, fps: float) -> bytes:
    """The frames as a looping GIF, one palette taken from the first frame."""
    from PIL import Image

    palette = frames[0].quantize(colors=colors, method=Image.Quantize.MEDIANCUT)
    rest = [f.quantize(palette=palette, dither=Image.Dither.NONE) for f in frames[1:]]
    buf = io.BytesIO()
    palette.save(buf, format="GIF", save_all=True, append_images=rest, duration=round(1000.0 / fps), loop=0)
    return buf.getvalue()
