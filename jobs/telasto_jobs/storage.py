"""Result files: Parquet encoding of a run's time series and poses, and the ``ResultStore`` that keeps them.

A worker encodes its results into Parquet bytes and hands them to the database with the final state (no shared
file system). The server's store materialises those bytes as files on first use and serves them from there.
"""

from __future__ import annotations

import io
import logging
import os
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any, Literal, Protocol, get_args

import numpy as np
import pyarrow as pa
import pyarrow.csv as pacsv
import pyarrow.parquet as pq
from sqlalchemy.orm import Session
from telasto.db.models_jobs import JobResult

ResultKind = Literal["series", "poses"]
LOG = logging.getLogger("telasto.jobs.storage")


def encode_series(series: Mapping[str, Any]) -> bytes:
    """Time series (equal-length 1-D arrays, ``time_s`` first) as one Parquet table."""
    columns = {name: np.asarray(values, dtype=np.float64) for name, values in series.items()}
    return _to_parquet(pa.table(columns))


def encode_poses(times_s: Any, poses: Any, body_names: list[str] | None = None, body_poses: Any = None) -> bytes:
    """Poses in long form: one row per (time, segment) with x_m, z_m, angle_rad (segments (M, N, 3)).

    A full-vehicle run adds one row per (time, body) of ``body_poses`` (M, B, 3) with ``segment = -1`` and the
    body's name in ``body`` (empty for the segment rows), after the segment rows."""
    times = np.asarray(times_s, dtype=np.float64).reshape(-1)
    frames = np.asarray(poses, dtype=np.float64)
    n_segments = int(frames.shape[1]) if frames.ndim == 3 and len(times) else 0
    flat = frames.reshape(len(times) * n_segments, 3) if n_segments else np.zeros((0, 3))
    names = list(body_names or [])
    bodies = np.asarray(body_poses if body_poses is not None else np.zeros((0, 0, 3)), dtype=np.float64)
    if not names or bodies.shape != (len(times), len(names), 3):
        names, bodies = [], np.zeros((0, 0, 3))
    body_flat = bodies.reshape(-1, 3)
    table = pa.table(
        {
            "time_s": np.concatenate([np.repeat(times, n_segments), np.repeat(times, len(names))]),
            "segment": np.concatenate(
                [np.tile(np.arange(n_segments, dtype=np.int32), len(times)), np.full(len(body_flat), -1, np.int32)]
            ),
            "x_m": np.concatenate([flat[:, 0], body_flat[:, 0]]),
            "z_m": np.concatenate([flat[:, 1], body_flat[:, 1]]),
            "angle_rad": np.concatenate([flat[:, 2], body_flat[:, 2]]),
            "body": pa.array([""] * len(flat) + names * len(times), pa.string()),
        }
    )
    return _to_parquet(table)


def _to_parquet(table: pa.Table) -> bytes:
    sink = io.BytesIO()
    pq.write_table(table, sink, compression="zstd")
    return sink.getvalue()


def read_table(data: bytes) -> pa.Table:
    return pq.read_table(io.BytesIO(data))


def parquet_to_csv(data: bytes) -> bytes:
    sink = io.BytesIO()
    pacsv.write_csv(read_table(data), sink)
    return sink.getvalue()


class ResultStore(Protocol):
    """Where finished runs' Parquet files live."""

    def get(self, job_id: int, kind: ResultKind) -> bytes | None: ...

    def put(self, job_id: int, kind: ResultKind, data: bytes) -> None: ...


class LocalResultStore:
    """A folder of ``<job_id>.<kind>.parquet`` files (default ``storage/results/``)."""

    def __init__(self, root: Path) -> None:
        self.root = root

    def path(self, job_id: int, kind: ResultKind) -> Path:
        """The file of one result; only a job id (an int) and a known kind ever become part of the name."""
        if isinstance(job_id, bool) or not isinstance(job_id, int) or job_id < 1:
            raise ValueError(f"job_id: a result file is named by a positive integer id, got {job_id!r}")
        if kind not in get_args(ResultKind):
            raise ValueError(f"kind: one of {', '.join(get_args(ResultKind))}, got {kind!r}")
        return self.root / f"{job_id}.{kind}.parquet"

    def get(self, job_id: int, kind: ResultKind) -> bytes | None:
        path = self.path(job_id, kind)
        return path.read_bytes() if path.exists() else None

    def put(self, job_id: int, kind: ResultKind, data: bytes) -> None:
        """Atomic: write a temporary file in the same folder, fsync, rename over the final name."""
        final = self.path(job_id, kind)  # checks the id and the kind before anything is written
        self.root.mkdir(parents=True, exist_ok=True)
        fd, tmp_name = tempfile.mkstemp(dir=self.root, prefix=f".{job_id}.{kind}.", suffix=".tmp")
        try:
            with os.fdopen(fd, "wb") as handle:
                handle.write(data)
                handle.flush()
                os.fsync(handle.fileno())
            os.replace(tmp_name, final)
        except BaseException:
            Path(tmp_name).unlink(missing_ok=True)
            raise


def load_result(session: Session, store: ResultStore, job_id: int, kind: ResultKind) -> bytes | None:
    """The result bytes from the store, materialised from the database row the first time."""
    cached = store.get(job_id, kind)
    if cached is not None:
        return cached
    row = session.get(JobResult, job_id)
    if row is None:
        return None
    data = row.series_parquet if kind == "series" else row.poses_parquet
    try:
        store.put(job_id, kind, data)
    except OSError as exc:  # a full or broken results folder: the database copy is served, nothing is lost
        LOG.error("job %s: %s result not kept in the store (%s); served from the database", job_id, kind, exc)
    return data
