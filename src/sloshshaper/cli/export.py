"""``sloshshaper export``: a shaper JSON to what a controller runs.

::

    sloshshaper export SHAPER.json --format {json,csv,c,st} [--sample-rate HZ] [--out FILE]
                       [--profile SPEC] [--numeric {double,float,int32-q30,uint16-q16}]
                       [--name IDENT] [--json]

- ``json`` / ``csv`` / ``st`` print to stdout unless ``--out FILE`` is given;
- ``c`` needs ``--out PATH`` and writes ``PATH.h`` and ``PATH.c`` (a trailing ``.c`` or
  ``.h`` on PATH is dropped);
- ``c`` and ``st`` need ``--sample-rate``; ``json`` and ``csv`` add the grid rounding
  when it is given;
- ``--profile`` (``trapezoid:distance=0.6,v=0.5,a=2``, ``scurve:...,j=20``, ``csv:FILE``;
  needs ``--sample-rate``): ``csv`` writes the shaped setpoint table, ``json`` adds the
  shaped move's peaks and added time;
- ``--json`` prints one JSON object describing what was exported (files, rounding).

Bad input (malformed shaper file, sample rate too low for the shaper, a negative
amplitude for ``uint16-q16``, a missing option) is one line on stderr and exit 2.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from sloshshaper._errors import SloshshaperError, check_positive
from sloshshaper._files import check_files, write_files
from sloshshaper.cli._args import flag_words, parse_float
from sloshshaper.io.export import (
    FORMATS,
    NUMERIC_FORMATS,
    default_prefix,
    export_c,
    export_csv_impulses,
    export_csv_profile,
    export_json,
    export_st,
    load_shaper_file,
)

__all__ = ["add_parser", "run"]


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    p = subparsers.add_parser(
        "export",
        help="export a shaper as JSON, CSV, C99 or IEC 61131-3 Structured Text",
        description=(
            "Export a shaper (the JSON of `sloshshaper shaper NAME --json`) for a controller: "
            "impulse table, shaped setpoint table, C99 streaming filter, or ST function block."
        ),
    )
    p.add_argument("shaper_file", metavar="SHAPER.json", help="shaper JSON (sloshshaper shaper --json)")
    p.add_argument("--format", required=True, choices=FORMATS, help="what to write")
    p.add_argument(
        "--sample-rate", metavar="HZ", help="controller sample rate, Hz (needed for c, st, --profile)"
    )
    p.add_argument("--out", metavar="FILE", help="output file (for c: base path of PATH.h and PATH.c)")
    p.add_argument(
        "--profile",
        metavar="SPEC",
        help="move to shape: trapezoid:distance=0.6,v=0.5,a=2 | scurve:...,j=20 | csv:FILE",
    )
    p.add_argument(
        "--numeric",
        choices=tuple(NUMERIC_FORMATS),
        default="double",
        help="number format of generated code (c: all; st: double, float); default double",
    )
    p.add_argument(
        "--name", metavar="IDENT", help="C symbol prefix / ST block suffix (default from the shaper)"
    )
    p.add_argument("--json", action="store_true", help="print one JSON object describing the export")
    p.set_defaults(func=run)
    return p


def _sample_rate(args: argparse.Namespace, needed_for: str | None) -> float | None:
    if args.sample_rate is None:
        if needed_for:
            raise SloshshaperError(f"--sample-rate HZ is required for {needed_for}")
        return None
    return check_positive("--sample-rate", parse_float("--sample-rate", args.sample_rate), "Hz")


def _c_base(out: str) -> Path:
    p = Path(out)
    return p.with_suffix("") if p.suffix in (".c", ".h") else p


#: library terms of the export errors, as the flags of this command
FLAG_WORDS = {
    "numeric='double', 'float' or 'int32-q30'": "--numeric double, float or int32-q30",
    "numeric=": "--numeric",
    "sample_rate_hz=": "--sample-rate",
}


def run(args: argparse.Namespace) -> int:
    """Entry point of ``sloshshaper export``; library errors name the flags (:data:`FLAG_WORDS`)."""
    with flag_words(FLAG_WORDS):
        return _run(args)


def _run(args: argparse.Namespace) -> int:
    from sloshshaper.cli import print_json
    from sloshshaper.shapers.profiles import parse_profile_spec, shape_profile
    from sloshshaper.shapers.streaming import round_to_grid

    fmt = args.format
    if args.profile is not None and fmt not in ("csv", "json"):
        raise SloshshaperError(f"--profile applies to --format csv or json, not {fmt}")
    if args.numeric != "double" and fmt not in ("c", "st"):
        raise SloshshaperError(f"--numeric applies to --format c or st, not {fmt}")
    if fmt == "c" and not args.out:
        raise SloshshaperError("--format c needs --out PATH (writes PATH.h and PATH.c)")
    if fmt == "c" and _c_base(args.out).name in ("", ".", ".."):
        raise SloshshaperError(
            f"--out {args.out!r} names a directory; --format c needs a file base PATH "
            "(writes PATH.h and PATH.c)"
        )
    need = {"c": "--format c", "st": "--format st"}.get(fmt) or ("--profile" if args.profile else None)
    fs = _sample_rate(args, need)
    loaded = load_shaper_file(args.shaper_file)
    shaper = loaded.shaper
    profile = parse_profile_spec(args.profile) if args.profile is not None else None

    rounding = None
    if fs is not None:
        freq = loaded.freq_hz
        rounding = round_to_grid(shaper, fs, freq_hz=freq, zeta=(loaded.zeta or 0.0) if freq else None)
    summary: dict[str, Any] = {"format": fmt, "source": loaded.source, "files": []}
    if rounding is not None:
        summary["rounding"] = rounding.to_dict()

    outputs: list[tuple[Path | None, str]] = []
    if fmt == "json":
        shaped = shape_profile(profile, shaper, fs) if profile is not None else None
        obj = export_json(loaded, rounding, shaped)
        if shaped is not None:
            summary["profile"] = shaped.to_dict()
        text = json.dumps(obj, indent=2, allow_nan=False) + "\n"
        outputs.append((Path(args.out) if args.out else None, text))
    elif fmt == "csv":
        if profile is not None:
            shaped = shape_profile(profile, shaper, fs)
            summary["profile"] = shaped.to_dict()
            text = export_csv_profile(shaped)
        else:
            text = export_csv_impulses(shaper, rounding)
        outputs.append((Path(args.out) if args.out else None, text))
    elif fmt == "st":
        text = export_st(shaper, fs, name=args.name, numeric=args.numeric, loaded=loaded)
        outputs.append((Path(args.out) if args.out else None, text))
    else:
        base = _c_base(args.out)
        prefix = args.name or default_prefix(loaded.name or base.name)
        header, source = export_c(
            shaper, fs, prefix=prefix, numeric=args.numeric, header_name=f"{base.name}.h",
            source_name=f"{base.name}.c", loaded=loaded,
        )
        outputs += [(base.with_name(base.name + ".h"), header), (base.with_name(base.name + ".c"), source)]
        summary["prefix"] = prefix
        summary["numeric"] = args.numeric

    # Everything is rendered and every path checked before anything is written; the files
    # (PATH.h and PATH.c) appear together or not at all.
    files = [(path, text) for path, text in outputs if path is not None]
    check_files([path for path, _ in files], inputs=[args.shaper_file])
    for path, text in outputs:
        if path is None:
            if args.json:
                summary["text"] = text
            else:
                print(text, end="")
    write_files([(path, lambda p, text=text: p.write_text(text, encoding="utf-8")) for path, text in files])
    summary["files"] += [str(path) for path, _ in files]
    if args.json:
        print_json(summary)
    elif summary["files"]:
        for f in summary["files"]:
            print(f"wrote {f}")
        if rounding is not None:
            d = ", ".join(str(int(v)) for v in rounding.delays_samples)
            print(
                f"impulse delays [{d}] samples at {rounding.sample_rate_hz:g} Hz, "
                f"max time error {rounding.max_abs_time_error_s:.3g} s"
                + (
                    f", residual {rounding.residual_rounded:.3g} after rounding"
                    if rounding.residual_rounded is not None
                    else ""
                )
            )
    return 0
