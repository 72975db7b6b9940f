"""What telasto injects into the job queue (``telasto_jobs``): the simulation runner and the assembly resolver.

The queue layer knows neither the solver nor the design library; it takes a ``Runner`` (worker) and a
``Resolver`` (submit) as arguments. These are telasto's, handed in by the CLI, the API and the studies.
"""

from __future__ import annotations

from telasto.jobs_glue.resolve import library_resolver
from telasto.jobs_glue.runner import simulate_runner

__all__ = ["library_resolver", "simulate_runner"]
