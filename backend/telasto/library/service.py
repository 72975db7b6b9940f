"""The design-library service layer: create, revise, read, list, diff, delete, import, export, resolve.

Routes never commit; these functions do (one transaction per call, nothing half-written on error).
Revisions are immutable; an update names the revision it was based on and gets ``ConflictError`` when stale.
Every query is scoped by the session's ``telasto.auth.access.Scope``: a name is looked up in the request's
project, then in the built-in project; an item of a project the principal cannot read does not exist (404),
one it can read but not change is refused (403).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from datetime import UTC, datetime
from typing import Any, Literal, cast, overload

from pydantic import ValidationError
from sqlalchemy import func, select
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session, contains_eager
from sqlalchemy.orm.attributes import set_committed_value

from telasto.auth.access import READ, SYSTEM_SCOPE, WRITE, scope_of
from telasto.auth.constants import BUILTIN_PROJECT_ID
from telasto.db.models_library import DesignItem, DesignReference, DesignRevision
from telasto.library.canonical import content_hash, spec_to_dict
from telasto.library.diff import diff_specs
from telasto.library.errors import ConflictError, InvalidSpecError, LibraryError, NotFoundError
from telasto.library.resolve import (
    MissingSpecError,
    ResolutionError,
    StoredSpec,
    resolve_assembly,
    resolve_subsystem,
)
from telasto.library.specs import KIND_OF_TYPE, AssemblySpec, Spec, SubsystemSpec, TemplateBase, parse_spec
from telasto.library.to_rig import rig_from_resolved
from telasto.sim_contract.rig import Type1Rig
from telasto.sim_contract.vehicle_rig import VehicleRig

KINDS = tuple(KIND_OF_TYPE.values())
SEED_USER = "seed"  # telasto.library.seed.SEED_USER (that module imports this one)


class ForbiddenError(LibraryError):
    status_code = 403


@dataclass(frozen=True)
class Page:
    items: list[DesignRevision]
    total: int


class DatabaseSource:
    """``SpecSource`` over the database, for ``telasto.library.resolve``."""

    def __init__(self, session: Session) -> None:
        self.session = session

    def get(self, kind: str, name: str, revision: int | None = None) -> StoredSpec:
        try:
            row = get_revision(self.session, kind, name, revision)
        except NotFoundError as exc:
            raise MissingSpecError(kind, exc.message) from exc
        return StoredSpec(spec=parse_spec(row.spec), revision=row.revision, content_hash=row.content_hash)


def check_kind(kind: str) -> None:
    if kind not in KINDS:
        raise NotFoundError(f"unknown kind '{kind}' (one of {', '.join(KINDS)})", "kind")


def validate_spec(data: Any, kind: str | None = None) -> Spec:
    """Parse ``data`` into a spec (422 naming the field path) and check it is of ``kind``."""
    try:
        spec = parse_spec(data)
    except ValidationError as exc:
        raise InvalidSpecError.from_validation(exc) from exc
    if kind is not None and KIND_OF_TYPE[spec.type] != kind:
        raise InvalidSpecError(f"a {spec.type} spec cannot be stored under {kind}", "type")
    return spec


def references_of(spec: Spec) -> list[tuple[str, str]]:
    """(kind, name) of every spec this one names."""
    if isinstance(spec, TemplateBase):
        return sorted({("materials", contact.material) for contact in spec.contacts.values()})
    if isinstance(spec, SubsystemSpec):
        return [("templates", spec.based_on)]
    if isinstance(spec, AssemblySpec):
        refs = {("subsystems", ref.name) for ref in spec.subsystems.values()}
        return sorted(refs | {("subsystems", spec.test_rig.name)})
    return []


def check_references(session: Session, spec: Spec) -> None:
    """Every referenced spec exists and resolves (subsystem values in bounds, assembly mounts resolved)."""
    source = DatabaseSource(session)
    for kind, name in references_of(spec):
        try:
            _item(session, kind, name)
        except NotFoundError:
            raise InvalidSpecError(
                f"references {kind[:-1]} '{name}', which does not exist", _ref_path(spec, name)
            ) from None
    try:
        if isinstance(spec, SubsystemSpec):
            resolve_subsystem(source, spec, role="")
        elif isinstance(spec, AssemblySpec):
            _resolve_unsaved_assembly(session, spec)
    except ResolutionError as exc:
        raise InvalidSpecError(exc.reason, exc.path.strip(".")) from exc


def _ref_path(spec: Spec, name: str) -> str:
    if isinstance(spec, TemplateBase):
        return next(f"contacts.{key}.material" for key, c in spec.contacts.items() if c.material == name)
    if isinstance(spec, SubsystemSpec):
        return "based_on"
    if isinstance(spec, AssemblySpec):
        roles = [f"subsystems.{role}" for role, ref in spec.subsystems.items() if ref.name == name]
        return roles[0] if roles else "test_rig"
    return ""


class _WithAssembly(DatabaseSource):
    """The database plus one not yet stored assembly spec, so it can be resolved before it is written."""

    def __init__(self, session: Session, assembly: AssemblySpec) -> None:
        super().__init__(session)
        self.assembly = assembly

    def get(self, kind: str, name: str, revision: int | None = None) -> StoredSpec:
        if kind == "assemblies" and name == self.assembly.name:
            return StoredSpec(spec=self.assembly, revision=0, content_hash=content_hash(self.assembly))
        return super().get(kind, name, revision)


def _resolve_unsaved_assembly(session: Session, spec: AssemblySpec) -> None:
    resolve_assembly(_WithAssembly(session, spec), spec.name)


def _now() -> datetime:
    return datetime.now(UTC)


def visible_projects(session: Session) -> list[int]:
    """Where names resolve, in order: the request's project, then the built-in project (alone when the
    request named no project and the principal is no member of the default one)."""
    scope = scope_of(session)
    if scope.project_id is None and not scope.explicit:
        return [BUILTIN_PROJECT_ID]
    if scope.project_id is None:
        raise NotFoundError(f"no project named '{scope.project_name}'", "project")
    return list(dict.fromkeys([scope.project_id, BUILTIN_PROJECT_ID]))


def _item(session: Session, kind: str, name: str, for_update: bool = False) -> DesignItem:
    check_kind(kind)
    projects = visible_projects(session)
    query = (
        select(DesignItem)
        .where(DesignItem.kind == kind, DesignItem.name == name, DesignItem.project_id.in_(projects))
        .order_by((DesignItem.project_id == BUILTIN_PROJECT_ID).asc())  # the request's own project first
        .limit(1)
    )
    item = session.scalar(query.with_for_update() if for_update else query)
    if item is None:
        raise NotFoundError(f"no {kind[:-1] if kind != 'assemblies' else 'assembly'} named '{name}'", "name")
    return item


def check_writable(session: Session, item: DesignItem) -> None:
    """404 for an item outside the visible projects, 403 for a readable one the principal cannot change."""
    scope = scope_of(session)
    if scope.principal.everywhere:
        return
    if item.project_id not in visible_projects(session) or not scope.can(READ, item.project_id):
        raise NotFoundError(f"no item named '{item.name}'", "name")
    if not scope.can(WRITE, item.project_id):
        raise ForbiddenError(f"'{item.name}' is read-only for {scope.user} (project {item.project_id})", "name")


def write_project(session: Session, user: str) -> int:
    """The project new items go to: the request's; without a scope the seed loader's is the built-in one."""
    scope = scope_of(session)
    if scope is SYSTEM_SCOPE and user == SEED_USER:
        return BUILTIN_PROJECT_ID  # ensure_seeded runs on an unscoped session
    if scope.project_id is None:
        raise NotFoundError(f"no project named '{scope.project_name}'", "project")
    if not scope.can(WRITE, scope.project_id):
        raise ForbiddenError(f"{scope.user} cannot create items in project '{scope.project_name}'", "project")
    return scope.project_id


def add_revision(session: Session, item: DesignItem, spec: Spec, user: str) -> DesignRevision:
    """Append ``spec`` as the next revision of ``item`` (no commit); the principal must be able to write it."""
    check_writable(session, item)
    now = _now()
    item.latest_revision = (item.latest_revision or 0) + 1
    item.template = str(getattr(spec, "template"))  # noqa: B009 - every spec has a template field
    item.updated_at = now
    row = DesignRevision(
        item=item,
        revision=item.latest_revision,
        content_hash=content_hash(spec),
        spec=spec_to_dict(spec),
        created_at=now,
        created_by=user,
    )
    row.references = [DesignReference(kind=kind, name=name) for kind, name in references_of(spec)]
    session.add(row)
    return row


def store_new(session: Session, spec: Spec, user: str) -> DesignRevision:
    """Add a new item with ``spec`` as revision 1 (no commit)."""
    kind = KIND_OF_TYPE[spec.type]
    project_id = write_project(session, user)
    taken = select(DesignItem.id).where(
        DesignItem.kind == kind,
        DesignItem.name == spec.name,
        DesignItem.project_id.in_({project_id, BUILTIN_PROJECT_ID}),
    )
    if session.scalar(taken.limit(1)):
        raise ConflictError(f"a {spec.type} named '{spec.name}' exists already; update it instead", "name")
    check_references(session, spec)
    now = _now()
    item = DesignItem(
        project_id=project_id,
        kind=kind,
        name=spec.name,
        template="",
        latest_revision=0,
        created_at=now,
        updated_at=now,
    )
    session.add(item)
    return add_revision(session, item, spec, user)


def _commit(session: Session) -> None:
    try:
        session.commit()
    except IntegrityError as exc:
        session.rollback()
        raise ConflictError("changed by someone else at the same moment; reload and retry", "name") from exc
    except Exception:
        session.rollback()
        raise


def _flush(session: Session) -> None:
    """Flush, turning a unique-constraint race (two writers of one name or revision) into a 409."""
    try:
        session.flush()
    except IntegrityError as exc:
        raise ConflictError("changed by someone else at the same moment; reload and retry", "name") from exc


def create(session: Session, kind: str, data: Any, user: str) -> DesignRevision:
    """Store a new spec as revision 1 (409 when the name is taken, 422 when invalid or dangling)."""
    check_kind(kind)
    try:
        row = store_new(session, validate_spec(data, kind), user)
        _flush(session)
    except Exception:
        session.rollback()
        raise
    _commit(session)
    return row


def update(session: Session, kind: str, name: str, base_revision: int, data: Any, user: str) -> DesignRevision:
    """A new revision of ``name`` based on ``base_revision``; unchanged content returns the latest as is."""
    try:
        item = _item(session, kind, name, for_update=True)
        check_writable(session, item)
        spec = validate_spec(data, kind)
        if spec.name != name:
            raise InvalidSpecError(f"the spec is named '{spec.name}', the URL '{name}' (rename is not an edit)", "name")
        if base_revision != item.latest_revision:
            raise ConflictError(
                f"base revision {base_revision} is stale: the latest is {item.latest_revision}",
                "base_revision",
            )
        latest = get_revision(session, kind, name)
        if latest.content_hash == content_hash(spec):
            session.rollback()
            return latest
        check_references(session, spec)
        row = add_revision(session, item, spec, user)
        _flush(session)
    except Exception:
        session.rollback()
        raise
    _commit(session)
    return row


def get_revision(session: Session, kind: str, name: str, revision: int | None = None) -> DesignRevision:
    item = _item(session, kind, name)
    number = item.latest_revision if revision is None else revision
    row = session.scalar(
        select(DesignRevision).where(DesignRevision.item_id == item.id, DesignRevision.revision == number)
    )
    if row is None:
        raise NotFoundError(f"'{name}' has no revision {number} (latest {item.latest_revision})", "revision")
    return _with_item([row], item)[0]


def _with_item(rows: list[DesignRevision], item: DesignItem) -> list[DesignRevision]:
    """The revisions with their item attached. Why: the session's identity map holds objects weakly, so once
    the caller has only the revisions, ``row.item`` was loaded again by its key (one more query per request)."""
    for row in rows:
        set_committed_value(row, "item", item)
    return rows


def list_latest(
    session: Session,
    kind: str,
    limit: int = 50,
    offset: int = 0,
    q: str | None = None,
    template: str | None = None,
) -> Page:
    """Latest revisions of ``kind`` by name; ``q`` matches part of the name, ``template`` the kind."""
    check_kind(kind)
    where = [DesignItem.kind == kind, DesignItem.project_id.in_(visible_projects(session))]
    if q:
        where.append(func.lower(DesignItem.name).contains(q.lower(), autoescape=True))
    if template:
        where.append(DesignItem.template == template)
    total = session.scalar(select(func.count()).select_from(DesignItem).where(*where)) or 0
    rows = session.scalars(
        select(DesignRevision)
        .join(DesignItem, DesignRevision.item_id == DesignItem.id)
        .where(*where, DesignRevision.revision == DesignItem.latest_revision)
        .options(contains_eager(DesignRevision.item))  # the joined item rows: no query per listed revision
        .order_by(DesignItem.name)
        .limit(limit)
        .offset(offset)
    )
    return Page(items=list(rows), total=total)


def list_revisions(session: Session, kind: str, name: str) -> list[DesignRevision]:
    item = _item(session, kind, name)
    return _with_item(list(item.revisions), item)


def diff(session: Session, kind: str, name: str, from_revision: int, to_revision: int) -> list[dict[str, Any]]:
    old = get_revision(session, kind, name, from_revision)
    new = get_revision(session, kind, name, to_revision)
    return diff_specs(old.spec, new.spec)


def delete(session: Session, kind: str, name: str) -> None:
    """Delete ``name`` with all its revisions; 409 while another spec (of any project) refers to it."""
    item = _item(session, kind, name)
    check_writable(session, item)
    query = (
        select(DesignItem.kind, DesignItem.name, DesignItem.project_id)
        .join(DesignRevision, DesignRevision.item_id == DesignItem.id)
        .join(DesignReference, DesignReference.revision_id == DesignRevision.id)
        .where(DesignReference.kind == kind, DesignReference.name == name, DesignItem.id != item.id)
        .distinct()
    )
    if item.project_id != BUILTIN_PROJECT_ID:  # names resolve within a project, then in the built-in one
        query = query.where(DesignItem.project_id == item.project_id)
    users = session.execute(query).all()
    if users:
        raise ConflictError(f"'{name}' is referenced by {_referrers(session, users)}", "name")
    session.delete(item)
    _commit(session)


def _referrers(session: Session, users: Sequence[Any]) -> str:
    """The referring items the principal may see by name; the others only counted (their names do not leak)."""
    scope = scope_of(session)
    shown = [f"{k[:-1] if k != 'assemblies' else 'assembly'} '{n}'" for k, n, p in users if scope.can(READ, p)]
    hidden = len(users) - len(shown)
    return ", ".join(shown + ([f"{hidden} item(s) of other projects"] if hidden else []))


@overload
def load_rig(
    session: Session, assembly_name: str, revision: int | None = None, *, vehicle: Literal[False] = False
) -> Type1Rig: ...
@overload
def load_rig(
    session: Session, assembly_name: str, revision: int | None = None, *, vehicle: bool
) -> Type1Rig | VehicleRig: ...
def load_rig(
    session: Session, assembly_name: str, revision: int | None = None, *, vehicle: bool = False
) -> Type1Rig | VehicleRig:
    """The resolved rig of an assembly revision (latest by default): a Type1Rig; with ``vehicle`` a type-2/-3
    assembly gives its ``VehicleRig`` (docs/vehicle.md) instead of the ``test_rig`` error."""
    get_revision(session, "assemblies", assembly_name, revision)  # 404 before resolution errors
    try:
        resolved = resolve_assembly(DatabaseSource(session), assembly_name, revision)
        if vehicle and resolved.rig in ("type2", "type3"):
            from telasto.library.to_vehicle import vehicle_from_resolved

            return vehicle_from_resolved(resolved)
        return rig_from_resolved(resolved)
    except ResolutionError as exc:
        raise InvalidSpecError(exc.reason, exc.path) from exc


def load_vehicle_rig(session: Session, assembly_name: str, revision: int | None = None) -> VehicleRig:
    """The full-vehicle rig of a type-2/-3 assembly revision; a type-1 assembly is a 422 naming ``test_rig``."""
    rig = load_rig(session, assembly_name, revision, vehicle=True)
    if not isinstance(rig, VehicleRig):
        raise InvalidSpecError(f"assembly '{assembly_name}' uses a type1 rig: its rig is GET .../rig", "test_rig")
    return rig


def as_spec(row: DesignRevision) -> Spec:
    return cast(Spec, parse_spec(row.spec))


__all__ = [
    "LibraryError",
    "Page",
    "create",
    "update",
    "get_revision",
    "list_latest",
    "delete",
    "load_rig",
    "load_vehicle_rig",
]
