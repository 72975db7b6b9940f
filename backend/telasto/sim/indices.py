"""Named types for Exudyn item indices, so the model builders say what they pass around instead of ``Any``.

``mbs.AddNode``, ``AddObject``, ``AddMarker``, ``AddLoad`` and ``AddSensor`` return a ``NodeIndex``,
``ObjectIndex``, ``MarkerIndex``, ``LoadIndex`` or ``SensorIndex`` (Exudyn 1.13's ``exudyn/__init__.pyi``).
The stubs import those classes from the compiled module, which they do not describe, so to mypy they are
``Any``. Here each kind is an opaque class of its own for the type checker: a node index cannot be passed where
a marker index is expected, and ``int(index)`` is the item number, as in Exudyn.

A leaf: it imports no Exudyn (the wrapper and the placement, which load no solver, may use it). At run time the
values are Exudyn's own index objects; these names serve annotations only.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

__all__ = ["LoadIndex", "MarkerIndex", "NodeIndex", "ObjectIndex", "SensorIndex"]

if TYPE_CHECKING:

    class _ItemIndex:
        def __int__(self) -> int: ...

    class NodeIndex(_ItemIndex):
        """A node (``mbs.AddNode``): the coordinates, e.g. a rigid 2D body's x, z (m) and angle (rad)."""

    class ObjectIndex(_ItemIndex):
        """An object (``mbs.AddObject``): a body, a connector (spring-damper, joint) or the ground."""

    class MarkerIndex(_ItemIndex):
        """A marker (``mbs.AddMarker``): where a connector or a load acts on a body or a node coordinate."""

    class LoadIndex(_ItemIndex):
        """A load (``mbs.AddLoad``): a force or torque on a marker; its value may change during the run."""

    class SensorIndex(_ItemIndex):
        """A sensor (``mbs.AddSensor``): an output variable of an item, stored internally."""

else:  # Exudyn's index objects at run time; no annotation is evaluated (postponed annotations)
    NodeIndex = ObjectIndex = MarkerIndex = LoadIndex = SensorIndex = object
