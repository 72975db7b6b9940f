"""The packaged soil library."""

from __future__ import annotations

import pytest
from telasto.terra.soil import TerraInputError
from telasto.terra.soils import get_soil, load_library, resolve_soil


def test_swedish_snow_is_the_thesis_snow_in_si() -> None:
    # Thesis Attachment 1 / Wong p. 130: n 1.44, kc 10.55 kN/m^(n+1), kphi 66.08 kN/m^(n+2), c 6 kPa,
    # phi 20.7 deg, K 3 mm
    soil = resolve_soil("swedish-snow")
    assert (soil.n, soil.kc, soil.kphi) == (1.44, 10550.0, 66080.0)
    assert (soil.cohesion_pa, soil.friction_angle_deg, soil.shear_modulus_k_m) == (6000.0, 20.7, 0.003)
    assert get_soil("swedish-snow").verified


def test_every_entry_names_its_source_and_unverified_ones_say_so() -> None:
    library = load_library()
    assert {"swedish-snow", "us-snow"} <= set(library)
    for entry in library.values():
        assert "Wong" in entry.source
        if not entry.verified:
            assert entry.notes, entry.name


def test_an_incomplete_or_unknown_soil_is_a_clear_error() -> None:
    with pytest.raises(TerraInputError, match="lacks shear_modulus_k_m"):
        resolve_soil("us-snow")
    with pytest.raises(TerraInputError, match="no library soil named 'slush'"):
        resolve_soil("slush")
    assert get_soil("us-snow").public()["usable"] is False
