"""Benchmark: the report's free-surface GIF, its changing texts stamped by pillow (issue 18).

Fast path: :func:`sloshshaper.plotting.animation.animation_gif` as the report runs it (76 frames,
three moves side by side), the title and each column's wall-elevation and spill texts drawn on
each frame by pillow (``animation._Stamp``). Baseline, in the same process: the same function with
matplotlib drawing those texts on every frame (``Text.set_text`` and ``draw_artist`` before the
pixels are read), the path before the stamps (at 72 dpi here). Also the fast path at 100 dpi
(matplotlib's default ``figure.dpi``), the resolution the frames had while ``dpi`` (72, the report's) was
ignored. Best of ``--repeat`` CPU and wall times each, the three alternating, and the ratios.

    .venv/bin/python bench/animation.py [--repeat N]

Prints, never asserts. The machine is shared: say "under load" beside any figure from it.
"""

from __future__ import annotations

import argparse
import io
import time

from PIL import Image

from sloshshaper.analysis import free_surface_animation
from sloshshaper.plotting import animation
from sloshshaper.rig import preset
from sloshshaper.shapers import get_family

_STAMPED = animation._frame


def _matplotlib_frame(canvas, texts):
    """The baseline: matplotlib lays out and draws each changing text on the frame, then the pixels."""
    for stamp, text in texts:
        stamp.text.set_text(text)
        canvas.figure.draw_artist(stamp.text)
    return _STAMPED(canvas, [])


def timed(frame, anim, repeat: int, dpi: int = 72) -> tuple[float, float, bytes]:
    """Best CPU and wall time of ``repeat`` GIFs with ``frame`` as the frame reader, s, and the last GIF."""
    animation._frame = frame
    try:
        cpu = wall = float("inf")
        for _ in range(repeat):
            c0, w0 = time.process_time(), time.perf_counter()
            gif = animation.animation_gif(anim, dpi=dpi)
            cpu, wall = min(cpu, time.process_time() - c0), min(wall, time.perf_counter() - w0)
        return cpu, wall, gif
    finally:
        animation._frame = _STAMPED


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5, help="GIFs per path and round (default 5)")
    args = ap.parse_args()
    rig = preset("thesis-lab")
    f1 = rig.modes().frequencies_hz[0]
    zeta = rig.modes().damping_ratios[0]
    shapers = {"unshaped": None, "ZV (closed-form)": get_family("zv")(f1, zeta),
               "ZVD (closed-form)": get_family("zvd")(f1, zeta)}
    anim = free_surface_animation(rig, shapers, duration_s=5.0, fps=15.0)  # the report's full settings
    timed(_STAMPED, anim, 1)  # fonts, caches, the first figure of the process
    paths = {"stamped": (_STAMPED, 72, "texts stamped by pillow"),
             "matplotlib": (_matplotlib_frame, 72, "texts drawn by matplotlib"),
             "100 dpi": (_STAMPED, 100, "stamped, at 100 dpi")}
    best = {name: (float("inf"),) * 2 for name in paths}
    sizes = {}
    for _ in range(2):  # alternating rounds: the machine's speed drifts
        for name, (frame, dpi, _label) in paths.items():
            cpu, wall, gif = timed(frame, anim, args.repeat, dpi)
            best[name] = (min(best[name][0], cpu), min(best[name][1], wall))
            with Image.open(io.BytesIO(gif)) as im:
                sizes[name] = (len(gif), im.size)
    print(f"thesis-lab report GIF: {anim.t_s.size} frames, {len(anim.names)} moves side by side")
    for name, (_frame, dpi, label) in paths.items():
        cpu, wall = best[name]
        size, (w, h) = sizes[name]
        print(f"  {label:26s} CPU {cpu:.3f} s, wall {wall:.3f} s (best of {2 * args.repeat}), "
              f"{dpi} dpi, {w} x {h} px, {size / 1e3:.0f} kB")
    for name in ("matplotlib", "100 dpi"):
        print(f"ratio {name} / stamped: CPU {best[name][0] / best['stamped'][0]:.2f}x, "
              f"wall {best[name][1] / best['stamped'][1]:.2f}x")


if __name__ == "__main__":
    main()
