"""Wrapping the track around a rig for display: the simulation core's wrapper, with a message on failure."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from telasto.sim_contract.rig import Type1Rig


@dataclass(frozen=True)
class WrapOutcome:
    """Segment poses (N, 3) when the track wraps, otherwise None and the reason to show."""

    poses: np.ndarray | None
    message: str = ""


def wrap_for_view(rig: Type1Rig) -> WrapOutcome:
    """Call ``telasto.sim.wrapper.wrap_track``; a rig that cannot be wrapped is reported, not raised."""
    try:
        from telasto.sim.wrapper import WrapError, wrap_track
    except ImportError:
        return WrapOutcome(None, "the track wrapper (telasto.sim.wrapper) is not installed")
    try:
        wrap = wrap_track(rig)
    except WrapError as exc:
        mismatch = getattr(exc, "mismatch_mm", None)
        extra = f" (length mismatch {mismatch:.1f} mm)" if isinstance(mismatch, int | float) else ""
        return WrapOutcome(None, f"the track does not wrap{extra}: {exc}")
    return WrapOutcome(np.asarray(wrap.segment_poses, dtype=float))
