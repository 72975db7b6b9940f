"""What a study of one base assembly can vary: the study builder's menu (``GET /api/studies/axes``).

The same catalogue a study is validated against (``bridge.catalogue``): each subsystem's template parameters
with unit, bounds and the base's current value, and each contact with its current material; the materials
the library holds are the values a contact may take.
"""

from __future__ import annotations

from typing import Any

from sqlalchemy.orm import Session

from telasto.studies import bridge
from telasto.studies.service import _load_base, library_store
from telasto.studies.variants import CONTACTS


def study_axes(session: Session, user: str, assembly: str, revision: int | None = None) -> dict[str, Any]:
    """Parameters and contacts of ``assembly`` a variant may change, as ``path`` keys of a variant's changes."""
    store = library_store(session, user)
    base = _load_base(store, assembly, revision)
    catalogue = bridge.catalogue(store, base)
    parameters = [
        {
            "path": f"{role}.{name}",
            "role": role,
            "name": name,
            "template": sub.template,
            "kind": decl.kind,
            "unit": decl.unit,
            "min": decl.minimum,
            "max": decl.maximum,
            "value": catalogue.current.get(f"{role}.{name}"),
        }
        for role, sub in sorted(catalogue.subsystems.items())
        for name, decl in sorted(sub.parameters.items())
    ]
    contacts = [
        {
            "path": f"{role}.{CONTACTS}.{name}",
            "role": role,
            "name": name,
            "value": catalogue.current.get(f"{role}.{CONTACTS}.{name}"),
        }
        for role, sub in sorted(catalogue.subsystems.items())
        for name in sorted(sub.contacts)
    ]
    return {
        "assembly": assembly,
        "revision": base.revision,
        "parameters": parameters,
        "contacts": contacts,
        "materials": sorted(catalogue.materials),
    }
