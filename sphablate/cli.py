"""The ``sphablate`` command line.

Exit codes: 0 success, 1 simulation failed (NaN/Inf), 2 bad input (invalid scene or
material, missing file, an output that cannot be written, a run larger than the
machine's memory, bad option), 130 interrupted (SIGINT), 143 terminated (SIGTERM);
other failures raise with a traceback. Warnings (a scene outside the validated range, a
depth capped by the box) are printed as ``sphablate: warning:`` lines.
"""

from __future__ import annotations

import argparse
import contextlib
import math
import signal
import sys
import threading
import time
import warnings
from pathlib import Path
from typing import TextIO

import yaml

from sphablate.errors import ResourceError, SimulationError, SphablateWarning
from sphablate.onset import QUANTITIES as ONSET_QUANTITIES
from sphablate.scene import Scene
from sphablate.schema import InputError, load_yaml

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT, EXIT_INTERRUPTED, EXIT_TERMINATED = 0, 1, 2, 130, 143
_show_python_warning = warnings.showwarning

_SET_HELP = ("override one scene key (repeatable); the value is read as YAML, e.g. "
             "--set laser.fluence_J_cm2=12.9 --set physics.evaporation=false "
             "--set domain.size_um=[10.4]")


# --------------------------------------------------------------------------
# --set parsing and scene loading
# --------------------------------------------------------------------------


def _assignment(text: str) -> tuple[str, object]:
    """Parse ``KEY=VALUE`` with VALUE read as YAML (argparse ``type``)."""
    key, sep, value = text.partition("=")
    if not sep or not key.strip():
        raise argparse.ArgumentTypeError(f"{text!r}: expected KEY=VALUE, e.g. laser.fluence_J_cm2=12.9")
    try:
        return key.strip(), load_yaml(value)
    except yaml.YAMLError:
        raise argparse.ArgumentTypeError(f"{text!r}: the value is not valid YAML") from None


def _load_scene(path: str | None, assignments: list[tuple[str, object]]) -> Scene:
    """The scene in ``path`` (the defaults if None) with the ``--set`` assignments applied."""
    scene = Scene.defaults() if path is None else Scene.from_yaml(path)
    return scene.with_updates(dict(assignments)) if assignments else scene


# --------------------------------------------------------------------------
# progress display
# --------------------------------------------------------------------------


class Progress:
    """Progress callback for :func:`sphablate.solver.simulate`.

    On a terminal, redraws one line (at most every ``redraw_s`` of wall time);
    otherwise prints a plain line each time another ~10% of the simulated time
    has passed.

    Parameters
    ----------
    stream : file
        Where to write, normally ``sys.stderr``.
    redraw_s : float
        Minimum wall time between terminal redraws (s).
    """

    BAR_WIDTH = 20

    def __init__(self, stream: TextIO, redraw_s: float = 0.1):
        self.stream, self.redraw_s = stream, redraw_s
        self.tty = stream.isatty()
        self._last_draw = -float("inf")
        self._next_fraction = 0.1
        self._drawn = False

    def __call__(self, time_s: float, end_time_s: float, n_steps: int, depth_m: float) -> None:
        """Report the state after a step.

        Parameters
        ----------
        time_s, end_time_s : float
            Simulated time and end time (s).
        n_steps : int
            Steps taken so far.
        depth_m : float
            Current ablation depth (m).
        """
        fraction = min(max(time_s / end_time_s, 0.0), 1.0) if end_time_s > 0 else 1.0
        if fraction < self._next_fraction - 0.1 - 1e-9:  # a new run (a prediction's next spacing): report it too
            self._next_fraction = 0.1
        status = (f"{time_s * 1e9:.2f}/{end_time_s * 1e9:.2f} ns  steps {n_steps}  "
                  f"depth {depth_m * 1e6:.3f} um")
        if self.tty:
            now = time.monotonic()
            if now - self._last_draw >= self.redraw_s or fraction >= 1.0:
                filled = round(fraction * self.BAR_WIDTH)
                bar = "#" * filled + "." * (self.BAR_WIDTH - filled)
                self.stream.write(f"\r[{bar}] {status}")
                self.stream.flush()
                self._last_draw, self._drawn = now, True
        elif fraction >= self._next_fraction:
            self.stream.write(f"{fraction:4.0%}  {status}\n")
            self.stream.flush()
            self._next_fraction = (int(fraction * 10 + 1e-9) + 1) / 10

    def close(self) -> None:
        """End the terminal line, if one was drawn."""
        if self._drawn:
            self.stream.write("\n")
            self._drawn = False


# --------------------------------------------------------------------------
# subcommands
# --------------------------------------------------------------------------


def _say_estimate(scene: Scene) -> None:
    """The run's cost before any work (sphablate.solver.resources.estimate_line), on stderr."""
    from sphablate.solver.resources import estimate_line

    print(f"sphablate: {estimate_line(scene.resolved()[0])} (upper estimates)", file=sys.stderr, flush=True)


def _cmd_scene(args: argparse.Namespace) -> int:
    if args.json_schema:
        import json

        from sphablate.scene import scene_json_schema

        print(json.dumps(scene_json_schema(), indent=2))
        return EXIT_OK
    scene = _load_scene(None if args.defaults else args.check, args.set)
    sys.stdout.write(scene.to_yaml())
    if args.check:
        _say_estimate(scene)
        for note in scene.scope_warnings():
            print(f"sphablate: warning: {note}", file=sys.stderr)
    return EXIT_OK


def _set_threads(n: int) -> None:
    """Run on exactly n numba threads (no measured choice) after checking 1 <= n <= numba.config.NUMBA_NUM_THREADS."""
    import numba

    from sphablate.solver import threads

    limit = numba.config.NUMBA_NUM_THREADS
    if not 1 <= n <= limit:
        raise InputError(f"--threads {n}: must be between 1 and {limit} "
                         "(numba.config.NUMBA_NUM_THREADS)")
    numba.set_num_threads(n)
    threads.set_thread_choice(n)


def _check_output(output: str, scene_path: str | None) -> None:
    """Refuse an output that is the scene file itself or not writable; warn on a name not ending in .nc."""
    from sphablate.io import check_writable

    if scene_path is not None and Path(output).resolve() == Path(scene_path).resolve():
        raise InputError(f"-o {output}: is the scene file itself; name a netCDF file (e.g. out.nc)")
    if not str(output).endswith(".nc"):
        print(f"sphablate: warning: -o {output}: the output is netCDF; its name does not end in .nc",
              file=sys.stderr)
    check_writable(output)


@contextlib.contextmanager
def _compile_notice(every_s: float = 15.0):
    """When this run will compile the kernels (the first for these sources): say so with the expected time, then
    every ``every_s`` how long it has taken, until the kernels are in the cache or the block ends."""
    from sphablate import _cache

    if _cache.solver_is_compiled():
        yield
        return
    print(f"sphablate: compiling the solver for this version of the sources (first run only, about "
          f"{_cache.COMPILE_SECONDS} s on a 2-core machine; then cached in {_cache.configure_numba_cache()})",
          file=sys.stderr, flush=True)
    done = threading.Event()
    started = time.monotonic()

    def tick():
        while not done.wait(every_s) and not _cache.solver_is_compiled():
            print(f"sphablate: compiling the solver: {time.monotonic() - started:.0f} s of about "
                  f"{_cache.COMPILE_SECONDS} s", file=sys.stderr, flush=True)

    ticker = threading.Thread(target=tick, daemon=True)
    ticker.start()
    try:
        yield
    finally:
        done.set()
        ticker.join()


def _cmd_run(args: argparse.Namespace) -> int:
    scene = _load_scene(args.scene, args.set)
    if args.threads is not None:
        _set_threads(args.threads)
    from sphablate.io import write_netcdf_atomic
    from sphablate.solver import simulate

    _check_output(args.output, args.scene)
    if not args.quiet:
        _say_estimate(scene)
    progress = None if args.quiet else Progress(sys.stderr)
    try:
        with contextlib.nullcontext() if args.quiet else _compile_notice():
            ds = simulate(scene, progress=progress, check_memory=not args.ignore_memory_limit)
    finally:
        if progress is not None:
            progress.close()
    write_netcdf_atomic(ds, args.output)
    if not args.quiet:
        compile_s = ds.attrs.get("compile_time_s", 0.0)
        print(f"wrote {args.output}: ablation depth {ds['ablation_depth'].item() * 1e6:.3f} um, "
              f"{ds.attrs['n_steps']} steps, wall time {ds.attrs['wall_time_s']:.1f} s"
              + (f" (+ {compile_s:.1f} s compiling or loading the kernels)" if compile_s >= 0.05 else ""),
              file=sys.stderr)
        print(f"model: {ds.attrs['dimension_simulated']}D, {ds.attrs['n_particles']} particles; "
              f"{ds.attrs['reduction']}", file=sys.stderr)
        if "crater_diameter" in ds:
            print(f"crater ({ds.attrs['crater_model']}): central depth {float(ds['ablation_depth']) * 1e6:.3f} um, "
                  f"diameter {float(ds['crater_diameter']) * 1e6:.2f} um (where it is "
                  f"{scene.output.crater_depth_threshold_um:g} um deep), volume "
                  f"{float(ds['crater_volume']) * 1e18:.4g} um3", file=sys.stderr)
        if "shielding_onset_time" in ds:
            from sphablate.solver.output import SHIELDING_ONSET_TRANSMISSION

            onset = float(ds["shielding_onset_time"])
            print(f"plume shielding: began at {onset * 1e9:.2f} ns, incident intensity "
                  f"{float(ds['shielding_onset_intensity']) * 1e-13:.3g} GW/cm2" if math.isfinite(onset) else
                  f"plume shielding: did not begin (the transmission on the axis stayed above "
                  f"{SHIELDING_ONSET_TRANSMISSION:g})", file=sys.stderr)
    return EXIT_OK


def _cmd_predict(args: argparse.Namespace) -> int:
    scene = _load_scene(args.scene, args.set)
    if args.threads is not None:
        _set_threads(args.threads)
    import json

    from sphablate.io import write_netcdf_atomic
    from sphablate.prediction import predict

    if args.output is not None:
        _check_output(args.output, args.scene)
    with _compile_notice():
        result = predict(scene, log=lambda text: print(f"sphablate: {text}", file=sys.stderr, flush=True))
    if args.output is not None:
        write_netcdf_atomic(result.dataset, args.output)
    if args.json:
        print(json.dumps(result.to_dict(), indent=2))
    else:
        print(f"depth {result.depth_um:.4f} +/- {result.discretisation_error_um:.2g} um (discretisation), "
              f"{'converged' if result.converged else 'NOT converged'} at {result.spacing_um:g} um in a "
              f"{result.geometry} {result.column_depth_um:g} um deep")
    return EXIT_OK


def _cmd_onset(args: argparse.Namespace) -> int:
    scene = _load_scene(args.scene, args.set)
    if args.threads is not None:
        _set_threads(args.threads)
    import dataclasses
    import json

    from sphablate.onset import ABLATION_THRESHOLD, FOUND, find_onset

    if (args.quantity == ABLATION_THRESHOLD) != (args.detection_depth_nm is not None):
        raise InputError(f"--detection-depth-nm = {args.detection_depth_nm}: give it with --quantity "
                         "ablation_threshold (the depth a crater must reach) and only then")
    depth = None if args.detection_depth_nm is None else args.detection_depth_nm * 1e-3
    with _compile_notice():
        onset = find_onset(scene, args.quantity, depth, tuple(args.range), args.resolution,
                           log=lambda text: print(f"sphablate: {text}", file=sys.stderr, flush=True))
    if args.json:
        print(json.dumps(dataclasses.asdict(onset), indent=2))
    elif onset.status != FOUND:
        print(f"{onset.quantity}: none found, {onset.status} [{args.range[0]:g}, {args.range[1]:g}] J/cm2")
    else:
        low, high = onset.bracket_J_cm2
        print(f"{onset.quantity} {onset.fluence_J_cm2:.4g} J/cm2 peak fluence (bracket {low:.4g}-{high:.4g}, "
              f"+/- {onset.discretisation_error_J_cm2:.2g} discretisation), "
              f"{'converged' if onset.converged else 'NOT converged'} at {onset.spacing_um:g} um")
    return EXIT_OK


# --------------------------------------------------------------------------
# data: dataset cards and measured points
# --------------------------------------------------------------------------


def _cmd_data_check(args: argparse.Namespace) -> int:
    from sphablate import datasets

    summaries = datasets.check_all(args.data_dir)
    for line in datasets.summary_lines(summaries):
        print(line)
    print(f"{len(summaries)} dataset(s) OK in {args.data_dir}")
    return EXIT_OK


def _cmd_data_import_wpd(args: argparse.Namespace) -> int:
    from sphablate import datasets

    card_path = Path(args.data_dir) / f"{args.dataset}.yaml"
    if not card_path.is_file():
        known = ", ".join(p.stem for p in datasets.card_paths(args.data_dir)) or "none"
        raise datasets.DatasetError(f"--dataset {args.dataset}: no card {card_path} (cards: {known})")
    card = datasets.load_card(card_path)
    frame = datasets.import_wpd(args.export, card, fluence_unit=args.fluence_unit,
                                depth_unit=args.depth_unit, note=args.note, replace=args.replace,
                                fluence_tolerance=args.fluence_tolerance, write=not args.dry_run)
    print(frame.to_string(index=False))
    if args.dry_run:
        print(f"{len(frame)} point(s) checked; nothing written (--dry-run)")
    else:
        print(f"wrote {len(frame)} point(s) to {card.points_path}; {card.path}: points: "
              f"{datasets.load_card(card.path).points_status}")
    return EXIT_OK


# --------------------------------------------------------------------------
# study: what the workflow's studies are
# --------------------------------------------------------------------------


def _cmd_study_summary(args: argparse.Namespace) -> int:
    import json

    try:
        from sphablate.study.config import load_config
        from sphablate.study.summary import TARGETS, count_jobs, format_summary, summarise
    except ImportError as exc:
        raise InputError(f"sphablate study needs the study extras ({exc.name} is not installed): "
                         "python -m pip install -e \".[study]\"") from None

    root = Path(args.directory)
    config = load_config(*args.configfile, root=root)
    summary = summarise(config, root)
    jobs = {}
    if not args.no_jobs:
        for name in summary["plans"]:
            target = TARGETS[name]
            print(f"sphablate: counting the jobs of `snakemake -n --forceall {target}` ...", file=sys.stderr,
                  flush=True)
            jobs[target] = count_jobs(target, args.configfile, root)
    if args.json:
        print(json.dumps({**summary, "jobs": jobs}, indent=2))
    else:
        print(format_summary(summary, jobs))
    return EXIT_OK


def _add_study_commands(commands) -> None:
    """The ``study`` subcommand group: ``study summary``."""
    study = commands.add_parser(
        "study", help="what the workflow's studies are (runs, jobs)",
        description="The validation study of the workflow (Snakefile, config/).",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = study.add_subparsers(dest="study_command", required=True, metavar="STUDY_COMMAND")
    summary = sub.add_parser(
        "summary", help="count the runs and jobs of every target without simulating",
        description="Expand the study config (config/config.yaml with the --configfile overlays merged over it, as "
                    "snakemake merges them) into its plans and print, per target, its runs (by kind; each one simulate "
                    "job), the uncertainty design and, from a Snakemake dry run of each target "
                    "(--forceall: as from empty results; nothing is run), its jobs.",
        epilog="examples:\n"
               "  sphablate study summary                      # the paper study\n"
               "  sphablate study summary --configfile config/quick.yaml --no-jobs\n"
               "  sphablate study summary --json > summary.json",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    summary.add_argument("--configfile", action="append", default=[], metavar="FILE",
                         help="a config overlay merged over config/config.yaml (repeatable, as snakemake's)")
    summary.add_argument("--directory", default=".", metavar="DIR",
                         help="the workflow's directory, holding Snakefile and config/ (default: .)")
    summary.add_argument("--no-jobs", action="store_true",
                         help="skip the Snakemake dry runs (about 20 s per target for the paper study)")
    summary.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    summary.set_defaults(func=_cmd_study_summary)


def _add_data_commands(commands) -> None:
    """The ``data`` subcommand group: ``data check`` and ``data import-wpd``."""
    from sphablate.datasets import DEFAULT_DIR, DEPTH_UNITS, FLUENCE_UNITS

    data = commands.add_parser(
        "data", help="check dataset cards, import digitised points",
        description="Experimental datasets: one card (YAML) plus one points CSV per dataset "
                    "in the data directory (see sphablate/datasets.py).",
        epilog="examples:\n"
               "  sphablate data check\n"
               "  sphablate data import-wpd fig10.csv --dataset colina2011_1064nm_35ns --dry-run\n"
               "  sphablate data import-wpd fig10.csv --dataset colina2011_1064nm_35ns",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    sub = data.add_subparsers(dest="data_command", required=True, metavar="DATA_COMMAND")
    check = sub.add_parser(
        "check", help="validate every card and points file",
        description="Validate every dataset card and its points file; print one line per "
                    "dataset. Exit 2 listing every problem.")
    check.add_argument("--data-dir", default=str(DEFAULT_DIR), metavar="DIR",
                       help=f"dataset directory (default: {DEFAULT_DIR})")
    check.set_defaults(func=_cmd_data_check)

    wpd = sub.add_parser(
        "import-wpd", help="turn a WebPlotDigitizer CSV export into a dataset's points file",
        description="Read a WebPlotDigitizer CSV export (x = fluence, y = depth in the source "
                    "figure's units), convert to J/cm2 and um, check every row (a malformed or "
                    "out-of-range row is refused with its line number and nothing is written), "
                    "write the dataset's points file and set the card's 'points:' to digitised.",
        epilog="examples:\n"
               "  sphablate data import-wpd fig10.csv --dataset colina2011_1064nm_35ns\n"
               "  sphablate data import-wpd fig8.csv --dataset lutey2013_1064nm_0p5ns "
               "--depth-unit nm --replace",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    wpd.add_argument("export", metavar="EXPORT.csv", help="WebPlotDigitizer CSV export of one series")
    wpd.add_argument("--dataset", required=True, metavar="ID", help="dataset id (its card is DIR/ID.yaml)")
    wpd.add_argument("--data-dir", default=str(DEFAULT_DIR), metavar="DIR",
                     help=f"dataset directory (default: {DEFAULT_DIR})")
    wpd.add_argument("--fluence-unit", choices=list(FLUENCE_UNITS), default=None,
                     help="x-axis unit of the export (default: the card's figure_units.fluence)")
    wpd.add_argument("--depth-unit", choices=list(DEPTH_UNITS), default=None,
                     help="y-axis unit of the export (default: the card's figure_units.depth)")
    wpd.add_argument("--note", default=None, help="note stored with each point "
                     "(default: the export's file name and the card's source figure)")
    wpd.add_argument("--fluence-tolerance", type=float, default=0.15, metavar="FRACTION",
                     help="allowed overshoot of the card's fluence range, as a fraction of "
                          "its span (default: 0.15)")
    wpd.add_argument("--replace", action="store_true", help="replace points already in the file")
    wpd.add_argument("--dry-run", action="store_true", help="check and print; write nothing")
    wpd.set_defaults(func=_cmd_data_import_wpd)


# --------------------------------------------------------------------------
# parser and entry point
# --------------------------------------------------------------------------


def build_parser() -> argparse.ArgumentParser:
    """The argument parser; each subcommand stores its handler in ``func``."""
    parser = argparse.ArgumentParser(
        prog="sphablate",
        description="SPH simulation of nanosecond pulsed laser ablation.",
        epilog="examples:\n"
               "  sphablate scene --defaults > scene.yaml\n"
               "  sphablate scene --check scene.yaml --set laser.fluence_J_cm2=12.9\n"
               "  sphablate run scene.yaml -o results/run.nc --threads 4\n"
               "  sphablate predict scene.yaml --json\n\n"
               "exit codes: 0 success, 1 simulation failed (NaN/Inf), 2 bad input, 130 interrupted, "
               "143 terminated",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    scene = commands.add_parser(
        "scene", help="print the default scene, or check a scene file",
        description="Print the complete default scene as commented YAML, or validate a "
                    "scene file and print it fully resolved (defaults filled in).",
        epilog="examples:\n"
               "  sphablate scene --defaults > scene.yaml\n"
               "  sphablate scene --check scene.yaml\n"
               "  sphablate scene --check scene.yaml --set domain.dimension=1 "
               "--set domain.size_um=[10.4]\n"
               "  sphablate scene --json-schema > scene.schema.json   # for editors and validators",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    which = scene.add_mutually_exclusive_group(required=True)
    which.add_argument("--defaults", action="store_true", help="print the default scene")
    which.add_argument("--check", metavar="FILE", help="validate FILE and print the resolved scene")
    which.add_argument("--json-schema", action="store_true",
                       help="print the scene's JSON Schema (draft 2020-12: every key, its type, default and doc)")
    scene.add_argument("--set", action="append", default=[], type=_assignment,
                       metavar="KEY=VALUE", help=_SET_HELP)
    scene.set_defaults(func=_cmd_scene)

    run = commands.add_parser(
        "run", help="run a simulation and write a NetCDF file",
        description="Validate the scene, run the simulation and write the results to a "
                    "NetCDF file. The output appears only when the run succeeds.",
        epilog="examples:\n"
               "  sphablate run scene.yaml -o out.nc\n"
               "  sphablate run scene.yaml -o out.nc --set laser.fluence_J_cm2=12.9 "
               "--set physics.evaporation=false\n"
               "  sphablate run scene.yaml -o out.nc --quiet --threads 2",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    _add_scene_arguments(run)
    run.add_argument("-o", "--output", required=True, type=Path, metavar="OUT.nc",
                     help="NetCDF file to write (parent directories are created)")
    run.add_argument("--quiet", action="store_true", help="no progress display and no summary")
    run.add_argument("--ignore-memory-limit", action="store_true",
                     help="run even when the estimated memory exceeds this machine's (refused by default)")
    run.set_defaults(func=_cmd_run)

    pred = commands.add_parser(
        "predict", help="the model's converged crater-centre depth for a scene, with its discretisation error",
        description="The prediction for the scene's laser, material and physics: the crater-centre depth "
                    "(a flat spot: a 1D column, no cold side wall; a gaussian or top_hat spot: the crater "
                    "model), in a column deep enough for its bottom sink to be irrelevant, refined from 0.2 um "
                    "until its finest three depths establish an order of convergence and bound the error within "
                    "numerics.depth_tolerance (the grid convergence index). The scene's domain is replaced; "
                    "what was chosen and why goes to stderr, the result to stdout.",
        epilog="examples:\n"
               "  sphablate predict scene.yaml\n"
               "  sphablate predict scene.yaml --set laser.fluence_J_cm2=20 --set laser.wavelength_nm=1064 "
               "--set laser.pulse_duration_ns=0.5 --json\n"
               "  sphablate predict scene.yaml -o prediction.nc",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    _add_scene_arguments(pred)
    pred.add_argument("--json", action="store_true", help="print one JSON object (depth_um, "
                      "discretisation_error_um, geometry, spacing_um, converged, ...) on stdout")
    pred.add_argument("-o", "--output", type=Path, metavar="OUT.nc",
                      help="also write the finest run with the refinement as a NetCDF file")
    pred.set_defaults(func=_cmd_predict)

    onset = commands.add_parser(
        "onset", help="the model's onset fluence of phase explosion or of a detectable crater, converged",
        description="The lowest peak fluence at which the prediction shows phase explosion "
                    "(phase_explosion_onset) or a crater at least --detection-depth-nm deep (ablation_threshold), "
                    "in the prediction's 1D column: a geometric bisection to --resolution, repeated at 0.2, 0.1, "
                    "0.05, ... um until the onsets settle as a prediction's depths do. The scene's fluence and "
                    "domain are replaced; each bisection goes to stderr, the result to stdout.",
        epilog="examples:\n"
               "  sphablate onset scene.yaml --set laser.wavelength_nm=1064 --set laser.pulse_duration_ns=5\n"
               "  sphablate onset scene.yaml --quantity ablation_threshold --detection-depth-nm 20 --json",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    _add_scene_arguments(onset)
    onset.add_argument("--quantity", choices=ONSET_QUANTITIES, default=ONSET_QUANTITIES[0],
                       help="what to find (default: %(default)s)")
    onset.add_argument("--detection-depth-nm", type=float, metavar="NM",
                       help="ablation_threshold: the depth a crater must reach to count")
    onset.add_argument("--range", type=float, nargs=2, default=[0.5, 46.5], metavar=("LOW", "HIGH"),
                       help="peak fluences [J/cm2] to search (default: 0.5 46.5, the paper's validated range)")
    onset.add_argument("--resolution", type=float, default=0.01,
                       help="stop bisecting when the bracket's high / low <= 1 + this (default: %(default)s)")
    onset.add_argument("--json", action="store_true", help="print the onset as one JSON object on stdout")
    onset.set_defaults(func=_cmd_onset)
    _add_data_commands(commands)
    _add_study_commands(commands)
    return parser


def _add_scene_arguments(parser: argparse.ArgumentParser) -> None:
    """The arguments every command that simulates a scene takes: the scene file, --set, --threads."""
    parser.add_argument("scene", metavar="SCENE.yaml", help="scene file (partial scenes are completed with the "
                        "defaults; see `sphablate scene --defaults`)")
    parser.add_argument("--set", action="append", default=[], type=_assignment, metavar="KEY=VALUE", help=_SET_HELP)
    parser.add_argument("--threads", type=int, metavar="N",
                        help="exactly N numba threads, 1 <= N <= NUMBA_NUM_THREADS (default: auto, the faster of 1 "
                             "and numba's count, measured on the run's own steps as it goes: right on an idle and "
                             "on a busy machine)")


def _input_errors() -> tuple[type[BaseException], ...]:
    """Exception types reported as bad input (exit code 2): every InputError (scene, dataset, material, study,
    command line), a run too large for the machine, a path that cannot be used."""
    return (InputError, ResourceError, FileNotFoundError, IsADirectoryError, NotADirectoryError, PermissionError)


def _describe(exc: BaseException) -> str:
    if isinstance(exc, OSError) and exc.filename is not None:
        return f"{exc.filename}: {exc.strerror}"
    return str(exc)


class _Terminated(Exception):
    """SIGTERM, raised in the main thread so that partial outputs are cleaned up (exit code 143)."""


def _raise_terminated(signum, frame):
    raise _Terminated()


def _print_warning(message, category, filename, lineno, file=None, line=None):
    """Show a SphablateWarning as one ``sphablate: warning:`` line on stderr (others as Python does)."""
    if issubclass(category, SphablateWarning):
        print(f"sphablate: warning: {message}", file=sys.stderr)
    else:
        _show_python_warning(message, category, filename, lineno, file, line)


def _signal_in_chain(exc: BaseException):
    """KeyboardInterrupt or _Terminated when ``exc`` is one or one of them caused it (numba's runtime turns an
    interrupt that arrives inside its callbacks into a SystemError whose cause is the interrupt); else None."""
    seen = set()
    while exc is not None and id(exc) not in seen:
        seen.add(id(exc))
        for kind in (KeyboardInterrupt, _Terminated):
            if isinstance(exc, kind):
                return kind
        exc = exc.__cause__ or exc.__context__
    return None


def main(argv: list[str] | None = None) -> int:
    """Run the command line; return the exit code.

    Parameters
    ----------
    argv : list of str, optional
        Arguments without the program name (default: ``sys.argv[1:]``).
    """
    args = build_parser().parse_args(argv)
    previous = signal.signal(signal.SIGTERM, _raise_terminated)
    warnings.showwarning = _print_warning
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("always", SphablateWarning)
            return args.func(args)
    except (KeyboardInterrupt, Exception) as exc:
        # the signal itself, or one that numba re-raised as another exception caused by it
        signalled = _signal_in_chain(exc)
        if signalled is not None:
            print(f"sphablate: {'interrupted' if signalled is KeyboardInterrupt else 'terminated'}", file=sys.stderr)
            return EXIT_INTERRUPTED if signalled is KeyboardInterrupt else EXIT_TERMINATED
        if isinstance(exc, SimulationError):
            print(f"sphablate: simulation failed: {exc}", file=sys.stderr)
            return EXIT_FAILED
        if not isinstance(exc, _input_errors()):
            raise
        for line in _describe(exc).splitlines():
            print(f"sphablate: error: {line}", file=sys.stderr)
        return EXIT_BAD_INPUT
    finally:
        signal.signal(signal.SIGTERM, previous)
        warnings.showwarning = _show_python_warning


if __name__ == "__main__":
    sys.exit(main())
