"""One-sided springs of the full vehicle (limiter straps, bump stops, travel limits) as compiled connectors.

A one-sided spring acts along the line between two position markers: a ``tension`` element (strap, rope,
rebound limiter) pulls only while the distance L exceeds its free length L0, F = k (L - L0) + d L';
a ``compression`` element (bump stop, travel stop) pushes only while L < L0, F = k (L0 - L) - d L'. The
damping acts only while engaged and never makes the element pull against its sense (Adams BUMPSTOP and
REBOUNDSTOP without their force tables). The law is an Exudyn symbolic user function, compiled in C++,
shared by every element of the same sense: no Python in the time step. SI: N, m, s.
"""

from __future__ import annotations

from typing import Any, Literal

from telasto.sim.engine import eii

Sense = Literal["tension", "compression"]


def one_sided_force_n(sense: Sense, k: float, d: float, stretch_m: Any, rate_m_s: Any, ops: Any) -> Any:
    """Tension-positive force of a one-sided spring at ``stretch_m`` = L - L0 and ``rate_m_s`` = L'.

    ``ops`` supplies ``max`` and ``min`` (``exudyn.symbolic`` in the model, the ``builtins`` for floats), so the
    law is written once; a comparison is 1 or 0 in both."""
    if sense == "tension":
        return ops.max((stretch_m > 0.0) * (k * stretch_m + d * rate_m_s), 0.0)
    return ops.min((stretch_m < 0.0) * (k * stretch_m + d * rate_m_s), 0.0)


class OneSidedSprings:
    """Factory of one-sided spring connectors in one system; keep it alive as long as the system runs."""

    def __init__(self, mbs: Any) -> None:
        self.mbs = mbs
        self._laws: dict[Sense, Any] = {}

    def add(
        self,
        marker_i: Any,
        marker_j: Any,
        stiffness_n_per_m: float,
        damping_ns_per_m: float,
        free_length_m: float,
        sense: Sense,
    ) -> Any:
        """A one-sided spring between two position markers; returns its object index (Force = the tension)."""
        if stiffness_n_per_m < 0 or damping_ns_per_m < 0 or free_length_m < 0:
            raise ValueError("one-sided spring: stiffness, damping and free length must be >= 0")
        return self.mbs.AddObject(
            eii.ObjectConnectorSpringDamper(
                markerNumbers=[marker_i, marker_j],
                referenceLength=free_length_m,
                stiffness=stiffness_n_per_m,
                damping=damping_ns_per_m,
                springForceUserFunction=self._law(sense),
            )
        )

    def _law(self, sense: Sense) -> Any:
        if sense not in self._laws:
            self._laws[sense] = _compile(self.mbs, sense)
        return self._laws[sense]


def _compile(mbs: Any, sense: Sense) -> Any:
    """The compiled springForceUserFunction of one sense; k and d come from each connector's own fields."""
    from exudyn.advancedUtilities import CreateSymbolicUserFunction

    from telasto.sim.engine import exu as exudyn

    esym: Any = exudyn.symbolic  # type: ignore[attr-defined]  # compiled module, not in the stubs

    def force(
        mbs: Any, t: Any, itemNumber: Any, deltaL: Any, deltaL_t: Any, stiffness: Any, damping: Any, force: Any
    ) -> Any:
        return one_sided_force_n(sense, stiffness, damping, deltaL, deltaL_t, esym)

    return CreateSymbolicUserFunction(mbs, force, "springForceUserFunction", itemTypeName="ObjectConnectorSpringDamper")
