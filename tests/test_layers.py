"""The layers of docs/architecture.md, kept by the imports (issue 19): rules written once, as data.

Every ``import`` and ``from ... import`` in the two import packages is read with ``ast`` (lazy imports inside
functions included, ``TYPE_CHECKING`` blocks too: a type is a dependency). A rule says which packages a layer
must not import; a face (``FACES``) says what of another package a layer may import, nothing else of it.
``KNOWN`` lists the violations the code has today, each with its way out; the check fails when a new violation
appears and also when a known one is gone (so the list only shrinks).
"""

from __future__ import annotations

import ast
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = {"telasto": ROOT / "backend" / "telasto", "telasto_jobs": ROOT / "jobs" / "telasto_jobs"}
WEB = ("fastapi", "starlette", "uvicorn")
DOMAIN = ("telasto.library", "telasto.studies", "telasto.auth", "telasto.terra", "telasto.sim")

# layer (module prefix) -> imports it must not make (module prefixes); HTTP lives under api/: no domain package
# imports it (nor a web framework). A layer's own rules come on top of that.
HTTP = ("telasto.api", "telasto.cli", *WEB)
OWN: dict[str, tuple[str, ...]] = {
    # the simulation knows nothing of HTTP, the database, the queue, the design library or the viewer
    "telasto.sim": (
        "telasto.db",
        "telasto_jobs",
        "telasto.library",
        "telasto.studies",
        "telasto.auth",
        "telasto.viewer",
        "sqlalchemy",
    ),
    # the design library resolves designs into the contract; it never reaches the solver
    "telasto.library": ("telasto.sim", "exudyn", "numba"),
    "telasto.terra": ("telasto.db", "telasto_jobs", "telasto.viewer"),
}
RULES: dict[str, tuple[str, ...]] = {
    **{layer: (*HTTP, *OWN.get(layer, ())) for layer in DOMAIN},
    # the simulation's contract is a leaf: no solver, no kernels, nothing of the simulation core or above
    "telasto.sim_contract": (
        "exudyn",
        "numba",
        "telasto.sim",
        "telasto.library",
        "telasto.db",
        "telasto_jobs",
        "telasto.viewer",
        "sqlalchemy",
        *HTTP,
    ),
    # the queue layer is reached through its interface; it does not reach back into the web app or the CLI
    "telasto_jobs": (
        "telasto.api",
        "telasto.cli",
        "telasto.viewer",
        "telasto.library",
        "telasto.sim",
        "telasto.studies",
    ),
    "telasto.viewer": ("telasto.cli", "telasto.api", "telasto.db"),
    # the leaves several layers share import nothing of telasto (the soil: pydantic only)
    **{
        leaf: ("telasto", "telasto_jobs", "sqlalchemy", *WEB)
        for leaf in ("telasto.auth.constants", "telasto.cli.errors", "telasto.terra.soil")
    },
    # the road profile and the placement are numpy geometry: the viewer places a vehicle without the solver
    **{
        leaf: ("exudyn", "numba", "telasto.sim.engine")
        for leaf in (
            "telasto.sim.vehicle.profile",
            "telasto.sim.vehicle.placement",
            "telasto.sim.wrapper",
            "telasto.sim.wrap_path",
            "telasto.sim.indices",
        )
    },
}

# (layer, package) -> the only modules of ``package`` the layer may import (and their parents, e.g. the bare
# ``from telasto_jobs import interface``). The queue is a layer with one face; what it needs of telasto is
# telasto's foundation, and what it cannot know (the solver, the design library) telasto injects
# (``telasto.jobs_glue``: the runner and the resolver).
FOUNDATION = ("telasto.config", "telasto.errors", "telasto.db", "telasto.auth.access", "telasto.sim_contract")
FACES: dict[tuple[str, str], tuple[str, ...]] = {
    # the backend imports only telasto_jobs.interface
    ("telasto", "telasto_jobs"): ("telasto_jobs.interface",),
    # telasto_jobs imports no telasto but its foundation (the job tables share telasto's metadata, the scope is
    # telasto's access model, the settings are the simulation's contract) and the version
    ("telasto_jobs", "telasto"): (*FOUNDATION, "telasto.__version__"),
}

# (importing module, imported prefix) found today, and the way out (docs/architecture.md, issue 19)
KNOWN: dict[tuple[str, str], str] = {}


def module_name(package: str, path: Path) -> str:
    rel = path.relative_to(PACKAGES[package]).with_suffix("")
    parts = [package, *rel.parts]
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports_of(path: Path, module: str) -> set[str]:
    """Absolute names every import statement of the file names (relative imports resolved)."""
    tree = ast.parse(path.read_text(), filename=str(path))
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:  # relative: from the module's package, one level up per extra dot
                package = module.split(".") if path.name == "__init__.py" else module.split(".")[:-1]
                anchor = package[: len(package) - (node.level - 1)]
                base = ".".join([*anchor, base] if base else anchor)
            names.add(base)
            names.update(f"{base}.{alias.name}" for alias in node.names)
    return names


def under(name: str, prefix: str) -> bool:
    return name == prefix or name.startswith(prefix + ".")


def through_face(name: str, face: tuple[str, ...]) -> bool:
    """``name`` is one of the face's modules, inside one, or a package above one (imported on the way)."""
    return any(under(name, allowed) or under(allowed, name) for allowed in face)


def violations() -> set[tuple[str, str]]:
    found: set[tuple[str, str]] = set()
    for package, root in PACKAGES.items():
        for path in sorted(root.rglob("*.py")):
            module = module_name(package, path)
            names = imports_of(path, module)
            for layer, forbidden in RULES.items():
                if under(module, layer):
                    found.update((module, prefix) for name in names for prefix in forbidden if under(name, prefix))
            for (layer, other), face in FACES.items():
                if under(module, layer):
                    found.update(
                        (module, name) for name in names if under(name, other) and not through_face(name, face)
                    )
    return found


def test_no_new_forbidden_import() -> None:
    new = sorted(violations() - set(KNOWN))
    assert not new, "forbidden imports (tests/test_layers.py RULES): " + ", ".join(f"{m} -> {p}" for m, p in new)


def test_known_violations_still_exist_so_the_list_only_shrinks() -> None:
    gone = sorted(set(KNOWN) - violations())
    assert not gone, "fixed, remove from KNOWN: " + ", ".join(f"{m} -> {p}" for m, p in gone)


# what a server without the simulation's solver imports (telasto_jobs.interface validates settings with the leaf)
WITHOUT_SOLVER = (
    "telasto.sim_contract.rig",
    "telasto.sim_contract.vehicle_rig",
    "telasto.sim_contract.settings",
    "telasto.sim_contract.results",
    "telasto.sim_contract.pitch",
    "telasto.library.service",
    "telasto.library.to_rig",
    "telasto.library.to_vehicle",
    "telasto_jobs.interface",
)


def _loaded_after_importing(modules: tuple[str, ...], watched: tuple[str, ...]) -> list[str]:
    """Which of ``watched`` a fresh interpreter holds after importing ``modules`` (this one loaded the solver)."""
    script = "import sys\n" + "".join(f"import {m}\n" for m in modules)
    script += f"print(sorted(m for m in {watched!r} if m in sys.modules))"
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(str(p.parent) for p in PACKAGES.values())}
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, env=env, timeout=120)
    assert done.returncode == 0, done.stderr
    return list(ast.literal_eval(done.stdout.strip()))


def test_the_contract_and_the_library_load_neither_exudyn_nor_numba() -> None:
    assert _loaded_after_importing(WITHOUT_SOLVER, ("exudyn", "numba", "telasto.sim")) == []


def test_the_viewer_and_the_vehicle_placement_load_no_solver() -> None:
    """The 3D view draws rigs and places a vehicle on its ground; the solver loads only where a model is built."""
    modules = ("telasto.viewer.session", "telasto.sim.vehicle.placement", "telasto.sim.wrapper")
    assert _loaded_after_importing(modules, ("exudyn", "numba")) == []


def test_the_solver_is_selected_when_a_model_module_loads() -> None:
    """Building needs ``telasto.sim.engine``: it loads Exudyn, and the fast module unless TELASTO_EXUDYN_FAST=0."""
    script = "import sys, telasto.sim\nassert 'exudyn' not in sys.modules\nimport telasto.sim.model\n"
    script += "from telasto.sim.engine import exudyn_module\nprint(exudyn_module())"
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(str(p.parent) for p in PACKAGES.values())}
    cpu = Path("/proc/cpuinfo")
    avx2 = cpu.exists() and "avx2" in cpu.read_text()
    for fast, expected in (("0", "exudynCPP"), ("1", "exudynCPPfast" if avx2 else "exudynCPP")):
        done = subprocess.run(
            [sys.executable, "-c", script],
            capture_output=True,
            text=True,
            env={**env, "TELASTO_EXUDYN_FAST": fast},
            timeout=120,
        )
        assert done.returncode == 0, done.stderr
        assert done.stdout == expected + "\n"  # Exudyn's announcement of its module is swallowed


@pytest.mark.parametrize(
    ("source", "module", "expected"),
    [
        ("from telasto.api import deps", "telasto.sim.x", {"telasto.api", "telasto.api.deps"}),
        ("import fastapi.routing", "telasto.library.x", {"fastapi.routing"}),
        ("def f():\n    from ..api import deps", "telasto.library.routes", {"telasto.api", "telasto.api.deps"}),
    ],
)
def test_imports_are_read_with_lazy_and_relative_ones(tmp_path: Path, source: str, module: str, expected: set) -> None:
    path = tmp_path / "m.py"
    path.write_text(source)
    assert imports_of(path, module) == expected
