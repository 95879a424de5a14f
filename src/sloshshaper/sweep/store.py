"""The result store of a sweep: one Parquet file per chunk, tied to the spec by its hash.

Why Parquet (via pyarrow) rather than Zarr: the results are a table — one row per simulated
move, columns of mixed types (the cell, the shaper, the varied parameters, floats and
booleans) — which is what a columnar table format is for, and one immutable file per chunk
is the natural unit of resume: a chunk is either wholly there (its file exists and carries
the spec's hash) or not at all. Files are written under a temporary name and renamed into
place (:func:`os.replace`, atomic on POSIX), so a crash, a killed node or Ctrl-C loses at most
the chunks in flight, never leaves half a chunk. The directory reads as one dataset in
pandas (``pd.read_parquet(DIR / "chunks")``), polars and duckdb with no sloshshaper installed.

Layout of ``DIR``::

    manifest.json             spec hash, the spec itself, the resolved shapers, column meanings
    chunks/chunk-000000.parquet ...   (file metadata: sloshshaper.spec_sha256, sloshshaper.chunk)
    summary.json, atlas/*.png written when the sweep is complete
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import numpy as np

from sloshshaper._errors import SloshshaperError

__all__ = ["MANIFEST_NAME", "SweepStore"]

MANIFEST_NAME = "manifest.json"
_HASH_KEY = b"sloshshaper.spec_sha256"
_CHUNK_KEY = b"sloshshaper.chunk"
_FORMAT = 1


def _chunk_name(k: int) -> str:
    return f"chunk-{k:06d}.parquet"


class SweepStore:
    """A sweep's directory: its manifest and the chunks already computed.

    Parameters
    ----------
    root : pathlib.Path
        The directory (created on :meth:`create`).
    spec_sha256 : str
        The spec's hash (:meth:`~sloshshaper.sweep.SweepSpec.sha256`).
    """

    def __init__(self, root: str | os.PathLike[str], spec_sha256: str) -> None:
        self.root = Path(root)
        self.spec_sha256 = spec_sha256
        self.chunks_dir = self.root / "chunks"

    # ------------------------------------------------------------------ manifest
    def manifest(self) -> dict[str, Any] | None:
        """The manifest, None when the directory holds none; refuses another spec's store.

        Returns
        -------
        dict or None

        Raises
        ------
        SloshshaperError
            If the directory exists and is not a sweep store, or is the store of another spec.
        """
        path = self.root / MANIFEST_NAME
        if not path.exists():
            if self.root.exists() and any(self.root.iterdir()):
                raise SloshshaperError(
                    f"{self.root} is not empty and holds no sweep manifest: give another --out"
                )
            return None
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError) as exc:
            raise SloshshaperError(f"cannot read the sweep manifest {path}: {exc}") from None
        other = data.get("spec_sha256") if isinstance(data, dict) else None
        if other != self.spec_sha256:
            raise SloshshaperError(
                f"{self.root} holds the results of another sweep spec (sha256 {str(other)[:12]}…, this spec "
                f"{self.spec_sha256[:12]}…): give another --out, or delete that directory to start over"
            )
        return data

    def create(self, manifest: dict[str, Any]) -> None:
        """Write the manifest (atomically) and the chunk directory.

        Parameters
        ----------
        manifest : dict
            JSON-ready; ``spec_sha256`` and ``format`` are added.
        """
        from sloshshaper._files import write_json

        self.chunks_dir.mkdir(parents=True, exist_ok=True)
        write_json(
            self.root / MANIFEST_NAME, {"format": _FORMAT, "spec_sha256": self.spec_sha256, **manifest}
        )

    # ------------------------------------------------------------------ chunks
    def done(self) -> set[int]:
        """The chunks stored with this spec's hash (temporaries of a killed run are removed).

        Returns
        -------
        set of int

        Raises
        ------
        SloshshaperError
            If a chunk file carries another spec's hash.
        """
        import pyarrow.parquet as pq

        out: set[int] = set()
        if not self.chunks_dir.is_dir():
            return out
        for p in sorted(self.chunks_dir.iterdir()):
            if p.name.startswith(".tmp-"):
                p.unlink(missing_ok=True)
                continue
            if not (p.name.startswith("chunk-") and p.suffix == ".parquet"):
                continue
            meta = pq.read_schema(p).metadata or {}
            if meta.get(_HASH_KEY, b"").decode() != self.spec_sha256:
                raise SloshshaperError(
                    f"{p} was written by another sweep spec: delete {self.root} to start over"
                )
            out.add(int(meta[_CHUNK_KEY]))
        return out

    def write_chunk(self, k: int, columns: dict[str, np.ndarray]) -> Path:
        """Store chunk ``k`` (temporary file, then :func:`os.replace`).

        Parameters
        ----------
        k : int
        columns : dict
            ``{name: (rows,) ndarray}``.

        Returns
        -------
        pathlib.Path
            The chunk file.
        """
        import pyarrow as pa
        import pyarrow.parquet as pq

        table = pa.table({n: pa.array(v) for n, v in columns.items()})
        table = table.replace_schema_metadata(
            {_HASH_KEY: self.spec_sha256.encode(), _CHUNK_KEY: str(k).encode()}
        )
        target = self.chunks_dir / _chunk_name(k)
        tmp = self.chunks_dir / f".tmp-{os.getpid()}-{_chunk_name(k)}"
        try:
            pq.write_table(table, tmp)
            os.replace(tmp, target)
        finally:
            tmp.unlink(missing_ok=True)
        return target

    def read(self) -> dict[str, np.ndarray]:
        """Every stored row, chunk by chunk in chunk order, as numpy columns.

        Returns
        -------
        dict
            ``{name: (rows,) ndarray}``.
        """
        import pyarrow as pa
        import pyarrow.parquet as pq

        files = sorted(self.chunks_dir.glob("chunk-*.parquet"))
        if not files:
            return {}
        table = pa.concat_tables([pq.read_table(p) for p in files])
        return {n: table.column(n).to_numpy(zero_copy_only=False) for n in table.column_names}
