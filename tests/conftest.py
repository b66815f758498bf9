"""Shared helpers for the solver tests: small scenes that run in well under a second."""

import pytest

from sphablate.scene import Scene

_PURE_CONDUCTION = {
    "evaporation": False,
    "phase_explosion": False,
    "temperature_dependent_properties": False,
    "fresnel_reflectivity": False,
    "dielectric_transition": False,
    "heat_loss": False,
}


@pytest.fixture
def make_scene():
    """Build a validated Scene from partial nested dicts."""

    def build(**sections):
        return Scene.from_dict(sections)

    return build


@pytest.fixture
def pure_conduction():
    """Physics switches with everything but conduction off (analytic and conservation checks)."""
    return dict(_PURE_CONDUCTION)
