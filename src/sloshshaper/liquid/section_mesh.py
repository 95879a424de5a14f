"""Unstructured triangle meshes of a liquid section, graded towards the free surface.

The section is a simple polygon (r, z) or (y, z) whose top edge is the free surface
z = ``level``. Meshing is done by Shewchuk's Triangle through the ``triangle`` package
(constrained quality Delaunay, minimum angle 30°; the mesher choice is argued in
:mod:`sloshshaper.liquid.section_fe`). The target element size at depth d below the
surface is

    s(d) = s₀ (1 + γ d / s₀) = s₀ + γ d,   s₀ = (surface width) / n,

capped at ``max_size``: the sloshing modes decay like exp(−k d) below the surface, so the
mesh is fine where they live (n elements across the surface) and coarse below. γ = 0 gives a
quasi-uniform mesh (used by the convergence tests).

Mesher and licence
------------------
The mesher is Shewchuk's Triangle, through the ``triangle`` wheel (a Cython binding, itself
LGPL-3.0, that compiles Triangle's C code in): quality constrained Delaunay triangulation with
a minimum angle and per-element area refinement (which gives the surface grading), a
sub-second mesh of a section with no global state and a wheel of a few hundred kB. gmsh's
Python package was the alternative: a far larger shared library, an initialize/finalize
global model around each mesh, and the GPL (2 or later), which would bind a program that
distributes it with sloshshaper. Triangle's own licence is not open source in that sense:
it may be redistributed only without compensation, private, research and institutional use
is free, and "distribution of this code as part of a commercial system is permissible only by
direct arrangement with the author" (the header of ``triangle.c``). sloshshaper itself is MIT
and contains no Triangle code; it only imports the separately installed ``triangle``
package, here and nowhere else, and only to mesh a trough (a prismatic section, baffles
included): containers of revolution (cylinders, the named beaker, bottle, flask and cone, any
wall profile) get the mapped mesh of :mod:`sloshshaper.liquid.section_mapped` by default and
never import it. Consequence: a company may use sloshshaper in-house as it is; one that ships
sloshshaper *with* ``triangle`` inside a commercial product (an installer, an appliance, a
bundled environment) needs J. R. Shewchuk's permission, or must leave the ``triangle``
package out of the bundle, which only troughs need.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sloshshaper._errors import SloshshaperError

__all__ = ["MAX_SURFACE_ELEMENTS", "SectionMesh", "mesh_section"]

#: Most elements across the free surface: the mesh grows like n² nodes (n = 400: ~1e5 nodes).
MAX_SURFACE_ELEMENTS = 400
_MIN_ANGLE_DEG = 30
_MAX_PASSES = 12


@dataclass(frozen=True, eq=False)
class SectionMesh:
    """A triangle mesh of a liquid section (read-only arrays).

    Parameters
    ----------
    points : (N, 2) ndarray
        Node coordinates, m.
    triangles : (M, 3) ndarray
        Node indices of each triangle, counter-clockwise.
    level_m : float
        Height of the free surface, m; the surface nodes have z exactly equal to it.
    """

    points: np.ndarray
    triangles: np.ndarray
    level_m: float

    @property
    def surface_nodes(self) -> np.ndarray:
        """Indices of the nodes on the free surface, in ascending first coordinate."""
        idx = np.flatnonzero(self.points[:, 1] == self.level_m)
        return idx[np.argsort(self.points[idx, 0])]

    @property
    def element_sizes_m(self) -> np.ndarray:
        """Longest edge of each triangle, m."""
        p = self.points[self.triangles]
        edges = np.stack([p[:, 1] - p[:, 0], p[:, 2] - p[:, 1], p[:, 0] - p[:, 2]], axis=1)
        return np.linalg.norm(edges, axis=2).max(axis=1)


def _size(depth: np.ndarray, s0: float, grading: float, max_size: float) -> np.ndarray:
    return np.minimum(s0 + grading * np.maximum(depth, 0.0), max_size)


def _split_edge(a: np.ndarray, b: np.ndarray, level: float, s0: float, grading: float, cap: float) -> list:
    """Points strictly inside edge ab, spaced by the size function (a smooth graded 1-D mesh)."""
    length = float(np.hypot(*(b - a)))
    ts = np.linspace(0.0, 1.0, 257)
    pts = a[None, :] + ts[:, None] * (b - a)[None, :]
    density = 1.0 / _size(level - pts[:, 1], s0, grading, cap)  # elements per metre
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (density[1:] + density[:-1]) * np.diff(ts) * length)])
    n = max(1, int(np.ceil(cum[-1] - 1e-9)))
    t_in = np.interp(np.arange(1, n) * cum[-1] / n, cum, ts)
    return [a + t * (b - a) for t in t_in]


def _on_edge(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> bool:
    """True when c lies strictly inside segment ab."""
    ab, ac = b - a, c - a
    scale = float(np.hypot(*ab))
    cross = abs(ab[0] * ac[1] - ab[1] * ac[0])
    t = float(ab @ ac) / scale**2
    return cross <= 1e-12 * scale * scale and 1e-12 < t < 1 - 1e-12


def _with_slit_ends(polygon: np.ndarray, slits: np.ndarray) -> np.ndarray:
    """The polygon with every slit end that lies on one of its edges inserted as a corner."""
    out: list = []
    ends = slits.reshape(-1, 2)
    for i in range(polygon.shape[0]):
        a, b = polygon[i], polygon[(i + 1) % polygon.shape[0]]
        out.append(a)
        inside = [c for c in ends if _on_edge(a, b, c)]
        inside.sort(key=lambda c: float((c - a) @ (b - a)))
        out.extend(inside)
    return np.array(out)


def _pslg(
    polygon: np.ndarray, level: float, s0: float, grading: float, cap: float, slits: np.ndarray
) -> dict:
    verts: list = []
    for i in range(polygon.shape[0]):
        a, b = polygon[i], polygon[(i + 1) % polygon.shape[0]]
        verts.append(a)
        if a[1] == level and b[1] == level:  # the free surface: exactly s0 apart, z exactly the level
            n = max(2, int(np.ceil(abs(b[0] - a[0]) / s0 - 1e-9)))
            verts.extend(np.array([a[0] + (b[0] - a[0]) * k / n, level]) for k in range(1, n))
        else:
            verts.extend(_split_edge(a, b, level, s0, grading, cap))
    v = np.array(verts)
    n = v.shape[0]
    segs = [np.stack([np.arange(n), (np.arange(n) + 1) % n], axis=1)]
    for a, b in slits:  # thin walls: constrained chains of segments inside the section
        chain = [a, *_split_edge(a, b, level, s0, grading, cap), b]
        idx = []
        for q in chain:
            hit = np.flatnonzero(np.all(np.abs(v - q) <= 1e-12 * cap, axis=1))
            if hit.size:
                idx.append(int(hit[0]))
            else:
                v = np.vstack([v, q])
                idx.append(v.shape[0] - 1)
        segs.append(np.stack([idx[:-1], idx[1:]], axis=1))
    return {"vertices": v, "segments": np.concatenate(segs)}


def _split_slits(p: np.ndarray, t: np.ndarray, slits: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Duplicate the nodes along each thin wall so the field may jump across it.

    A node on a wall (both ends included, except an end standing free in the liquid, where the
    field is continuous round the tip) gets a copy for the triangles on the wall's left side.
    """
    p, t = p.copy(), t.copy()
    boundary = _boundary_nodes(t)
    for a, b in slits:
        d = b - a
        length = float(np.hypot(*d))
        rel = p - a
        along = rel @ d / length**2
        off = (d[0] * rel[:, 1] - d[1] * rel[:, 0]) / length
        on = np.flatnonzero((np.abs(off) <= 1e-9 * length) & (along >= -1e-12) & (along <= 1 + 1e-12))
        free_tip = [
            k for k in on if (abs(along[k]) <= 1e-12 or abs(along[k] - 1) <= 1e-12) and k not in boundary
        ]
        nodes = np.setdiff1d(on, free_tip)
        cen = p[t].mean(axis=1) - a
        left = (d[0] * cen[:, 1] - d[1] * cen[:, 0]) > 0
        for k in nodes:
            touching = np.any(t == k, axis=1) & left
            if not touching.any():
                continue
            p = np.vstack([p, p[k]])
            t[touching] = np.where(t[touching] == k, p.shape[0] - 1, t[touching])
    return p, t


def _boundary_nodes(t: np.ndarray) -> set:
    e = np.sort(np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]]), axis=1)
    uniq, counts = np.unique(e, axis=0, return_counts=True)
    return set(uniq[counts == 1].ravel().tolist())


def mesh_section(
    polygon: np.ndarray,
    level_m: float,
    surface_elements: int,
    *,
    grading: float = 0.25,
    max_size_m: float | None = None,
    slits: np.ndarray | None = None,
) -> SectionMesh:
    """Mesh a liquid section whose top edge lies on z = ``level_m``.

    Parameters
    ----------
    polygon : (k, 2) array
        The section's corners, m, counter-clockwise, with one edge on the free surface.
    level_m : float
        Height of the free surface, m.
    surface_elements : int
        Elements across the free surface (n >= 2; at most :data:`MAX_SURFACE_ELEMENTS`).
    grading : float
        Growth γ of the element size with depth (0: quasi-uniform), >= 0.
    max_size_m : float, optional
        Largest element size, m (default: a quarter of the section's larger extent).
    slits : (k, 2, 2) array, optional
        Thin walls (baffles) inside the section, each from (a, z) to (a, z), m: meshed as
        constrained edges whose nodes are doubled, so the field jumps across them.

    Returns
    -------
    SectionMesh
        The mesh; its surface nodes are exactly on z = ``level_m``.

    Raises
    ------
    SloshshaperError
        If ``surface_elements`` is not a whole number in [2, MAX_SURFACE_ELEMENTS], ``grading``
        is negative, or no surface edge is found.
    """
    import triangle

    n = surface_elements
    if isinstance(n, bool) or int(n) != n or not 2 <= n <= MAX_SURFACE_ELEMENTS:
        raise SloshshaperError(
            f"surface_elements must be a whole number in [2, "
            f"{MAX_SURFACE_ELEMENTS}], got {surface_elements!r}"
        )
    if not np.isfinite(grading) or grading < 0:
        raise SloshshaperError(f"grading must be >= 0, got {grading!r}")
    top = polygon[:, 1] == level_m
    width = float(np.ptp(polygon[top, 0])) if top.sum() >= 2 else 0.0
    if width <= 0:
        raise SloshshaperError(f"the section has no free-surface edge at z = {level_m:.6g} m")
    s0 = width / int(n)
    cap = float(max_size_m) if max_size_m is not None else 0.25 * float(np.ptp(polygon, axis=0).max())
    cap = max(cap, s0)
    slit = np.zeros((0, 2, 2)) if slits is None else np.asarray(slits, dtype=float).reshape(-1, 2, 2)
    pslg = _pslg(_with_slit_ends(polygon, slit), level_m, s0, grading, cap, slit)
    opts = f"pq{_MIN_ANGLE_DEG}"
    tri = triangle.triangulate(pslg, opts + f"a{_area(cap):.17f}")
    for _ in range(_MAX_PASSES):
        p, t = tri["vertices"], tri["triangles"]
        depth = level_m - p[t].mean(axis=1)[:, 1]
        target = _area(_size(depth, s0, grading, cap))
        if np.all(_tri_areas(p, t) <= 1.05 * target):
            break
        tri = triangle.triangulate(
            {"vertices": p, "segments": tri["segments"], "triangles": t, "triangle_max_area": target},
            opts + "ra",
        )
    p = np.array(tri["vertices"], dtype=float)
    t = np.array(tri["triangles"], dtype=np.int64)
    neg = _tri_signed(p, t) < 0
    t[neg] = t[neg][:, [0, 2, 1]]
    if slit.size:
        p, t = _split_slits(p, t, slit)
    p.setflags(write=False)
    t.setflags(write=False)
    return SectionMesh(points=p, triangles=t, level_m=float(level_m))


def _area(size) -> np.ndarray | float:
    """Area of an equilateral triangle of edge ``size``."""
    return np.sqrt(3.0) / 4.0 * np.asarray(size) ** 2


def _tri_signed(p: np.ndarray, t: np.ndarray) -> np.ndarray:
    a, b, c = p[t[:, 0]], p[t[:, 1]], p[t[:, 2]]
    return 0.5 * ((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))


def _tri_areas(p: np.ndarray, t: np.ndarray) -> np.ndarray:
    return np.abs(_tri_signed(p, t))
