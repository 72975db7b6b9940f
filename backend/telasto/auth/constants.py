"""Names of team mode that several layers share, as plain constants (a leaf: imports nothing).

The fixed projects (ids and names of the rows ``telasto.auth.service`` keeps) and the credential's carriers on a
request: the API reads them (``telasto.api.deps``), the viewer passes them on (``telasto.viewer.identity``), the
database defaults to the default project (``telasto.db.models_library``).
"""

from __future__ import annotations

BUILTIN_PROJECT_ID = 1  # the built-in designs: readable by everyone, written by nobody
DEFAULT_PROJECT_ID = 2
BUILTIN_PROJECT = "builtin"
DEFAULT_PROJECT = "default"

USER_HEADER = "X-Telasto-User"  # the local user's label in embedded mode
SESSION_COOKIE = "telasto_session"  # the log-in cookie of the pages
BEARER = "bearer "  # the Authorization scheme of a token, compared lower-case
