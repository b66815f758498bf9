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


@pytest.fixture(autouse=True)
def _thread_choice_restored():
    """Every test starts with the default thread choice (auto) and numba's thread count as it was: a command run in
    this process with ``--threads N`` fixes both for the rest of the process."""
    import numba

    from sphablate.solver import threads

    choice, count = threads.thread_choice(), numba.get_num_threads()
    yield
    threads.set_thread_choice(choice)
    numba.set_num_threads(count)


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
