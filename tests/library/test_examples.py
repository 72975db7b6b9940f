"""The example files in examples/ parse, resolve against the seed library and give a valid rig."""

from __future__ import annotations

from pathlib import Path

import pytest
from telasto.library.bundle import parse_text
from telasto.library.resolve import resolve_assembly
from telasto.library.seed_files import load_seed_library
from telasto.library.specs import AssemblySpec, parse_spec
from telasto.library.to_rig import rig_from_resolved, thesis_type1_rig

EXAMPLES = sorted((Path(__file__).resolve().parents[2] / "examples").glob("*.yaml"))


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_example_resolves(path: Path) -> None:
    library = load_seed_library()
    specs = [parse_spec(data) for data in parse_text(path.read_bytes())]
    for spec in specs:
        library.add(spec)
    for spec in specs:
        if isinstance(spec, AssemblySpec):
            rig_from_resolved(resolve_assembly(library, spec.name))


def test_bigger_idler_changes_only_the_idler() -> None:
    library = load_seed_library()
    for data in parse_text((EXAMPLES[0].parent / "bigger-rear-idler.yaml").read_bytes()):
        library.add(parse_spec(data))
    variant = rig_from_resolved(resolve_assembly(library, "thesis-sled-type1-r100-idler"))
    base = thesis_type1_rig()
    assert {w.name: w.radius_m for w in variant.wheels}["r_wheel"] == pytest.approx(0.100)
    assert [w for w in variant.wheels if w.name != "r_wheel"] == [w for w in base.wheels if w.name != "r_wheel"]
    assert variant.assembly_hash != base.assembly_hash
