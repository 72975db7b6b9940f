"""Every table of telasto: importing this module makes ``Base.metadata`` complete (Alembic, tests)."""

from __future__ import annotations

from telasto.db import models_auth, models_jobs, models_library, models_security, models_studies, models_uncertainty
from telasto.db.base import Base

__all__ = [
    "Base",
    "models_auth",
    "models_jobs",
    "models_library",
    "models_security",
    "models_studies",
    "models_uncertainty",
]
