"""Writing results atomically: NetCDF datasets and text files."""

from __future__ import annotations

import os
import secrets
from pathlib import Path

import numpy as np
import xarray as xr

__all__ = ["write_netcdf_atomic", "write_text_atomic"]


def _netcdf_attr(value):
    """An attribute value netCDF can store: bools become 0/1, None becomes ``"null"``."""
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


def _replace_atomically(path: str | os.PathLike, write) -> None:
    """Call ``write(part)`` on a temporary sibling of ``path``, then rename it onto ``path``.

    ``path`` is either complete or untouched: on any exception, KeyboardInterrupt
    included, the temporary file is removed and the exception re-raised. Missing
    parent directories are created.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    part = path.with_name(f"{path.name}.{secrets.token_hex(4)}.part")
    try:
        write(part)
        os.replace(part, path)
    except BaseException:
        part.unlink(missing_ok=True)
        raise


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
        Data to write; bool attributes are stored as 0/1 and None as ``"null"``
        (on a copy: ``ds`` itself is not changed).
    path : str or os.PathLike
        Destination file.
    """
    _replace_atomically(path, lambda part: _netcdf_safe(ds).to_netcdf(part, engine="netcdf4"))
