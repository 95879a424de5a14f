"""Reading a recorded run from CSV, in steps: metadata lines, header, units, calibration,
data rows, conversion to SI, run metadata, uniform grid (format: :mod:`.runs`)."""

from __future__ import annotations

import difflib
import json
import math
import os
import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sloshshaper._errors import SloshshaperError
from sloshshaper._nesting import check_json_nesting
from sloshshaper.io.run_columns import (
    FIELD_OF,
    META_KEYS,
    REQUIRED_COLUMNS,
    UNITS,
    accepted_units,
    parse_column,
    parse_impulses,
    parse_units,
)
from sloshshaper.io.run_types import (
    MAX_GAP_RATIO,
    MAX_RUN_SAMPLES,
    UNIFORM_RTOL,
    Calibration,
    Run,
    resample_run,
)
from sloshshaper.shapers.shaper import Shaper

__all__ = ["MAX_RUN_FILE_BYTES", "read_run"]

#: Largest run file read, bytes: :data:`~sloshshaper.io.run_types.MAX_RUN_SAMPLES` rows of
#: up to 256 characters (a row of six columns is ~100); checked before the file is read.
MAX_RUN_FILE_BYTES = 256 * MAX_RUN_SAMPLES


def _detect_separator(header: str, lineno: int) -> str:
    counts = {sep: header.count(sep) for sep in (",", ";", "\t")}
    best = max(counts, key=lambda s: counts[s])
    if counts[best] == 0:
        raise SloshshaperError(
            f"line {lineno}: cannot find a separator in the header {header.strip()!r}; "
            "columns must be separated by ',', ';' or tab"
        )
    others = [s for s in counts if s != best and counts[s]]
    if others and counts[best] == max(counts[s] for s in others):
        raise SloshshaperError(f"line {lineno}: ambiguous separator in the header {header.strip()!r}")
    return best


def _parse_float(text: str, decimal_comma: bool) -> float:
    s = text.strip().strip('"').strip()
    if decimal_comma:
        s = s.replace(",", ".")
    return float(s)


def read_run(
    path: str | os.PathLike[str],
    *,
    units: Mapping[str, str] | str | None = None,
    calibration: Calibration | None = None,
    distance_m: float | None = None,
    fill_m: float | None = None,
    shaper: Shaper | None = None,
) -> Run:
    """Read one recorded run from a CSV file (see :mod:`sloshshaper.io.runs` for the format).

    Parameters
    ----------
    path : path-like
        The CSV file.
    units : mapping or str, optional
        Units declared by the caller (``{"x": "counts"}`` or ``"x=counts, level=cm"``),
        for columns whose names carry none. Disagreeing with the file is an error.
    calibration : Calibration, optional
        Encoder constants for ``counts`` columns. Default: the file's
        ``# cart_cm_per_count`` / ``# level_cm_per_count`` lines, else thesis appendix A
        (0.00454 and 0.0087 cm/count). Passing one that disagrees with the file is an error.
    distance_m, fill_m, shaper : optional
        Run metadata overriding nothing: given here *and* in the file with different
        values is an error; given in either place it is stored in the :class:`Run`.

    Returns
    -------
    Run
        SI values on a uniform grid; :attr:`Run.notes` lists conversions and resampling.

    Raises
    ------
    SloshshaperError
        Naming the line and column of the first problem found.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "run.csv"
    >>> _ = p.write_text("# units: x=counts, level=counts\\nt_s;x;level\\n0;0;0\\n0.01;100;-3\\n\\n")
    >>> r = read_run(p)
    >>> round(float(r.x_m[1]), 6), round(float(r.level_m[1]), 7)
    (0.00454, -0.000261)
    """
    p = Path(path)
    try:
        size = p.stat().st_size if p.is_file() else 0
    except OSError:
        size = 0  # read_text below reports the real problem
    if size > MAX_RUN_FILE_BYTES:
        raise SloshshaperError(
            f"{p}: {size} bytes, above the limit of {MAX_RUN_FILE_BYTES} for a run file "
            f"({MAX_RUN_SAMPLES} rows of up to 256 characters)"
        )
    try:
        text = p.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError:
        raise SloshshaperError(f"{p}: not a UTF-8 text file") from None
    try:
        return _parse(text, str(p), units, calibration, distance_m, fill_m, shaper)
    except SloshshaperError as exc:
        raise SloshshaperError(f"{p}: {exc}") from None


@dataclass(frozen=True)
class _Header:
    """The header line: its line number, separator, column names and quantities."""

    lineno: int
    text: str
    sep: str
    names: list[str]
    cols: list[tuple[str, str | None]]
    seen: dict[str, int]  # quantity -> 1-based column


def _parse(
    text: str,
    source: str,
    units_arg: Mapping[str, str] | str | None,
    calibration: Calibration | None,
    distance_m: float | None,
    fill_m: float | None,
    shaper: Shaper | None,
) -> Run:
    lines = text.splitlines()
    meta, comments, i = _read_preamble(lines)
    hdr = _read_header(lines, i)
    declared = _declared_units(hdr, meta, units_arg)
    calibration = _calibration(meta, calibration)
    data, decimal_comma = _read_rows(lines, hdr)
    notes: list[str] = ["semicolon-separated with decimal comma"] if decimal_comma else []
    t, chans = _to_si(data, hdr, declared, calibration, notes)
    dist = _meta_float(meta, "distance_m", distance_m)
    fill = _meta_float(meta, "fill_m", fill_m)
    sh = _run_shaper(meta, shaper)
    kw = {"shaper": sh, "distance_m": dist, "fill_m": fill, "source": source, "comments": tuple(comments)}
    return _on_uniform_grid(t, chans, notes, kw)


def _read_preamble(lines: list[str]) -> tuple[dict[str, str], list[str], int]:
    """``# key: value`` metadata and other comment lines above the header; the header's index."""
    meta: dict[str, str] = {}
    comments: list[str] = []
    i = 0
    while i < len(lines) and (not lines[i].strip() or lines[i].lstrip().startswith("#")):
        line = lines[i].strip()
        if line:
            body = line.lstrip("#").strip()
            m = re.fullmatch(r"([A-Za-z][A-Za-z0-9_ ]*?)\s*[:=]\s*(.*)", body)
            key = m.group(1).strip().lower().replace(" ", "_") if m else ""
            if m and key in META_KEYS:
                if key in meta:
                    raise SloshshaperError(f"line {i + 1}: '{key}' declared twice")
                meta[key] = m.group(2).strip()
            else:
                close = difflib.get_close_matches(key, META_KEYS, n=1, cutoff=0.8) if key else []
                if close:
                    raise SloshshaperError(
                        f"line {i + 1}: unknown metadata key {m.group(1)!r}; did you mean '{close[0]}'?"  # type: ignore[union-attr]
                    )
                comments.append(line)
        i += 1
    return meta, comments, i


def _read_header(lines: list[str], i: int) -> _Header:
    """The header at ``lines[i]``: separator, one known quantity per column, the required ones."""
    if i >= len(lines):
        raise SloshshaperError("no header line (expected e.g. 't_s,x_m,level_m')")
    header_no = i + 1
    header = lines[i]
    sep = _detect_separator(header, header_no)
    names = [s.strip() for s in header.split(sep)]
    cols: list[tuple[str, str | None]] = []
    seen: dict[str, int] = {}
    for c, name in enumerate(names, start=1):
        if not name:
            raise SloshshaperError(f"line {header_no}, column {c}: empty column name")
        q, u = parse_column(name, c)
        if q in seen:
            raise SloshshaperError(
                f"line {header_no}: columns {seen[q]} and {c} both hold {q} "
                f"({names[seen[q] - 1]!r}, {name!r})"
            )
        seen[q] = c
        cols.append((q, u))
    missing = [q for q in REQUIRED_COLUMNS if q not in seen]
    if missing:
        raise SloshshaperError(
            f"line {header_no}: missing column(s) {', '.join(missing)} in header {header.strip()!r}; "
            "a run needs time, cart position and water level"
        )
    return _Header(header_no, header, sep, names, cols, seen)


def _declared_units(
    hdr: _Header, meta: Mapping[str, str], units_arg: Mapping[str, str] | str | None
) -> dict[str, tuple[str, str]]:
    """quantity -> (unit, where it was declared), from all sources; they must agree and cover every column."""
    names, seen = hdr.names, hdr.seen
    declared: dict[str, tuple[str, str]] = {}
    for q, u in hdr.cols:
        if u is not None:
            declared[q] = (u, f"column {names[seen[q] - 1]!r}")
    for src_name, src in (("'# units:' line", meta.get("units")), ("units argument", units_arg)):
        if src is None:
            continue
        parsed = parse_units(src, where=src_name) if isinstance(src, str) else {
            k: v for k, v in parse_units(",".join(f"{a}={b}" for a, b in src.items()), where=src_name).items()
        }
        for q, u in parsed.items():
            if q not in seen:
                raise SloshshaperError(f"{src_name} gives a unit for {q}, but the file has no {q} column")
            if q in declared and declared[q][0] != u:
                raise SloshshaperError(
                    f"units disagree for {q}: {declared[q][1]} says {declared[q][0]}, {src_name} says {u}"
                )
            declared.setdefault(q, (u, src_name))
    for q, _ in hdr.cols:
        if q not in declared:
            name = names[seen[q] - 1]
            raise SloshshaperError(
                f"line {hdr.lineno}, column {seen[q]} {name!r}: no unit given; name it e.g. "
                f"'{name}_{next(iter(UNITS[q]))}', add '# units: {q}=...' or pass units "
                f"(accepted {accepted_units(q)})"
            )
    return declared


def _calibration(meta: Mapping[str, str], calibration: Calibration | None) -> Calibration:
    """The file's calibration lines, or the caller's calibration (which must agree with them)."""
    cal_file: dict[str, float] = {}
    for key in ("cart_cm_per_count", "level_cm_per_count"):
        if key in meta:
            try:
                cal_file[key] = float(meta[key].split()[0])
            except (ValueError, IndexError):
                raise SloshshaperError(f"'# {key}:' must be a number (cm/count), got {meta[key]!r}") from None
    if calibration is None:
        return Calibration(**cal_file)
    given = {
        "cart_cm_per_count": calibration.cart_cm_per_count,
        "level_cm_per_count": calibration.level_cm_per_count,
    }
    for key, v in cal_file.items():
        if not math.isclose(v, given[key], rel_tol=1e-12):
            raise SloshshaperError(
                f"calibration disagrees with the file: '# {key}: {v:g}' vs {given[key]:g}"
            )
    return calibration


def _read_rows(lines: list[str], hdr: _Header) -> tuple[np.ndarray, bool]:
    """The data rows below the header as an (n, columns) array, and whether commas were decimal."""
    ncol, sep, names = len(hdr.cols), hdr.sep, hdr.names
    if len(lines) - hdr.lineno > MAX_RUN_SAMPLES:
        n_rows = sum(1 for line in lines[hdr.lineno :] if line.strip())
        if n_rows > MAX_RUN_SAMPLES:
            raise SloshshaperError(
                f"{n_rows} data rows below the header (line {hdr.lineno}), above the limit of "
                f"{MAX_RUN_SAMPLES} samples per run; split the recording"
            )
    decimal_comma = False
    rows: list[list[float]] = []
    blank_at: int | None = None
    for j in range(hdr.lineno, len(lines)):
        line = lines[j]
        if not line.strip():
            blank_at = blank_at or j + 1
            continue
        if line.lstrip().startswith("#"):
            raise SloshshaperError(
                f"line {j + 1}: comment line inside the data; comments go above the header"
            )
        if blank_at is not None:
            raise SloshshaperError(
                f"line {blank_at}: blank line inside the data (more rows follow on line {j + 1})"
            )
        fields = line.split(sep)
        if len(fields) != ncol:
            raise SloshshaperError(f"line {j + 1}: {len(fields)} fields, the header has {ncol}")
        row = []
        for c, f in enumerate(fields):
            cname = names[c]
            if not f.strip():
                raise SloshshaperError(f"line {j + 1}, column {c + 1} {cname!r}: missing sample")
            if sep == ";" and "," in f and not decimal_comma:
                decimal_comma = True
            try:
                v = _parse_float(f, decimal_comma)
            except ValueError:
                raise SloshshaperError(
                    f"line {j + 1}, column {c + 1} {cname!r}: not a number: {f.strip()!r}"
                ) from None
            if not math.isfinite(v):
                raise SloshshaperError(
                    f"line {j + 1}, column {c + 1} {cname!r}: non-finite sample {f.strip()!r}"
                )
            row.append(v)
        rows.append(row)
    if len(rows) < 2:
        raise SloshshaperError(
            f"need at least 2 data rows below the header (line {hdr.lineno}), got {len(rows)}"
        )
    return np.array(rows), decimal_comma


def _to_si(
    data: np.ndarray,
    hdr: _Header,
    declared: Mapping[str, tuple[str, str]],
    calibration: Calibration,
    notes: list[str],
) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Time (s) and the :class:`Run` channels in SI; each conversion is noted; time must increase."""
    chans: dict[str, np.ndarray] = {}
    t = None
    for c, (q, _) in enumerate(hdr.cols):
        u = declared[q][0]
        factor = UNITS[q][u]
        col = data[:, c]
        if factor is None:  # counts
            k = calibration.cart_m_per_count if q in ("x", "x_cmd") else calibration.level_m_per_count
            cm = calibration.cart_cm_per_count if q in ("x", "x_cmd") else calibration.level_cm_per_count
            notes.append(f"{q}: encoder counts × {cm:g} cm/count")
            col = col * k
        elif factor != 1.0:
            notes.append(f"{q}: {u} → SI ×{factor:g}")
            col = col * factor
        if q == "t":
            t = col
        else:
            chans[FIELD_OF[q]] = col
    assert t is not None
    _check_time(t, hdr)
    return t, chans


def _check_time(t: np.ndarray, hdr: _Header) -> None:
    """Time strictly increasing, no step over :data:`MAX_GAP_RATIO` × the median, and a
    uniform grid of at most :data:`MAX_RUN_SAMPLES` samples; errors name the line and value."""
    steps = np.diff(t)
    ct = hdr.seen["t"]
    where = f"column {ct} {hdr.names[ct - 1]!r}"
    # data rows are consecutive lines (blank lines only trail, checked): row k is line hdr.lineno + 1 + k
    if np.any(steps <= 0):
        k = int(np.argmax(steps <= 0))
        raise SloshshaperError(
            f"line {hdr.lineno + 2 + k}, {where}: time must increase, got {t[k + 1]:.9g} s after {t[k]:.9g} s"
        )
    med = float(np.median(steps))
    k = int(np.argmax(steps))
    if steps[k] > MAX_GAP_RATIO * med:
        raise SloshshaperError(
            f"line {hdr.lineno + 2 + k}, {where}: time jumps from {t[k]:.9g} s to {t[k + 1]:.9g} s, "
            f"{steps[k] / med:.3g} × the median step {med:.6g} s (at most {MAX_GAP_RATIO:g} × is "
            "resampled); a corrupt timestamp or lost data"
        )
    count = float(t[-1] - t[0]) / med
    if not count < MAX_RUN_SAMPLES:
        raise SloshshaperError(
            f"line {hdr.lineno + t.size}, {where}: the run spans {t[0]:.9g} to {t[-1]:.9g} s, "
            f"{count:.6g} steps of the median {med:.6g} s, above the limit of {MAX_RUN_SAMPLES} samples"
        )


def _meta_float(meta: Mapping[str, str], key: str, arg: float | None) -> float | None:
    """A number from the ``# key:`` line and/or the caller; both given must agree."""
    v = None
    if key in meta:
        try:
            v = float(meta[key].split()[0])
        except (ValueError, IndexError):
            raise SloshshaperError(f"'# {key}:' must be a number, got {meta[key]!r}") from None
    if arg is not None:
        a = float(arg)
        if v is not None and not math.isclose(a, v, rel_tol=1e-9):
            raise SloshshaperError(f"{key} = {a:g} disagrees with the file's '# {key}: {v:g}'")
        v = a
    return v


def _run_shaper(meta: Mapping[str, str], shaper: Shaper | None) -> Shaper | None:
    """The shaper of the ``# shaper:`` line (JSON, impulse pairs or none) and/or the caller's."""
    sh = None
    if "shaper" in meta:
        s = meta["shaper"]
        if s.startswith("{"):
            try:
                sh = Shaper.from_dict(json.loads(check_json_nesting(s, "'# shaper:'")))
            except json.JSONDecodeError as exc:
                raise SloshshaperError(f"'# shaper:' is not valid JSON: {exc.msg}") from None
        elif s.lower() in ("none", "unshaped", ""):
            sh = Shaper([1.0], [0.0], name="unshaped")
        else:
            sh = parse_impulses(s)
    if shaper is not None:
        if sh is not None and sh != shaper:
            raise SloshshaperError(f"shaper argument {shaper!r} disagrees with the file's '# shaper:'")
        sh = shaper
    return sh


def _on_uniform_grid(
    t: np.ndarray, chans: dict[str, np.ndarray], notes: list[str], kw: dict[str, object]
) -> Run:
    """The :class:`Run` on a uniform grid: resampled above :data:`UNIFORM_RTOL` spread of the steps."""
    steps = np.diff(t)
    med = float(np.median(steps))
    if np.max(np.abs(steps - med)) > UNIFORM_RTOL * med:
        return resample_run(t, chans, med, None, notes=tuple(notes), **kw)
    # jitter below 0.1 %: put the samples on the exact grid (float noise of printed times
    # needs no interpolation; real jitter is interpolated and said so)
    grid = t[0] + med * np.arange(t.size)
    err = float(np.max(np.abs(grid - t)))
    if err > 1e-9 * med:
        chans = {k: np.interp(grid, t, v) for k, v in chans.items()}
        notes.append(f"time jitter up to {err:.3g} s interpolated onto the uniform {med:.6g} s grid")
    return Run(t_s=grid, notes=tuple(notes), **chans, **kw)  # type: ignore[arg-type]
