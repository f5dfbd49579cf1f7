"""A sweep's results on disk: Parquet part files written as points finish, and the final table.

    DIR/sweep.json          the spec, code version, vehicle, track, models, speeds, counts
    DIR/parts/<id>.parquet  rows of a chunk of points (written to a temporary name, then renamed)
    DIR/results.parquet     all rows, at the end (atomically); DIR/results.csv with csv=True

The table on disk is always a set of complete points: a rerun reads the parts' point_key column
(:meth:`Store.done_keys`) and computes only the rest. :func:`load` reads it as a DataFrame.
"""

from __future__ import annotations

import hashlib
import io
import json
from pathlib import Path

import numpy as np

from carriage.atomic import write_bytes, write_json

from .. import output

from .point import COLUMNS, STRING_COLUMNS

IDENTITY = ("parameters", "spec", "vehicle_sha256", "track", "models", "speeds_kmh", "grid", "code_version")
"""sweep.json entries that must agree for a rerun into the same folder."""


def _schema(param_names):
    import pyarrow as pa

    fields = [pa.field(n, pa.float64()) for n in param_names]
    fields += [pa.field(c, pa.string() if c in STRING_COLUMNS else pa.float64()) for c in COLUMNS]
    return pa.schema(fields)


def _parquet_bytes(table) -> bytes:
    import pyarrow.parquet as pq

    buf = io.BytesIO()
    pq.write_table(table, buf)
    return buf.getvalue()


class Store:
    """The results folder of one sweep; :meth:`open` checks that it holds this sweep or nothing."""

    def __init__(self, out, manifest: dict, *, retry_failed: bool = False):
        self.out = Path(out)
        self.parts = self.out / "parts"
        self.manifest = dict(manifest)
        self.param_names = tuple(manifest["parameters"])
        self.schema = _schema(self.param_names)
        self.retry = self.failed_keys() if retry_failed else set()
        """Keys of failed points to compute again: not done, and their old rows dropped once the
        new ones are written (:meth:`write_part`)."""

    @classmethod
    def open(cls, out, manifest: dict, *, retry_failed: bool = False) -> "Store":
        """The store for ``manifest`` (JSON-able: at least the :data:`IDENTITY` entries) in ``out``;
        ValueError if ``out`` holds another sweep or is not a folder. Nothing is written here: a
        run refused after this (e.g. by the engine) leaves the folder as it was. ``retry_failed``:
        the points that failed before count as not done (:attr:`retry`)."""
        out = output.check(out, COMMAND, owns=owns)
        old = out / "sweep.json"
        if old.exists():
            try:
                prev = json.loads(old.read_text(encoding="utf-8"))
            except (OSError, ValueError) as e:
                raise ValueError(f"--out {str(out)!r}: its sweep.json cannot be read ({e}): use another folder") from None
            diff = [k for k in IDENTITY if prev.get(k) != json.loads(json.dumps(manifest.get(k)))]
            if diff:
                raise ValueError(f"--out {str(out)!r} holds the results of another sweep (different "
                                 f"{', '.join(diff)}): use another folder, or remove it")
        return cls(out, manifest, retry_failed=retry_failed)

    def _begin(self) -> None:
        """Before the first part is written: the folder, and sweep.json unless the folder has one
        (a rerun's, whose counts stay until :meth:`finish` writes the new ones)."""
        self.parts.mkdir(parents=True, exist_ok=True)
        if not (self.out / output.MARKER).exists():
            output.mark(self.out, COMMAND, [])
        if not (self.out / "sweep.json").exists():
            write_json(self.out / "sweep.json", self.manifest)

    # --- reading ----------------------------------------------------------------------------
    def part_files(self) -> list[Path]:
        return sorted(self.parts.glob("*.parquet")) if self.parts.is_dir() else []

    def done_keys(self) -> set[str]:
        """Point keys already on disk (only the point_key column of each part is read), less those
        to compute again (:attr:`retry`)."""
        import pyarrow.parquet as pq

        keys: set[str] = set()
        for f in self.part_files():
            keys.update(pq.read_table(f, columns=["point_key"]).column(0).to_pylist())
        return keys - self.retry

    def failed_keys(self) -> set[str]:
        """Keys of the points on disk with a failed row (validation.sweep.outcome.failed: an error
        other than null or "")."""
        import pyarrow.parquet as pq

        keys: set[str] = set()
        for f in self.part_files():
            t = pq.read_table(f, columns=["point_key", "error"])
            keys.update(k for k, e in zip(t.column(0).to_pylist(), t.column(1).to_pylist()) if e)
        return keys

    def _drop_retried(self, keys: set[str], new: Path) -> None:
        """Remove the old rows of retried points ``keys`` from every part but ``new`` (each part
        rewritten atomically, or removed when nothing is left in it)."""
        import pyarrow.compute as pc
        import pyarrow.parquet as pq

        for f in self.part_files():
            if f == new:
                continue
            t = pq.read_table(f)
            old = pc.is_in(t.column("point_key"), value_set=_strings(sorted(keys)))
            if not pc.any(old).as_py():
                continue
            kept = t.filter(pc.invert(old))
            if kept.num_rows:
                write_bytes(f, _parquet_bytes(kept))
            else:
                f.unlink()
        self.retry -= keys

    # --- writing ----------------------------------------------------------------------------
    def write_part(self, rows: list[dict]) -> Path | None:
        """Write the rows of whole points as one part, atomically; its name from their keys."""
        import pyarrow as pa

        if not rows:
            return None
        keys = sorted({r["point_key"] for r in rows})
        name = hashlib.sha256("\n".join(keys).encode()).hexdigest()[:16]
        cols = {f.name: [r.get(f.name) for r in rows] for f in self.schema}
        table = pa.Table.from_pydict(cols, schema=self.schema)
        self._begin()
        path = write_bytes(self.parts / f"{name}.parquet", _parquet_bytes(table))
        retried = self.retry.intersection(keys)
        if retried:
            self._drop_retried(retried, path)
        return path

    def write(self, rows: list[dict], name: str | None = None) -> Path | None:
        """The distributed engine's write: one part per chunk (named from its keys, as write_part)."""
        return self.write_part(rows)

    def finish(self, counts: dict, *, csv: bool = False):
        """sweep.json with the counts; results.parquet of all rows (and results.csv), atomically."""
        self._begin()
        df = load_parts(self.out, self.schema)
        write_bytes(self.out / "results.parquet", _parquet_bytes(_table(df, self.schema)))
        if csv:
            write_bytes(self.out / "results.csv", df.to_csv(index=False).encode("utf-8"))
        self.manifest["counts"] = {**counts, "rows": int(len(df))}
        write_json(self.out / "sweep.json", self.manifest)
        return df


def _strings(values):
    import pyarrow as pa

    return pa.array(values, pa.string())


def _table(df, schema):
    import pyarrow as pa

    return pa.Table.from_pandas(df, schema=schema, preserve_index=False)


COMMAND = "sweep"
FILES = ("sweep.json", "results.parquet", "results.csv", "sweep.html", "sweep_maps.json")
"""What a sweep writes at the top of its folder; and parts/*.parquet, figures/*.png (:func:`owns`)."""


def owns(rel: str) -> bool:
    """Whether a file of a sweep folder (path relative to it) is one a sweep writes (its marker
    lists none: the parts come and go with the run; validation.output)."""
    folder, _, name = rel.rpartition("/")
    return (rel in FILES or (folder == "parts" and (name.endswith(".parquet") or name.endswith(".tmp")))
            or (folder == "figures" and name.endswith(".png")))


def load_parts(out, schema=None):
    """All rows of the part files as a DataFrame (a point written twice kept once); with
    ``schema``, a column no part has (``note``, in parts written before it existed) null."""
    import pandas as pd
    import pyarrow as pa
    import pyarrow.parquet as pq

    files = sorted((Path(out) / "parts").glob("*.parquet"))
    if not files:
        return schema.empty_table().to_pandas() if schema is not None else pd.DataFrame()
    table = pa.concat_tables([pq.read_table(f) for f in files], promote_options="default")
    df = table.to_pandas()
    # a point written twice (a retried point whose old part was not yet rewritten): its computed
    # rows before its failed ones
    failed = df["error"].notna() & (df["error"].astype(str) != "")
    order = np.argsort(~failed.to_numpy(), kind="stable")
    df = df.iloc[order].drop_duplicates(subset=["point_key", "model", "speed_kmh"], keep="last")
    df = df.sort_index().reset_index(drop=True)
    missing = {} if schema is None else {f.name: None for f in schema if f.name not in df.columns}
    return df.assign(**missing) if missing else df


def load(out):
    """The results of a sweep folder as a pandas DataFrame: results.parquet when it is complete
    (written at the end), else the part files written so far."""
    import pandas as pd

    out = Path(out)
    if not (out / "sweep.json").exists():
        raise ValueError(f"{str(out)!r} is not a sweep folder (no sweep.json)")
    final = out / "results.parquet"
    parts = sorted((out / "parts").glob("*.parquet"))
    if final.exists() and all(p.stat().st_mtime <= final.stat().st_mtime for p in parts):
        return pd.read_parquet(final)
    return load_parts(out)
