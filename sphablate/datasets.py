"""Experimental datasets: cards (YAML metadata) and their measured points (CSV).

A card's ``kind`` says what it holds: ``depth`` (the default, this module: depth against fluence, its points in a
CSV) or ``threshold`` (one measured onset of phase explosion or ablation: :mod:`sphablate.threshold_cards`). A
depth dataset is two files in one directory (``data/experimental/`` by default):

``<id>.yaml`` -- the card::

    format: sphablate-dataset/1
    id: lutey2013_515nm_10ns_single
    title: Lutey et al. 2013, 515 nm, 10 ns, single pulse
    citation: "Lutey AH, Sozzi M, ... Appl Surf Sci 2013;285:300-8."
    doi: 10.1016/j.apsusc.2013.08.054        # or null, with doi_note saying why
    source_figure: "Zhong et al. 2024, Fig. 7 (triangles)"
    wavelength_nm: 515
    pulse_duration_ns: 10
    pulse_mode: single                       # single | multi
    fluence_range_J_cm2: [5, 35]
    target: ...
    surface: ...
    depth_measurement: ...
    solid_reflectivity: null                 # optional override of the material's R
    surface_roughness_um: 0.7                # optional: the target's Ra as the source states it (metadata)
    beam: {spatial_profile: gaussian, spot_radius_um: 15, fluence_convention: peak,   # optional: the
           pulses: 1, repetition_rate_kHz: null}                                      # experiment's spot/train
    figure_units: {fluence: J/cm2, depth: um}   # axis units of the source figure
    accept_depth_um: [0, 10]                 # sanity bounds for imported points
    points_file: lutey2013_515nm_10ns_single.csv
    points: awaiting digitisation            # | digitised | synthetic

``<points_file>`` -- the measured points, one per row, with the header
``fluence_J_cm2,depth_um,depth_err_um,note`` (``depth_err_um`` may be empty).

``points`` states where the rows stand: ``awaiting digitisation`` (the CSV holds
the header only), ``digitised`` (rows read off the source figure) or
``synthetic`` (made-up rows for tests; never mixed with measured data).
:func:`check_all` enforces that the statement and the file agree.
:func:`import_wpd` turns a WebPlotDigitizer CSV export into a points file.

Never write a depth that was not measured: the points file holds only values
read from the source (or, for ``synthetic`` cards under ``tests/``, values
labelled as such).
"""

from __future__ import annotations

import csv
import io
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import yaml

if TYPE_CHECKING:  # pandas loads on first use: the command line starts without it
    import pandas as pd

from .io import write_text_atomic
from .physics.pulse_duration import PULSE_DURATION_DEFINITIONS
from .schema import REQUIRED, Bool, Choice, InputError, Mapping, Number, NumberList, Param, Text, check_fields, defaults

__all__ = [
    "DEFAULT_DIR", "DEPTH", "FORMAT", "KINDS", "POINTS_COLUMNS", "POINTS_STATUSES", "THRESHOLD", "Card", "DatasetError",
    "LaserCard",
    "check_all", "import_wpd", "load_card", "load_cards", "load_points", "read_wpd",
]

FORMAT = "sphablate-dataset/1"
DEFAULT_DIR = Path("data/experimental")
POINTS_COLUMNS = ("fluence_J_cm2", "depth_um", "depth_err_um", "note")
#: decimals of a fluence [J/cm2] that name the run simulating it: points whose fluences agree to these are one run,
#: so one point (the one rule of the planner, the points files and the importer; :func:`run_fluence`)
FLUENCE_DECIMALS = 3
#: significant digits a points file keeps of a value: more than any digitised figure resolves, and enough that two
#: values the importer shows as distinct stay distinct
WRITTEN_DIGITS = 10


def run_fluence(fluence: float) -> float:
    """The fluence [J/cm2] of the run that simulates ``fluence``: rounded to :data:`FLUENCE_DECIMALS`.

    >>> run_fluence(15.0145), run_fluence(14.99998)
    (15.014, 15.0)
    """
    return round(float(fluence), FLUENCE_DECIMALS)


def repeated_fluences(fluences) -> list[float]:
    """The run fluences (:func:`run_fluence`) that more than one of ``fluences`` maps to, sorted."""
    seen, repeated = set(), set()
    for f in fluences:
        key = run_fluence(f)
        (repeated if key in seen else seen).add(key)
    return sorted(repeated)


def _repeated_message(where: str, repeated: list[float]) -> str:
    return (f"{where}: more than one point at {', '.join(f'{f:g}' for f in repeated)} J/cm2 (fluences equal to "
            f"{FLUENCE_DECIMALS} decimals are one run): give repeated measurements as one point (their mean, the "
            "spread in depth_err_um), or remove the duplicated row")
AWAITING, DIGITISED, SYNTHETIC = "awaiting digitisation", "digitised", "synthetic"
POINTS_STATUSES = (AWAITING, DIGITISED, SYNTHETIC)
PULSE_MODES = ("single", "multi")
#: the kinds of card: depth against fluence (this module) and a measured onset (:mod:`sphablate.threshold_cards`)
DEPTH, THRESHOLD = "depth", "threshold"
KINDS = (DEPTH, THRESHOLD)

#: unit name -> factor to the card's canonical unit (J/cm2 for fluence, um for depth)
FLUENCE_UNITS = {"J/cm2": 1.0, "mJ/cm2": 1e-3, "J/m2": 1e-4, "kJ/m2": 1e-1}
DEPTH_UNITS = {"um": 1.0, "nm": 1e-3, "mm": 1e3, "m": 1e6}

_ID_PATTERN = r"[a-z0-9][a-z0-9_]*"
_NULLABLE_TEXT = Text(nullable=True)

#: the keys every kind of card shares: its identity, its source and the laser (default REQUIRED: none; a one-line doc
#: and the value type)
COMMON_SPEC = {
    "format": Param(REQUIRED, "the card format", Choice(FORMAT)),
    "kind": Param(DEPTH, "what the card holds: depth (depth against fluence, the default) or threshold (a measured "
                         "onset, sphablate.threshold_cards)", Choice(*KINDS)),
    "id": Param(REQUIRED, "dataset id, the card's file stem", Text(pattern=_ID_PATTERN,
                                                                  what="lower case letters, digits and _")),
    "title": Param(REQUIRED, "one-line title", Text()),
    "citation": Param(REQUIRED, "the full citation of the measurements", Text()),
    "doi": Param(None, "the source's DOI; null with doi_note saying why (never invent a DOI)", _NULLABLE_TEXT),
    "doi_note": Param(None, "why doi is null", _NULLABLE_TEXT),
    "laser": Param(None, "the laser as the source names it", _NULLABLE_TEXT),
    "wavelength_nm": Param(REQUIRED, "laser wavelength", Number(200, 2000, unit="nm")),
    "pulse_duration_ns": Param(REQUIRED, "pulse duration used in the simulation",
                               Number(0, low_open=True, unit="ns")),
    "pulse_duration_definition": Param(
        "fwhm", "what pulse_duration_ns is: fwhm (the full width at half maximum, a laser's pulse duration by "
        "convention) or window (the Eq. 12 window, the paper's reading); the card's prediction runs it",
        Choice(*PULSE_DURATION_DEFINITIONS)),
    "pulse_duration_note": Param(None, "how the source states the pulse duration (and whether it says FWHM)",
                                 _NULLABLE_TEXT),
    "target": Param(REQUIRED, "the target material and its preparation", Text()),
    "surface": Param(REQUIRED, "the target's surface as the source describes it", Text()),
    "surface_roughness_um": Param(None, "the target's Ra as the source states it (metadata)",
                                  Number(0, unit="um", nullable=True)),
    "solid_reflectivity": Param(None, "override of the material's solid reflectivity R; null: the material's",
                                Number(0, 1, high_open=True, nullable=True)),
    "beam": Param(None, "the experiment's spot and pulse train as scene laser keys (spatial_profile, spot_radius_um, "
                        "fluence_convention, pulses, repetition_rate_kHz); null: not stated", Mapping(nullable=True)),
    "beam_note": Param(None, "where the beam comes from", _NULLABLE_TEXT),
    "synthetic": Param(False, "true for made-up test data (never in data/experimental/)", Bool()),
    "notes": Param(None, "anything else a reader should know", _NULLABLE_TEXT),
}
#: every key of a depth card (:data:`COMMON_SPEC` and the depth-against-fluence keys; checks across keys, and what a
#: schema cannot say, in :func:`_card_errors`)
CARD_SPEC = {
    **COMMON_SPEC,
    "source_figure": Param(REQUIRED, "the figure (and symbols) the points are read from", Text()),
    "pulse_mode": Param(REQUIRED, "single pulse or a multi-pulse average", Choice(*PULSE_MODES)),
    "fluence_range_J_cm2": Param(REQUIRED, "[lowest, highest] fluence of the source figure",
                                 NumberList(Number(0, low_open=True, unit="J/cm2"), min_length=2, max_length=2)),
    "depth_measurement": Param(REQUIRED, "how the depths were measured", Text()),
    "figure_units": Param({}, "axis units of the source figure: {fluence: J/cm2 | mJ/cm2 | J/m2 | kJ/m2, "
                              "depth: um | nm | mm | m}", Mapping()),
    "accept_depth_um": Param([0.0, 20.0], "sanity bounds [low, high] for imported depths (not data: a guard against "
                                          "unit slips)", NumberList(Number(0, unit="um"), min_length=2, max_length=2)),
    "points_file": Param(REQUIRED, "the points CSV, relative to the card", Text()),
    "points": Param(REQUIRED, "where the points stand", Choice(*POINTS_STATUSES)),
}
#: the laser keys of the scene a card's ``beam`` may set (what the experiment's spot and pulse train were)
BEAM_KEYS = ("spatial_profile", "spot_radius_um", "fluence_convention", "pulses", "repetition_rate_kHz")


class DatasetError(InputError):
    """A malformed card, points file or digitiser export; ``errors`` lists every problem."""


@dataclass(frozen=True)
class LaserCard:
    """What every kind of card has: its id, file, fields and the laser the experiment used.

    Attributes
    ----------
    id : str
        Dataset id (lower case, digits and ``_``; equals the card's file stem).
    path : Path
        The card file.
    data : dict
        The card's fields, validated and completed with the defaults of its spec.
    """

    id: str
    path: Path
    data: dict = field(repr=False)

    @property
    def kind(self) -> str:
        """``depth`` or ``threshold``."""
        return self.data["kind"]

    @property
    def wavelength_nm(self) -> float:
        """Laser wavelength [nm]."""
        return float(self.data["wavelength_nm"])

    @property
    def pulse_duration_ns(self) -> float:
        """Pulse duration [ns] used in the simulation."""
        return float(self.data["pulse_duration_ns"])

    @property
    def pulse_duration_definition(self) -> str:
        """What :attr:`pulse_duration_ns` is: ``fwhm`` or ``window`` (:mod:`sphablate.physics.pulse_duration`)."""
        return self.data["pulse_duration_definition"]

    @property
    def solid_reflectivity(self) -> float | None:
        """Solid reflectivity override, or None for the material's own value."""
        value = self.data["solid_reflectivity"]
        return None if value is None else float(value)

    @property
    def beam(self) -> dict:
        """The experiment's spot and pulse train as scene ``laser`` keys (:data:`BEAM_KEYS`); {} if not stated."""
        return {k: v for k, v in (self.data["beam"] or {}).items() if v is not None}

    @property
    def synthetic(self) -> bool:
        """True for made-up test data."""
        return bool(self.data["synthetic"])

    @property
    def title(self) -> str:
        return self.data["title"]

    def laser_label(self) -> str:
        """Short laser description, e.g. ``515 nm, 10 ns``."""
        return f"{self.wavelength_nm:g} nm, {self.pulse_duration_ns:g} ns"


@dataclass(frozen=True)
class Card(LaserCard):
    """A validated depth card (``kind: depth``, the default): depth against fluence, its points in a CSV."""

    @property
    def fluence_range(self) -> tuple[float, float]:
        """(lowest, highest) fluence of the source figure [J/cm2]."""
        lo, hi = self.data["fluence_range_J_cm2"]
        return float(lo), float(hi)

    @property
    def points_path(self) -> Path:
        """The points CSV (relative paths are relative to the card's directory)."""
        return self.path.parent / self.data["points_file"]

    @property
    def points_status(self) -> str:
        """``awaiting digitisation``, ``digitised`` or ``synthetic``."""
        return self.data["points"]

    @property
    def pulse_mode(self) -> str:
        return self.data["pulse_mode"]

    @property
    def figure_units(self) -> dict:
        """Axis units of the source figure: ``{"fluence": ..., "depth": ...}``."""
        units = {"fluence": "J/cm2", "depth": "um"}
        units.update(self.data["figure_units"])
        return units

    @property
    def accept_depth_um(self) -> tuple[float, float]:
        """Sanity bounds [um] for imported depths (not data: a guard against unit slips)."""
        lo, hi = self.data["accept_depth_um"]
        return float(lo), float(hi)

    def points(self) -> pd.DataFrame:
        """The measured points (see :func:`load_points`)."""
        return load_points(self.points_path)


# --------------------------------------------------------------------------
# cards
# --------------------------------------------------------------------------


def _beam_errors(beam: dict, path: Path) -> list[str]:
    """Problems of a card's ``beam``: keys outside :data:`BEAM_KEYS`, or values the scene refuses."""
    from sphablate.scene import Scene, SceneError

    unknown = sorted(set(beam) - set(BEAM_KEYS))
    if unknown:
        return [f"{path}: beam: unknown keys {', '.join(unknown)} (allowed: {', '.join(BEAM_KEYS)})"]
    try:
        Scene.from_dict({"laser": {k: v for k, v in beam.items() if v is not None}})
    except SceneError as exc:
        return [f"{path}: beam: {line}" for line in exc.errors]
    return []


def common_errors(data: dict, path: Path) -> list[str]:
    """Problems of the keys every kind of card shares that a schema cannot say: the id is the file stem, a null DOI
    has its note, the beam is a valid scene."""
    errors = []
    if data["id"] != path.stem:
        errors.append(f"{path}: id = {data['id']!r} must equal the file name stem {path.stem!r}")
    if data["doi"] is None and not data["doi_note"]:
        errors.append(f"{path}: doi is null: add doi_note saying why (never invent a DOI)")
    return errors + _beam_errors(data["beam"] or {}, path)


def _card_errors(doc: dict, path: Path) -> tuple[dict, list[str]]:
    """(the depth card completed with its defaults, every problem of it): each key by :data:`CARD_SPEC`, then what a
    schema cannot say (:func:`common_errors`, a synthetic card says so, ranges are ordered, the figure's units are
    known)."""
    data, problems = check_fields(CARD_SPEC, {**defaults(CARD_SPEC), **doc})
    errors = [f"{path}: {problem}" for problem in problems]
    if errors:
        return data, errors
    errors += common_errors(data, path)
    low, high = data["fluence_range_J_cm2"]
    if not low <= high:
        errors.append(f"{path}: fluence_range_J_cm2 = {[low, high]}: [low, high] with low <= high")
    if data["points"] == SYNTHETIC and not data["synthetic"]:
        errors.append(f"{path}: points = 'synthetic' needs 'synthetic: true' on the card")
    if data["synthetic"] and data["points"] != SYNTHETIC:
        errors.append(f"{path}: a synthetic card must say points: synthetic")
    units = data["figure_units"]
    if set(units) - {"fluence", "depth"}:
        errors.append(f"{path}: figure_units takes the keys fluence and depth")
    if units.get("fluence", "J/cm2") not in FLUENCE_UNITS:
        errors.append(f"{path}: figure_units.fluence = {units['fluence']!r}: one of " + ", ".join(FLUENCE_UNITS))
    if units.get("depth", "um") not in DEPTH_UNITS:
        errors.append(f"{path}: figure_units.depth = {units['depth']!r}: one of " + ", ".join(DEPTH_UNITS))
    low, high = data["accept_depth_um"]
    if not low < high:
        errors.append(f"{path}: accept_depth_um = {[low, high]}: [low, high] with low < high")
    return data, errors


def load_card(path: str | Path) -> LaserCard:
    """Read and validate one card: a :class:`Card` (``kind: depth``, the default) or a
    :class:`sphablate.threshold_cards.ThresholdCard` (``kind: threshold``).

    Raises
    ------
    DatasetError
        Listing every problem of the card.
    """
    from . import threshold_cards

    path = Path(path)
    try:
        doc = yaml.safe_load(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise DatasetError(f"{path}: no such card") from None
    except yaml.YAMLError as exc:
        raise DatasetError(f"{path}: not valid YAML: " + " ".join(str(exc).split())) from None
    if not isinstance(doc, dict):
        raise DatasetError(f"{path}: a card must be a YAML mapping")
    kind = doc.get("kind", DEPTH)
    if kind not in KINDS:
        raise DatasetError(f"{path}: kind = {kind!r}: one of {', '.join(KINDS)} (no key: depth)")
    check, make = ((_card_errors, Card) if kind == DEPTH else
                   (threshold_cards.card_errors, threshold_cards.ThresholdCard))
    data, errors = check(doc, path)
    if errors:
        raise DatasetError(errors)
    return make(data["id"], path, data)


def card_paths(directory: str | Path = DEFAULT_DIR) -> list[Path]:
    """Card files (``*.yaml``) of a dataset directory, sorted by name."""
    return sorted(Path(directory).glob("*.yaml"))


def load_cards(directory: str | Path = DEFAULT_DIR, kind: str = DEPTH) -> dict:
    """The cards of one ``kind`` (``depth``: :class:`Card`; ``threshold``:
    :class:`~sphablate.threshold_cards.ThresholdCard`) of a directory, by id (raises DatasetError listing every bad
    card of any kind)."""
    cards, errors = {}, []
    for path in card_paths(directory):
        try:
            card = load_card(path)
        except DatasetError as exc:
            errors += exc.errors
            continue
        if card.kind == kind:
            cards[card.id] = card
    if errors:
        raise DatasetError(errors)
    return cards


# --------------------------------------------------------------------------
# points files
# --------------------------------------------------------------------------


def _float_cell(text: str, what: str, where: str, allow_empty: bool = False) -> float:
    text = text.strip()
    if not text and allow_empty:
        return math.nan
    try:
        value = float(text)
    except ValueError:
        raise DatasetError(f"{where}: {what} = {text!r} is not a number") from None
    if not math.isfinite(value):
        raise DatasetError(f"{where}: {what} = {text!r} is not finite")
    return value


def load_points(path: str | Path) -> pd.DataFrame:
    """Read a points CSV strictly.

    Returns
    -------
    pandas.DataFrame
        Columns ``fluence_J_cm2`` [J/cm2], ``depth_um`` [um], ``depth_err_um``
        [um, NaN when not given] and ``note`` (str); zero rows when the file
        holds the header only.

    Raises
    ------
    DatasetError
        Missing file, wrong header, or a malformed row (named by line number).
    """
    path = Path(path)
    if not path.is_file():
        raise DatasetError(f"{path}: no such points file")
    rows, problems = [], []
    # utf-8-sig: Excel's "CSV UTF-8" starts the file with a byte-order mark
    with path.open(newline="", encoding="utf-8-sig") as handle:
        reader = csv.reader(handle)
        header = next(reader, None)
        if header is None or tuple(h.strip() for h in header) != POINTS_COLUMNS:
            raise DatasetError(f"{path}:1: header must be {','.join(POINTS_COLUMNS)}, "
                               f"not {','.join(header or [])!r}")
        for row in reader:
            where = f"{path}:{reader.line_num}"
            if not row or all(not cell.strip() for cell in row):
                continue
            if len(row) != len(POINTS_COLUMNS):
                problems.append(f"{where}: expected {len(POINTS_COLUMNS)} columns, found {len(row)}")
                continue
            try:
                fluence = _float_cell(row[0], "fluence_J_cm2", where)
                depth = _float_cell(row[1], "depth_um", where)
                err = _float_cell(row[2], "depth_err_um", where, allow_empty=True)
            except DatasetError as exc:
                problems += exc.errors
                continue
            if fluence <= 0:
                problems.append(f"{where}: fluence_J_cm2 = {fluence:g} must be > 0")
            if depth < 0:
                problems.append(f"{where}: depth_um = {depth:g} must be >= 0")
            if not (math.isnan(err) or err >= 0):
                problems.append(f"{where}: depth_err_um = {err:g} must be >= 0 or empty")
            rows.append((fluence, depth, err, row[3].strip()))
    repeated = repeated_fluences(row[0] for row in rows)
    if repeated:
        problems.append(_repeated_message(str(path), repeated))
    if problems:
        raise DatasetError(problems)
    import pandas as pd

    frame = pd.DataFrame(rows, columns=list(POINTS_COLUMNS))
    return frame.astype({"fluence_J_cm2": float, "depth_um": float, "depth_err_um": float,
                         "note": str})


def write_points(frame: pd.DataFrame, path: str | Path) -> None:
    """Write a points table with the standard header (atomically: temp file + rename)."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(POINTS_COLUMNS)
    for row in frame.itertuples(index=False):
        d = WRITTEN_DIGITS
        err = "" if row.depth_err_um is None or math.isnan(row.depth_err_um) else f"{row.depth_err_um:.{d}g}"
        writer.writerow([f"{row.fluence_J_cm2:.{d}g}", f"{row.depth_um:.{d}g}", err, row.note])
    write_text_atomic(buffer.getvalue(), path)


def check_all(directory: str | Path = DEFAULT_DIR) -> list[dict]:
    """Validate every card and its points file.

    Checks each card's fields (a threshold card: :func:`sphablate.threshold_cards.card_errors`); of a depth card,
    that the points file exists with the right
    header and well-formed rows, that ``points`` agrees with the file (header
    only <=> ``awaiting digitisation``), that ids are unique, that no two
    cards share a points file, that no fluence has two points and that every
    depth lies within the card's ``accept_depth_um``.

    Returns
    -------
    list of dict
        One summary per dataset: ``id``, ``kind``, ``points`` (status), ``n_points``,
        ``fluence_range`` (a threshold card: its measured onset's range) and ``points_file``.

    Raises
    ------
    DatasetError
        Listing every problem found (all cards are checked before raising).
    """
    directory = Path(directory)
    paths = card_paths(directory)
    errors: list[str] = []
    if not directory.is_dir():
        raise DatasetError(f"{directory}: no such dataset directory")
    if not paths:
        errors.append(f"{directory}: no dataset cards (*.yaml)")
    summaries, used = [], {}
    for path in paths:
        try:
            card = load_card(path)
        except DatasetError as exc:
            errors += exc.errors
            continue
        if card.kind == THRESHOLD:
            summaries.append(card.summary())
            continue
        points_path = card.points_path.resolve()
        if points_path in used:
            errors.append(f"{path}: points_file {card.data['points_file']} is also used by {used[points_path]}")
        used[points_path] = card.id
        try:
            points = card.points()
        except DatasetError as exc:
            errors += exc.errors
            continue
        n = len(points)
        if card.points_status == AWAITING and n:
            errors.append(f"{path}: points: awaiting digitisation, but {card.data['points_file']} "
                          f"holds {n} rows (set points: digitised)")
        if card.points_status != AWAITING and not n:
            errors.append(f"{path}: points: {card.points_status}, but {card.data['points_file']} "
                          "holds no rows (set points: awaiting digitisation)")
        lo, hi = card.fluence_range
        outside = points[(points.fluence_J_cm2 < 0.5 * lo) | (points.fluence_J_cm2 > 2 * hi)]
        if len(outside):
            errors.append(f"{path}: points at {', '.join(f'{f:g}' for f in outside.fluence_J_cm2)} "
                          f"J/cm2 lie far outside fluence_range_J_cm2 {[lo, hi]}")
        d_lo, d_hi = card.accept_depth_um
        implausible = points[(points.depth_um < d_lo) | (points.depth_um > d_hi)]
        if len(implausible):
            errors.append(f"{path}: depths {', '.join(f'{d:g}' for d in implausible.depth_um)} um in "
                          f"{card.data['points_file']} lie outside the card's accept_depth_um {[d_lo, d_hi]}: "
                          "values in nm written as um? (depth_um is in micrometres)")
        summaries.append({"id": card.id, "kind": DEPTH, "points": card.points_status, "n_points": n,
                          "fluence_range": (lo, hi), "points_file": str(card.points_path)})
    if errors:
        raise DatasetError(errors)
    return summaries


# --------------------------------------------------------------------------
# WebPlotDigitizer import
# --------------------------------------------------------------------------


def read_wpd(path: str | Path) -> list[tuple[int, float, float]]:
    """Read a WebPlotDigitizer CSV export of one data series.

    WebPlotDigitizer writes one ``x,y`` pair per line (``x`` the fluence, ``y``
    the depth, in the figure's axis units); an "export all" file starts with a
    series-name line and an ``X,Y`` line. Leading lines without any number in
    them are taken as such headers; a line with a number in it is data, and every
    data line must be a pair of numbers (empty lines are skipped), so a malformed
    first row is refused, not taken for a header. A European-locale export (``;``
    between the cells and a decimal comma, ``7,5;0,05``), tab-separated cells and
    quoted cells (``"7.5","0.05"``) are read as such.

    Returns
    -------
    list of (line number, x, y)

    Raises
    ------
    DatasetError
        One message per malformed line, with its line number; or no data at all.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise DatasetError(f"{path}: no such file") from None
    rows, problems, started = [], [], False
    for number, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped:
            continue
        cells = _wpd_cells(stripped)
        numeric = [_wpd_number(cell) for cell in cells]
        if not started and all(v is None for v in numeric):
            continue  # header line (series name, "X,Y")
        started = True
        where = f"{path}:{number}"
        if len(cells) != 2:
            problems.append(f"{where}: expected 2 columns (fluence, depth), found {len(cells)}: {stripped!r}")
        elif any(v is None for v in numeric):
            problems.append(f"{where}: not a pair of numbers: {stripped!r}")
        elif not all(math.isfinite(v) for v in numeric):
            problems.append(f"{where}: non-finite value: {stripped!r}")
        else:
            rows.append((number, numeric[0], numeric[1]))
    if problems:
        raise DatasetError(problems)
    if not rows:
        raise DatasetError(f"{path}: no data rows (expected fluence,depth pairs, or fluence;depth with "
                           "decimal commas)")
    return rows


def _wpd_cells(line: str) -> list[str]:
    """The cells of one export line: ``;``- or tab-separated if it has one (then a comma is a decimal comma), else
    ``,``-separated; quoted cells are unquoted (a comma inside quotes is a decimal comma too)."""
    delimiter = ";" if ";" in line else "\t" if "\t" in line else ","
    cells = [c.strip().replace(",", ".") for c in next(csv.reader([line], delimiter=delimiter, skipinitialspace=True))]
    while len(cells) > 2 and cells[-1] == "":
        cells.pop()  # trailing delimiter
    return cells


def _wpd_number(cell: str) -> float | None:
    try:
        return float(cell)
    except ValueError:
        return None


def import_wpd(export: str | Path, card: Card, *, fluence_unit: str | None = None,
               depth_unit: str | None = None, note: str | None = None, replace: bool = False,
               fluence_tolerance: float = 0.15, write: bool = True) -> pd.DataFrame:
    """Turn a WebPlotDigitizer export into a dataset's points file.

    Each row is converted from the figure's units (the card's ``figure_units``
    unless given) to J/cm2 and um and checked: fluence > 0 and within the card's
    ``fluence_range_J_cm2`` widened by ``fluence_tolerance`` of its span on each
    side; depth within ``accept_depth_um``. Any failing row is refused with its
    line number and nothing is written. On success the points file is replaced
    and the card's ``points:`` line is set to ``digitised``.

    Parameters
    ----------
    export : path
        The WebPlotDigitizer CSV (x = fluence, y = depth).
    card : Card
        The dataset.
    fluence_unit, depth_unit : str, optional
        Axis units of the export (keys of :data:`FLUENCE_UNITS` / :data:`DEPTH_UNITS`).
    note : str, optional
        Text for each row's ``note`` (default names the export file and the source figure).
    replace : bool
        Allow replacing a points file that already holds rows.
    fluence_tolerance : float
        Allowed overshoot of the fluence range, as a fraction of its span.
    write : bool
        False: check and return the table without writing anything.

    Returns
    -------
    pandas.DataFrame
        The new points, sorted by fluence.

    Raises
    ------
    DatasetError
        Malformed or out-of-range rows (with line numbers), unknown units,
        existing points without ``replace``.
    """
    units = card.figure_units
    f_unit, d_unit = fluence_unit or units["fluence"], depth_unit or units["depth"]
    if f_unit not in FLUENCE_UNITS:
        raise DatasetError(f"fluence unit {f_unit!r}: one of {', '.join(FLUENCE_UNITS)}")
    if d_unit not in DEPTH_UNITS:
        raise DatasetError(f"depth unit {d_unit!r}: one of {', '.join(DEPTH_UNITS)}")
    rows = read_wpd(export)
    lo, hi = card.fluence_range
    slack = fluence_tolerance * max(hi - lo, 0.1 * hi)
    f_lo, f_hi = max(lo - slack, 0.0), hi + slack
    d_lo, d_hi = card.accept_depth_um
    problems, table = [], []
    label = note or f"WebPlotDigitizer export {Path(export).name} of {card.data['source_figure']}"
    for number, x, y in rows:
        where = f"{export}:{number}"
        fluence, depth = x * FLUENCE_UNITS[f_unit], y * DEPTH_UNITS[d_unit]
        if not fluence > 0:
            problems.append(f"{where}: fluence {x:g} {f_unit} must be > 0")
        elif not f_lo <= fluence <= f_hi:
            problems.append(f"{where}: fluence {fluence:g} J/cm2 (from {x:g} {f_unit}) is outside the "
                            f"dataset's range {lo:g}-{hi:g} J/cm2 (+/- {fluence_tolerance:.0%} of the span); "
                            "check the x axis calibration and --fluence-unit")
        if not d_lo <= depth <= d_hi:
            problems.append(f"{where}: depth {depth:g} um (from {y:g} {d_unit}) is outside the accepted "
                            f"{d_lo:g}-{d_hi:g} um; check the y axis calibration and --depth-unit"
                            + (" (a slightly negative value is digitising noise: fix the export by hand)"
                               if depth < 0 else ""))
        table.append((fluence, depth, math.nan, label))
    repeated = repeated_fluences(f for f, *_ in table)
    if repeated:
        lines = [str(number) for (number, *_), (f, *_) in zip(rows, table) if run_fluence(f) in repeated]
        problems.append(_repeated_message(f"{export} (lines {', '.join(lines)})", repeated))
    if problems:
        raise DatasetError(problems)
    import pandas as pd

    frame = pd.DataFrame(table, columns=list(POINTS_COLUMNS)).sort_values("fluence_J_cm2",
                                                                          kind="stable")
    frame = frame.reset_index(drop=True)
    if not write:
        return frame
    existing = load_points(card.points_path) if card.points_path.exists() and not replace else None
    if existing is not None and len(existing):
        raise DatasetError(f"{card.points_path} already holds {len(existing)} points: "
                           "pass --replace to overwrite them")
    write_points(frame, card.points_path)
    _set_points_status(card, DIGITISED if card.points_status != SYNTHETIC else SYNTHETIC)
    return frame


def _set_points_status(card: Card, status: str) -> None:
    """Rewrite the card's ``points:`` line in place (keeps comments and layout)."""
    text = card.path.read_text(encoding="utf-8")
    new, count = re.subn(r"^points:[^\n#]*", f"points: {status}", text, count=1, flags=re.M)
    if count != 1:
        raise DatasetError(f"{card.path}: no top-level 'points:' line to update")
    if new != text:
        write_text_atomic(new, card.path)


def summary_lines(summaries: list[dict]) -> list[str]:
    """Human-readable lines for ``sphablate data check``."""
    width = max((len(s["id"]) for s in summaries), default=2)
    lines = [f"{'id':<{width}}  {'kind':<9}  {'points':<22}  n  fluence range (J/cm2)"]
    for s in summaries:
        lo, hi = s["fluence_range"]
        lines.append(f"{s['id']:<{width}}  {s['kind']:<9}  {s['points']:<22}  {s['n_points']:<2} {lo:g}-{hi:g}")
    return lines

