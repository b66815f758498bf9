"""Writing results atomically: NetCDF datasets and text files."""

from __future__ import annotations

import contextlib
import errno
import glob
import os
import secrets
import signal
import tempfile
import threading
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # numpy and xarray load on first use: the command line starts without them
    import xarray as xr

__all__ = ["LABEL_OF", "check_writable", "load_dataset", "provenance_attrs", "write_netcdf_atomic", "write_text_atomic"]


#: attribute of a string label variable written for a dimension whose index is text
#: (CF coordinate variables are numeric): its value names the dimension
LABEL_OF = "label_of_dimension"
#: what every file cites (global attribute ``references``)
REFERENCES = ("Zhong Z, Kulasegaram S, Brousseau E. An enhanced meshless numerical methodology for modelling "
              "pulsed laser ablation of aluminium. J. Manuf. Processes 131 (2024) 1959-1969, "
              "doi:10.1016/j.jmapro.2024.10.011")


def provenance_attrs(created_by: str) -> dict:
    """Global attributes of a file sphablate writes: ``Conventions``, ``source`` (package and version),
    ``history`` (UTC time and ``created_by``) and ``references``."""
    from datetime import datetime, timezone

    from sphablate._version import __version__

    stamp = datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    return {"Conventions": "CF-1.8", "source": f"sphablate {__version__}", "history": f"{stamp} {created_by}",
            "references": REFERENCES}


def _cf_ready(ds: xr.Dataset) -> xr.Dataset:
    """A copy of ``ds`` as CF-1.8 wants it on disk.

    A text index (``dataset``, ``variant``, ...) becomes a string label variable ``<dim>_label``
    marked with :data:`LABEL_OF` (:func:`load_dataset` restores the index); text is stored as
    fixed-width char arrays (netCDF-4 variable-length strings are outside CF-1.8); 64-bit
    integers become 32-bit where they fit; coordinates get no ``_FillValue``; a file without
    ``Conventions``/``source``/``history`` gets the package's.
    """
    import numpy as np

    out = ds.copy(deep=False)
    for dim in list(out.indexes):
        if out[dim].dtype.kind in "UOS":
            label = out[dim].copy()
            label.attrs = {**label.attrs, "long_name": label.attrs.get("long_name", f"name of each {dim}"),
                           LABEL_OF: dim}
            out = out.drop_vars(dim).assign_coords({f"{dim}_label": (dim, label.values.astype(str), label.attrs)})
    for name, variable in out.variables.items():
        if variable.dtype == np.int64:
            values = variable.values
            if values.size == 0 or (values.min() >= np.iinfo(np.int32).min and values.max() <= np.iinfo(np.int32).max):
                out[name] = variable.astype(np.int32)
    for name, variable in out.variables.items():
        if variable.dtype.kind in "UO":  # fixed-width char arrays: CF-1.8 checkers refuse netCDF-4 vlen strings
            variable.encoding.update(dtype="S1", char_dim_name=f"{name}_nchar")
    for name in out.coords:
        out[name].encoding["_FillValue"] = None
    for key, value in provenance_attrs("written by sphablate").items():
        out.attrs.setdefault(key, value)
    return out


def load_dataset(path: str | os.PathLike) -> xr.Dataset:
    """Load a netCDF file that sphablate wrote, with its text indexes restored (``.sel(dataset=...)`` works).

    Equivalent by hand: ``xr.load_dataset(path).set_xindex("dataset_label")`` and ``.sel(dataset_label=...)``.
    """
    import xarray as xr

    ds = xr.load_dataset(path)
    for name in [n for n, v in ds.variables.items() if LABEL_OF in v.attrs]:
        dim = ds[name].attrs[LABEL_OF]
        attrs = {k: v for k, v in ds[name].attrs.items() if k != LABEL_OF}
        ds = ds.drop_vars(name).assign_coords({dim: (dim, ds[name].values.astype(str), attrs)})
    return ds


def _netcdf_attr(value):
    """An attribute value netCDF can store: bools become 0/1, None becomes ``"null"``."""
    import numpy as np

    if isinstance(value, (bool, np.bool_)):
        return int(value)
    return "null" if value is None else value


def _netcdf_safe(ds: xr.Dataset) -> xr.Dataset:
    """Shallow copy of ``ds`` with every attribute made storable; ``ds`` is untouched."""
    out = ds.copy(deep=False)
    out.attrs = {key: _netcdf_attr(v) for key, v in ds.attrs.items()}
    for name, variable in out.variables.items():
        variable.attrs = {key: _netcdf_attr(v) for key, v in ds.variables[name].attrs.items()}
    return out


#: signals held back while a file is written (delivered once the temporary file is removed)
_DEFERRED_SIGNALS = (signal.SIGINT, signal.SIGTERM)


@contextlib.contextmanager
def _signals_deferred(part: Path):
    """Hold SIGINT and SIGTERM back while the body runs; if one came, remove ``part`` and deliver it.

    An interrupt inside the netCDF/HDF5 library can leave the temporary file behind or block in
    the file lock; deferring it to the end of the write avoids both. Only the main thread can
    handle signals: elsewhere the body runs as is.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    caught = []
    previous = {signum: signal.signal(signum, lambda signum, frame: caught.append(signum))
                for signum in _DEFERRED_SIGNALS}
    try:
        yield
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)
        if caught:
            part.unlink(missing_ok=True)
            signal.raise_signal(caught[0])


def _replace_atomically(path: str | os.PathLike, write) -> None:
    """Call ``write(part)`` on a temporary sibling of ``path``, then rename it onto ``path``.

    ``path`` is either complete or untouched: on any exception, KeyboardInterrupt
    included, the temporary file is removed and the exception re-raised; SIGINT and
    SIGTERM arriving during the write are delivered after the temporary file is
    removed, before the rename. Missing parent directories are created. A process killed
    outright (SIGKILL) cannot remove its temporary file: the next complete write of the same
    ``path`` removes such leftovers (``<name>.<8 hex>.part``; one writer per path is assumed,
    as the workflow guarantees).
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    part = path.with_name(f"{path.name}.{secrets.token_hex(4)}.part")
    try:
        with _signals_deferred(part):
            write(part)
        os.replace(part, path)
    except BaseException:
        part.unlink(missing_ok=True)
        raise
    for stale in path.parent.glob(f"{glob.escape(path.name)}.????????.part"):
        stale.unlink(missing_ok=True)


def check_writable(path: str | os.PathLike) -> None:
    """Raise OSError (with a message naming ``path``) unless a file can be written at ``path``.

    ``path`` must not be a directory; its nearest existing ancestor must be a directory the
    user may write in (missing parents are created at write time). Run it before long work,
    so a run does not fail after the simulation.
    """
    path = Path(path)
    if path.is_dir():
        raise IsADirectoryError(errno.EISDIR, "is a directory, not a file name", str(path))
    parent = path.parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise NotADirectoryError(errno.ENOTDIR, "a parent of the output is a file, not a directory", str(parent))
    if not os.access(parent, os.W_OK | os.X_OK):
        raise PermissionError(errno.EACCES, "no permission to write in this directory", str(parent))
    # os.access says yes to root everywhere (/proc, a read-only mount): create and remove a file to be sure
    try:
        with tempfile.NamedTemporaryFile(dir=parent, prefix=".sphablate-probe-", suffix=".part"):
            pass
    except OSError as exc:
        raise PermissionError(exc.errno or errno.EACCES, f"cannot create a file in this directory "
                              f"({exc.strerror or exc})", str(parent)) from None


def write_text_atomic(text: str, path: str | os.PathLike) -> None:
    """Write ``text`` (UTF-8) to ``path`` so that ``path`` is either complete or as it was."""
    _replace_atomically(path, lambda part: part.write_text(text, encoding="utf-8"))


def write_netcdf_atomic(ds: xr.Dataset, path: str | os.PathLike) -> None:
    """Write ``ds`` to ``path`` as NetCDF-4 so that ``path`` is either complete or absent.

    The data go to ``<path>.<random>.part`` in the same directory, which is then
    renamed onto ``path`` (``os.replace``; an existing file is replaced only on
    success). On any exception, KeyboardInterrupt included, the temporary file
    is removed and the exception re-raised. Missing parent directories are created.

    Parameters
    ----------
    ds : xarray.Dataset
        Data to write; bool attributes are stored as 0/1 and None as ``"null"``, and the
        file is made CF-1.8 compliant (:func:`_cf_ready`: text indexes as label variables,
        read back with :func:`load_dataset`), all on a copy: ``ds`` itself is not changed.
    path : str or os.PathLike
        Destination file.
    """
    _replace_atomically(path, lambda part: _cf_ready(_netcdf_safe(ds)).to_netcdf(part, engine="netcdf4"))


def write_tables(tables: dict, directory: str | os.PathLike) -> list[Path]:
    """Write a report's tables, each atomically, into ``directory``: a DataFrame as CSV (its index too when it is
    not a plain row number), anything else as JSON (numbers as floats). Returns the paths written.

    ``tables`` maps a file name (``*.csv`` or ``*.json``) to its table."""
    import json

    import pandas as pd

    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    written = []
    for name, table in tables.items():
        path = directory / name
        if isinstance(table, pd.DataFrame):
            text = table.to_csv(index=not isinstance(table.index, pd.RangeIndex))
        else:
            text = json.dumps(table, indent=1, default=float)
        write_text_atomic(text, path)
        written.append(path)
    return written
