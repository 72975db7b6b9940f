"""A belt of rigid pitches on an N-tooth sprocket: the regular N-gon's radii (docs/physics.md, "Drive").

The resolution of a design (``telasto.library.to_rig``) and the interactive design view need them without the
tooth kernel of ``telasto.sim.sprocket``, which meshes the teeth. Lengths in m.
"""

from __future__ import annotations

import math


def pitch_radius_m(pitch_m: float, teeth: int) -> float:
    """Radius of the circle through the joints of a belt of ``pitch_m`` wrapped on ``teeth`` teeth (m)."""
    return pitch_m / (2.0 * math.sin(math.pi / teeth))


def effective_radius_m(pitch_m: float, teeth: int) -> float:
    """Track speed / sprocket angular speed of a meshing belt: N p / (2 pi) (m)."""
    return teeth * pitch_m / (2.0 * math.pi)
