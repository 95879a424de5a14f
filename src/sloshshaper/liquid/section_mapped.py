"""A structured mapped mesh of the r–z half-section of a container of revolution (no Triangle).

A container of revolution (:class:`~sloshshaper.liquid.containers.Axisymmetric`) has one
radius R(z) at every height of its wall, so its liquid half-section is the image of the unit
square under

    r = ξ · R(z),   z = z(η),   0 <= ξ, η <= 1,

and a tensor grid of the square (scikit-fem's ``MeshTri.init_tensor``, each cell split into two
triangles) maps onto it: ``n`` columns in ξ (n elements across the surface radius, as the
unstructured mesh), and rows in z graded from the surface down with the size function
s(d) = 0.7 s₀ + γ d (s₀ = R_s/n, :data:`ROW_FACTOR`), every corner of the wall profile a
row so the wall is exact. A
pointed bottom (R = 0 at the lowest point, a cone) collapses the last row to one node. The
result is a :class:`~sloshshaper.liquid.section_mesh.SectionMesh`, solved like the Triangle
mesh; with it the containers of revolution (the named beaker, bottle, flask and cone among
them) need no Triangle, whose licence restricts commercial distribution
(:mod:`sloshshaper.liquid.section_mesh`).
"""

from __future__ import annotations

import numpy as np

from sloshshaper._errors import SloshshaperError
from sloshshaper.liquid.section_mesh import MAX_SURFACE_ELEMENTS, SectionMesh

__all__ = ["ROW_FACTOR", "mapped_section_mesh"]

#: Row height at the surface as a fraction of the column width s₀: the right triangles of a
#: tensor grid are less accurate than Triangle's near-equilateral ones, and rows of 0.7 s₀ bring
#: the third cylinder frequency within 0.1 % on the default 96 columns (1.0: 0.106 %; measured,
#: tests/test_axisym_fe.py) for about the nodes of the Triangle mesh.
ROW_FACTOR = 0.7


def _rows(z_lo: float, z_hi: float, level: float, s0: float, grading: float, cap: float) -> np.ndarray:
    """Row heights strictly inside (z_lo, z_hi), spaced by the size function (descending)."""
    zs = np.linspace(z_hi, z_lo, 257)
    density = 1.0 / np.minimum(ROW_FACTOR * s0 + grading * (level - zs), cap)
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (density[1:] + density[:-1]) * (z_hi - z_lo) / 256)])
    n = max(1, int(np.ceil(cum[-1] - 1e-9)))
    return np.interp(np.arange(1, n) * cum[-1] / n, cum, zs)


def mapped_section_mesh(section: np.ndarray, level_m: float, surface_elements: int, *,
                        grading: float = 0.25, max_size_m: float | None = None) -> SectionMesh:
    """Mesh the liquid half-section of a container of revolution on a mapped tensor grid.

    Parameters
    ----------
    section : (k, 2) array
        The section as :meth:`~sloshshaper.liquid.containers.Axisymmetric.liquid_section` gives
        it, m: (0, z₀), the bottom and the wall up to (R_s, level), then (0, level).
    level_m : float
        Height of the free surface, m.
    surface_elements : int
        Columns (elements across the surface radius), in [2, MAX_SURFACE_ELEMENTS].
    grading : float
        Growth γ of the row height with depth, >= 0 (0: uniform rows).
    max_size_m : float, optional
        Largest row height, m (default a quarter of the section's larger extent).

    Returns
    -------
    SectionMesh
        Counter-clockwise triangles; the surface nodes lie exactly on z = ``level_m`` and the
        axis nodes exactly on r = 0.

    Raises
    ------
    SloshshaperError
        If ``surface_elements`` or ``grading`` is out of range, or the section is not one of a
        container of revolution (its wall radius is not a function of z).
    """
    from skfem import MeshTri

    n = surface_elements
    if isinstance(n, bool) or int(n) != n or not 2 <= n <= MAX_SURFACE_ELEMENTS:
        raise SloshshaperError(
            f"surface_elements must be a whole number in [2, {MAX_SURFACE_ELEMENTS}], "
            f"got {surface_elements!r}"
        )
    if not np.isfinite(grading) or grading < 0:
        raise SloshshaperError(f"grading must be >= 0, got {grading!r}")
    pts = np.asarray(section, dtype=float)
    wall = pts[1:-1]  # the bottom's outer end and the wall up to the surface edge
    wall = wall[np.argsort(wall[:, 1], kind="stable")]
    keep = np.concatenate([np.diff(wall[:, 1]) > 0, [True]])  # a flat bottom: its outermost point
    wall = wall[keep]
    z0, level = float(pts[0, 1]), float(level_m)
    if wall[-1, 1] != level or np.any(np.diff(wall[:, 1]) <= 0):
        raise SloshshaperError(
            "the section is not a container of revolution's: its radius is not a function of z")
    if wall[0, 1] != z0:  # a pointed bottom: the wall starts on the axis
        wall = np.vstack([[0.0, z0], wall])
    rs = float(wall[-1, 0])
    s0 = rs / int(n)
    cap = max(float(max_size_m) if max_size_m is not None else 0.25 * float(np.ptp(pts, axis=0).max()), s0)
    corners = wall[:, 1]
    rows = [level]
    for hi, lo in zip(corners[::-1][:-1], corners[::-1][1:], strict=True):
        rows.extend(_rows(lo, hi, level, s0, grading, cap).tolist())
        rows.append(float(lo))
    z = np.array(rows[::-1])  # ascending, z[0] = z₀, z[-1] = level exactly
    z[-1], z[0] = level, z0
    grid = MeshTri.init_tensor(np.linspace(0.0, 1.0, int(n) + 1), np.arange(z.size, dtype=float))
    xi, row = grid.p
    zz = z[np.rint(row).astype(int)]
    p = np.column_stack([xi * np.interp(zz, wall[:, 1], wall[:, 0]), zz])
    t = grid.t.T.copy()
    # a pointed bottom: the bottom row's nodes all sit at (0, z₀); merge them, drop the flat triangles
    p_unique, inverse = np.unique(p, axis=0, return_inverse=True)
    t = inverse.reshape(-1)[t]
    t = t[(t[:, 0] != t[:, 1]) & (t[:, 1] != t[:, 2]) & (t[:, 0] != t[:, 2])]
    a, b, c = p_unique[t[:, 0]], p_unique[t[:, 1]], p_unique[t[:, 2]]
    signed = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
    t[signed < 0] = t[signed < 0][:, [0, 2, 1]]
    t = t[np.abs(signed) > 0]
    p_unique.setflags(write=False)
    t = np.ascontiguousarray(t, dtype=np.int64)
    t.setflags(write=False)
    return SectionMesh(points=p_unique, triangles=t, level_m=level)
