"""Shared helpers for the solver tests: small scenes that run in well under a second."""

import signal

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



def pytest_configure(config):
    """Give SIGINT back its default meaning when the suite inherited it ignored (``nohup ... &``, some CI
    runners): an ignored signal stays ignored across exec, so the children that the signal tests interrupt
    (``sphablate run``, ``snakemake``) would never see it; a handled one is reset to the default on exec."""
    if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
        signal.signal(signal.SIGINT, signal.default_int_handler)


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
