"""Command line and atomic NetCDF output (no real simulation)."""

import io
import sys
import types
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from sphablate import cli
from sphablate.io import write_netcdf_atomic
from sphablate.scene import Scene


@pytest.fixture
def scene_file(tmp_path):
    def write(text="laser:\n  fluence_J_cm2: 7.5\n"):
        path = tmp_path / "scene.yaml"
        path.write_text(text)
        return str(path)
    return write


@pytest.fixture
def fake_solver(monkeypatch):
    """Install a stand-in ``sphablate.solver.simulate``; returns the list of scenes it ran."""
    ran = []

    def simulate(scene, progress=None, **options):
        ran.append(scene)
        if progress is not None:
            for i in range(1, 11):
                progress(i * 1e-9, 10e-9, 10 * i, 0.01e-6 * i)
        return xr.Dataset({"ablation_depth": ((), 0.1e-6)},
                          attrs={"n_steps": 100, "wall_time_s": 1.5, "evaporation": True,
                                 "end_time_ns": None, "dimension_simulated": 1, "n_particles": 52,
                                 "reduction": "stand-in"})

    module = types.ModuleType("sphablate.solver")
    module.simulate = simulate
    monkeypatch.setitem(sys.modules, "sphablate.solver", module)
    return ran


# --- scene subcommand --------------------------------------------------------------------


def test_scene_defaults_prints_loadable_defaults(capsys, tmp_path):
    assert cli.main(["scene", "--defaults"]) == 0
    path = tmp_path / "printed.yaml"
    path.write_text(capsys.readouterr().out)
    assert Scene.from_yaml(path) == Scene.defaults()


def test_scene_check_with_set(capsys, scene_file, tmp_path):
    assert cli.main(["scene", "--check", scene_file(), "--set", "laser.fluence_J_cm2=12.9",
                     "--set", "physics.evaporation=false",
                     "--set", "domain.dimension=1", "--set", "domain.size_um=[10.4]"]) == 0
    path = tmp_path / "resolved.yaml"
    path.write_text(capsys.readouterr().out)
    scene = Scene.from_yaml(path)
    assert scene.get("laser.fluence_J_cm2") == 12.9
    assert scene.get("physics.evaporation") is False
    assert scene.lattice_shape == (1, 1, 52)


def test_scene_check_bad_file(capsys, scene_file):
    assert cli.main(["scene", "--check", scene_file("domain:\n  dimension: 5\n")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("sphablate: error: domain.dimension = 5")
    assert "Traceback" not in err


def test_scene_needs_defaults_or_check():
    with pytest.raises(SystemExit) as info:
        cli.main(["scene"])
    assert info.value.code == 2


def test_set_without_equals_is_refused(scene_file):
    with pytest.raises(SystemExit) as info:
        cli.main(["scene", "--check", scene_file(), "--set", "laser.fluence_J_cm2"])
    assert info.value.code == 2


# --- run subcommand ----------------------------------------------------------------------


def test_run_negative_fluence_returns_2_and_writes_nothing(capsys, scene_file, tmp_path, fake_solver):
    out = tmp_path / "out.nc"
    code = cli.main(["run", scene_file("laser:\n  fluence_J_cm2: -1\n"), "-o", str(out)])
    assert code == 2
    err = capsys.readouterr().err
    assert "sphablate: error: laser.fluence_J_cm2 = -1" in err
    assert "Traceback" not in err
    assert not out.exists() and not list(tmp_path.glob("*.part"))
    assert fake_solver == []


def test_run_unknown_set_key_returns_2(capsys, scene_file, tmp_path, fake_solver):
    out = tmp_path / "out.nc"
    assert cli.main(["run", scene_file(), "-o", str(out), "--set", "laser.fluense_J_cm2=3"]) == 2
    assert "did you mean laser.fluence_J_cm2" in capsys.readouterr().err
    assert not out.exists()


def test_run_missing_scene_returns_2(capsys, tmp_path, fake_solver):
    assert cli.main(["run", str(tmp_path / "absent.yaml"), "-o", str(tmp_path / "o.nc")]) == 2
    assert "absent.yaml" in capsys.readouterr().err


@pytest.mark.parametrize("content, expected", [
    (b"laser:\n  fluence_J_cm2: 7.5   # 7.5 J/cm2 over 40 \xb5m\n", "not UTF-8 text (byte 0xb5"),
    (b"laser: {fluence_J_cm2: 5}\nlaser: {fluence_J_cm2: 6}\n", "the key 'laser' appears twice"),
    (b"laser: {fluence_J_cm2: 1e308}\n", "laser.fluence_J_cm2 = 1e+308: must be >= 0 and <= 10000"),
    (b"laser: {pulse_duration_ns: 1e308}\n", "laser.pulse_duration_ns = 1e+308: must be > 0 and <= 1e+06"),
])
def test_run_refuses_bad_scene_files_without_a_traceback(capsys, tmp_path, fake_solver, content, expected):
    scene = tmp_path / "s.yaml"
    scene.write_bytes(content)
    out = tmp_path / "out.nc"
    assert cli.main(["run", str(scene), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert expected in err and "Traceback" not in err, err
    assert not out.exists() and fake_solver == []


def test_run_refuses_to_overwrite_its_scene_and_warns_on_a_name_without_nc(capsys, scene_file, tmp_path, fake_solver):
    scene = scene_file()
    assert cli.main(["run", scene, "-o", scene]) == 2
    assert "is the scene file itself" in capsys.readouterr().err
    assert Path(scene).read_text() == "laser:\n  fluence_J_cm2: 7.5\n" and fake_solver == []
    assert cli.main(["run", scene, "-o", str(tmp_path / "out.h5")]) == 0
    assert "does not end in .nc" in capsys.readouterr().err


@pytest.mark.parametrize("threads", ["0", "100000"])
def test_run_bad_threads_returns_2(capsys, scene_file, tmp_path, fake_solver, threads):
    out = tmp_path / "out.nc"
    assert cli.main(["run", scene_file(), "-o", str(out), "--threads", threads]) == 2
    assert f"--threads {threads}" in capsys.readouterr().err
    assert not out.exists() and fake_solver == []


def test_run_writes_output_and_summary(capsys, scene_file, tmp_path, fake_solver):
    out = tmp_path / "sub" / "out.nc"
    assert cli.main(["run", scene_file(), "-o", str(out), "--set", "laser.fluence_J_cm2=12.9",
                     "--threads", "1"]) == 0
    assert fake_solver[0].get("laser.fluence_J_cm2") == 12.9
    with xr.open_dataset(out) as ds:
        assert ds.attrs["n_steps"] == 100
    err = capsys.readouterr().err
    assert "0.100 um" in err and "100 steps" in err and str(out) in err
    lines = [line for line in err.splitlines() if "compiling the solver" not in line]  # a cold cache says so
    assert "particles" in lines[0] and "(upper estimates)" in lines[0]  # what the run costs, first
    assert len(lines) <= 13  # the estimate, ~10% progress lines and the summary


def test_run_quiet_prints_nothing(capsys, scene_file, tmp_path, fake_solver):
    assert cli.main(["run", scene_file(), "-o", str(tmp_path / "o.nc"), "--quiet"]) == 0
    assert capsys.readouterr().err == ""


def test_run_interrupted_returns_130_without_output(scene_file, tmp_path, monkeypatch):
    def simulate(scene, progress=None, **options):
        raise KeyboardInterrupt
    monkeypatch.setitem(sys.modules, "sphablate.solver", types.SimpleNamespace(simulate=simulate))
    out = tmp_path / "out.nc"
    assert cli.main(["run", scene_file(), "-o", str(out), "--quiet"]) == 130
    assert not out.exists()


def test_run_solver_bug_propagates(scene_file, tmp_path, monkeypatch):
    def simulate(scene, progress=None, **options):
        raise RuntimeError("solver bug")
    monkeypatch.setitem(sys.modules, "sphablate.solver", types.SimpleNamespace(simulate=simulate))
    with pytest.raises(RuntimeError, match="solver bug"):
        cli.main(["run", scene_file(), "-o", str(tmp_path / "out.nc"), "--quiet"])


# --- progress display ----------------------------------------------------------------------


class FakeTTY(io.StringIO):
    def isatty(self):
        return True


def test_progress_tty_redraws_one_line():
    stream = FakeTTY()
    progress = cli.Progress(stream, redraw_s=0.0)
    progress(4.2e-9, 10e-9, 1234, 0.213e-6)
    progress.close()
    text = stream.getvalue()
    assert text == "\r[########............] 4.20/10.00 ns  steps 1234  depth 0.213 um\n"


def test_progress_plain_prints_about_every_tenth():
    stream = io.StringIO()
    progress = cli.Progress(stream)
    for i in range(1, 1001):
        progress(i * 1e-11, 10e-9, i, 0.0)
    progress.close()
    lines = stream.getvalue().splitlines()
    assert len(lines) == 10
    assert "10.00/10.00 ns" in lines[-1]


# --- write_netcdf_atomic -------------------------------------------------------------------


def small_dataset():
    return xr.Dataset({"T": ("x", np.arange(3.0), {"valid": True})},
                      attrs={"flag": False, "nothing": None, "name": "run"})


def test_write_netcdf_atomic_converts_attrs_on_a_copy(tmp_path):
    ds = small_dataset()
    path = tmp_path / "new" / "dir" / "out.nc"
    write_netcdf_atomic(ds, path)
    with xr.open_dataset(path) as back:
        assert back.attrs["flag"] == 0 and back.attrs["nothing"] == "null"
        assert back.attrs["name"] == "run" and back["T"].attrs["valid"] == 1
        np.testing.assert_array_equal(back["T"].values, ds["T"].values)
    assert ds.attrs["flag"] is False and ds.attrs["nothing"] is None
    assert ds["T"].attrs["valid"] is True
    assert [p.name for p in path.parent.iterdir()] == ["out.nc"]


@pytest.mark.parametrize("error", [OSError("disk full"), KeyboardInterrupt()])
def test_write_netcdf_atomic_leaves_no_file_on_error(tmp_path, monkeypatch, error):
    def failing_to_netcdf(self, path, *args, **kwargs):
        with open(path, "wb") as f:
            f.write(b"partial")
        raise error
    monkeypatch.setattr(xr.Dataset, "to_netcdf", failing_to_netcdf)
    with pytest.raises(type(error)):
        write_netcdf_atomic(small_dataset(), tmp_path / "out.nc")
    assert list(tmp_path.iterdir()) == []


def test_write_netcdf_atomic_keeps_old_file_on_error(tmp_path, monkeypatch):
    path = tmp_path / "out.nc"
    path.write_bytes(b"old")

    def failing_to_netcdf(self, *args, **kwargs):
        raise OSError("disk full")
    monkeypatch.setattr(xr.Dataset, "to_netcdf", failing_to_netcdf)
    with pytest.raises(OSError):
        write_netcdf_atomic(small_dataset(), path)
    assert path.read_bytes() == b"old" and list(tmp_path.iterdir()) == [path]


def test_run_reports_a_failed_simulation_with_exit_1(tmp_path, monkeypatch, capsys):
    """A SimulationError (NaN/Inf) exits 1 with its message and leaves no output."""
    import sphablate.solver as solver_pkg
    from sphablate.cli import main
    from sphablate.errors import SimulationError

    def failing(scene, progress=None, **options):
        raise SimulationError("non-finite rate at particle 7")

    monkeypatch.setattr(solver_pkg, "simulate", failing)
    scene = tmp_path / "s.yaml"
    scene.write_text("domain: {dimension: 1, size_um: [2.0]}\n")
    out = tmp_path / "out.nc"
    assert main(["run", str(scene), "-o", str(out), "--quiet"]) == 1
    assert "non-finite rate at particle 7" in capsys.readouterr().err
    assert not out.exists()


# --- checks before the work ----------------------------------------------------------------


@pytest.mark.parametrize("output, message", [
    (lambda tmp: tmp, "is a directory, not a file name"),
    (lambda tmp: tmp / "scene.yaml" / "out.nc", "a parent of the output is a file"),
    # os.access says yes to root here; only creating a file there tells
    pytest.param(lambda tmp: Path("/proc/sphablate-test.nc"), "cannot create a file in this directory",
                 marks=pytest.mark.skipif(not Path("/proc/self").is_dir(), reason="needs Linux /proc")),
])
def test_run_refuses_an_unwritable_output_before_any_work(scene_file, tmp_path, fake_solver, capsys, output,
                                                          message):
    path = scene_file()
    assert cli.main(["run", path, "-o", str(output(Path(path).parent)), "--quiet"]) == 2
    assert message in capsys.readouterr().err
    assert fake_solver == []  # nothing was simulated


def test_run_refuses_a_box_larger_than_the_machine(scene_file, tmp_path, capsys):
    out = tmp_path / "out.nc"
    huge = ["--set", "domain.size_um=[400, 400, 100]", "--set", "domain.spacing_um=0.1"]  # 1.6e9 particles
    assert cli.main(["run", scene_file(), "-o", str(out), "--quiet", *huge]) == 2
    err = capsys.readouterr().err
    assert "GB" in err and "simulated particles" in err and "--ignore-memory-limit" in err
    assert not out.exists()


def test_run_memory_check_can_be_overridden(scene_file, tmp_path, monkeypatch):
    seen = []

    def simulate(scene, progress=None, check_memory=True):
        seen.append(check_memory)
        raise KeyboardInterrupt
    monkeypatch.setitem(sys.modules, "sphablate.solver", types.SimpleNamespace(simulate=simulate))
    cli.main(["run", scene_file(), "-o", str(tmp_path / "o.nc"), "--quiet", "--ignore-memory-limit"])
    cli.main(["run", scene_file(), "-o", str(tmp_path / "o.nc"), "--quiet"])
    assert seen == [False, True]


def test_warnings_are_printed_as_sphablate_lines(scene_file, tmp_path, monkeypatch, capsys):
    import warnings as py_warnings

    from sphablate.errors import SphablateWarning

    def simulate(scene, progress=None, **options):
        py_warnings.warn("the depth is a lower bound", SphablateWarning, stacklevel=2)
        return xr.Dataset({"ablation_depth": ((), 0.1e-6)}, attrs={"n_steps": 1, "wall_time_s": 1.0,
                                                                   "dimension_simulated": 1, "n_particles": 5,
                                                                   "reduction": "stand-in"})
    monkeypatch.setitem(sys.modules, "sphablate.solver", types.SimpleNamespace(simulate=simulate))
    assert cli.main(["run", scene_file(), "-o", str(tmp_path / "o.nc"), "--quiet"]) == 0
    assert "sphablate: warning: the depth is a lower bound" in capsys.readouterr().err


def _run_and_signal(tmp_path, signum, wait_for):
    """Start a real `sphablate run`, send ``signum`` once ``wait_for(proc)`` holds; (code, files left, the rest of its
    stderr: drained while it exits, so a long message cannot fill the pipe, and shown when a test fails)."""
    import subprocess
    import time

    scene = tmp_path / "s.yaml"
    scene.write_text("laser: {pulse_duration_ns: 35, wavelength_nm: 1064, fluence_J_cm2: 20}\n"
                     "domain: {dimension: 3, size_um: [2.4, 2.4, 4.0], spacing_um: 0.1, boundary_layers: 4}\n"
                     "numerics: {reduce: false}\n")
    out = tmp_path / "out" / "run.nc"
    proc = subprocess.Popen(["sphablate", "run", str(scene), "-o", str(out), "--threads", "1"],
                            stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 300
    while not wait_for(proc) and time.monotonic() < deadline:
        time.sleep(0.05)
    proc.send_signal(signum)
    _, err = proc.communicate(timeout=120)
    left = sorted(p.name for p in (tmp_path / "out").glob("*")) if (tmp_path / "out").exists() else []
    return proc.returncode, left, err


@pytest.mark.slow
@pytest.mark.parametrize("signum, code", [("SIGINT", 130), ("SIGTERM", 143)])
def test_a_signal_during_a_run_leaves_no_file(tmp_path, signum, code):
    import signal

    def stepping(proc):  # the progress display has started: the solver is running
        line = proc.stderr.readline()
        return "steps" in line
    got, left, err = _run_and_signal(tmp_path, getattr(signal, signum), stepping)
    assert (got, left) == (code, []), err[-3000:]


@pytest.mark.parametrize("signum", ["SIGINT", "SIGTERM"])
def test_a_signal_during_the_netcdf_write_is_delivered_after_it_leaving_no_file(tmp_path, monkeypatch, signum):
    """The library write is not interrupted halfway (no stray .part, no hang in its file lock)."""
    import os
    import signal

    from sphablate import cli as cli_module

    written = []
    real = xr.Dataset.to_netcdf

    def to_netcdf_signalled(self, path, *args, **kwargs):
        os.kill(os.getpid(), getattr(signal, signum))  # arrives in the middle of the write
        real(self, path, *args, **kwargs)
        written.append(path)
    monkeypatch.setattr(xr.Dataset, "to_netcdf", to_netcdf_signalled)
    previous = signal.signal(signal.SIGTERM, cli_module._raise_terminated)
    try:
        with pytest.raises((KeyboardInterrupt, cli_module._Terminated)):
            write_netcdf_atomic(small_dataset(), tmp_path / "out.nc")
    finally:
        signal.signal(signal.SIGTERM, previous)
    assert written and list(tmp_path.iterdir()) == []  # the write finished, then the file was removed


@pytest.mark.parametrize("signal_exception, code", [(KeyboardInterrupt, 130), (cli._Terminated, 143)])
def test_a_signal_wrapped_by_numba_still_ends_the_run_as_that_signal(scene_file, tmp_path, monkeypatch, capsys,
                                                                      signal_exception, code):
    """numba turns an interrupt that lands inside its unpickling callback into a SystemError caused by it (seen in
    the SIGINT test, about one run in five): that is still an interruption, not a failure with a traceback."""
    def simulate(scene, progress=None, **options):
        try:
            raise signal_exception()
        except BaseException as cause:
            raise SystemError("<function _numba_unpickle> returned a result with an exception set") from cause

    monkeypatch.setitem(sys.modules, "sphablate.solver", types.SimpleNamespace(simulate=simulate))
    out = tmp_path / "o.nc"
    assert cli.main(["run", scene_file(), "-o", str(out), "--quiet"]) == code
    assert "Traceback" not in capsys.readouterr().err and not out.exists()


@pytest.mark.parametrize("scene", [
    "domain: {dimension: 3, size_um: [200, 200, 10.4]}\n",                        # a 200 um box
    "laser: {pulse_duration_ns: 1.0e6}\ndomain: {dimension: 1, size_um: [40]}\n",  # a 1 ms pulse
])
def test_a_long_run_says_what_it_costs_before_any_work(tmp_path, scene):
    """`sphablate run` prints the box, particles, steps, time and memory estimates within seconds (and then is
    stopped here); `scene --check` prints the same line."""
    import selectors
    import subprocess

    path = tmp_path / "scene.yaml"
    path.write_text(scene)
    proc = subprocess.Popen(["sphablate", "run", str(path), "-o", str(tmp_path / "out.nc"), "--threads", "1"],
                            stderr=subprocess.PIPE, text=True)
    try:
        with selectors.DefaultSelector() as wait:
            wait.register(proc.stderr, selectors.EVENT_READ)
            ready = wait.select(timeout=300)  # a bound against a hang, not a speed target
        line = proc.stderr.readline() if ready else ""
    finally:
        proc.kill()
        proc.communicate()
    # the first thing the run says: its cost, before the lattice, the compile and the steps
    assert "particles" in line and "steps" in line and "GB" in line, line
    checked = subprocess.run(["sphablate", "scene", "--check", str(path)], capture_output=True, text=True)
    assert checked.returncode == 0 and line.strip() in checked.stderr


def test_a_crater_run_says_its_depth_diameter_and_volume(tmp_path, capsys):
    scene = tmp_path / "crater.yaml"
    scene.write_text("laser: {spatial_profile: gaussian, spot_radius_um: 40, fluence_J_cm2: 10, wavelength_nm: 1064, "
                     "pulse_duration_ns: 0.5}\ndomain: {dimension: 3, size_um: [4.8, 4.8, 6.0]}\n")
    assert cli.main(["run", str(scene), "-o", str(tmp_path / "crater.nc"), "--threads", "1"]) == 0
    err = capsys.readouterr().err
    with xr.open_dataset(tmp_path / "crater.nc") as ds:
        depth, diameter = float(ds["ablation_depth"]) * 1e6, float(ds["crater_diameter"]) * 1e6
        volume = float(ds["crater_volume"]) * 1e18
    assert (f"crater (independent 1D columns): central depth {depth:.3f} um, "
            f"diameter {diameter:.2f} um (where it is 0.01 um deep), volume {volume:.4g} um3") in err
    assert "as the lateral diffusion length" in err and "up to which columns hold" in err


def test_progress_reports_every_run_of_a_sequence():
    """A prediction runs several spacings one after the other: each gets its ~10 % lines, not only the first."""
    stream = io.StringIO()
    progress = cli.Progress(stream)
    for _ in range(3):
        for k in range(1, 11):
            progress(k * 1e-9, 10e-9, k, 0.0)
    lines = stream.getvalue().splitlines()
    assert len(lines) == 30 and sum(line.startswith("100%") for line in lines) == 3


def test_a_first_compile_says_so_and_how_long_it_has_taken(monkeypatch, capsys):
    """A cold cache: the estimate first, then elapsed-time lines until the kernels are in the cache."""
    import time

    from sphablate import _cache, cli

    state = {"compiled": False}
    monkeypatch.setattr(_cache, "solver_is_compiled", lambda folder=None: state["compiled"])
    with cli._compile_notice(every_s=0.02):
        time.sleep(0.3)
        state["compiled"] = True
        time.sleep(0.1)
    lines = capsys.readouterr().err.splitlines()
    assert f"about {_cache.COMPILE_SECONDS} s" in lines[0]
    ticks = [line for line in lines[1:] if line.startswith("sphablate: compiling the solver: ")]
    assert ticks and len(ticks) == len(lines) - 1  # nothing else, and no tick once compiled
    with cli._compile_notice(every_s=0.02):  # a warm cache: nothing said
        time.sleep(0.05)
    assert capsys.readouterr().err == ""
