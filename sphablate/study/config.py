"""The study config: read, merged and completed by one function, for the Snakefile, the scripts and the tests.

A study config is ``config/config.yaml`` (the paper study) with any overlay files merged over it as Snakemake merges
``--configfile`` (mappings merge key by key, every other value replaces), checked against
``workflow/schemas/config.schema.yaml`` with every bad key named by its path, and completed with the schema's
defaults. The schema is the one owner of the config's defaults: code reads ``config["key"]``, never
``config.get("key", default)``.

>>> config = load_config("config/quick.yaml")
>>> config["study"], config["particles_per_thread"]
('quick', 12000)
"""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema

from sphablate.schema import load_yaml

#: the paper study's config, which every overlay is merged over (the Snakefile's ``configfile:``)
DEFAULT_CONFIG = Path("config") / "config.yaml"
#: the config's JSON Schema, relative to the repository
SCHEMA = Path("workflow") / "schemas" / "config.schema.yaml"

__all__ = ["DEFAULT_CONFIG", "SCHEMA", "check_config", "complete_config", "load_config", "merge_config"]


def merge_config(base: dict, overlay: dict) -> dict:
    """``overlay`` merged into ``base`` in place as Snakemake merges a ``--configfile``: mappings key by key (a
    mapping over a mapping merges), anything else replaces (lists too). Returns ``base``."""
    for key, value in overlay.items():
        if isinstance(value, dict) and isinstance(base.get(key), dict):
            merge_config(base[key], value)
        else:
            base[key] = value
    return base


def _read(path: Path) -> dict:
    from sphablate.study.plan import StudyError

    try:
        data = load_yaml(path.read_text(encoding="utf-8"))
    except Exception as exc:  # yaml.YAMLError, UnicodeDecodeError
        raise StudyError(f"{path}: not a readable YAML config: " + " ".join(str(exc).split())) from None
    if not isinstance(data, dict):
        raise StudyError(f"{path}: a config must be a mapping of keys to values, not {json.dumps(data, default=str)}")
    return data


def _schema(root: Path) -> dict:
    return load_yaml((root / SCHEMA).read_text(encoding="utf-8"))


def check_config(config: dict, schema: dict) -> None:
    """Check a study config against its JSON Schema, naming each bad key by its dotted path.

    Raises
    ------
    StudyError
        One line per schema violation: ``config <key path> = <value>: <what is wrong>``.
    """
    from sphablate.study.plan import StudyError

    validator = jsonschema.validators.validator_for(schema)(schema)
    problems = []
    for error in sorted(validator.iter_errors(config), key=lambda e: [str(p) for p in e.absolute_path]):
        path = "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in error.absolute_path).lstrip(".")
        where = f"config {path} = {json.dumps(error.instance, default=str)}" if path else "config"
        problems.append(f"{where}: {error.message}")
    if problems:
        raise StudyError("\n".join(problems))


def _fill_defaults(instance, schema: dict) -> None:
    """Set every absent key that the schema gives a ``default`` (recursively, in mappings present or defaulted)."""
    if not isinstance(instance, dict):
        return
    for key, sub in (schema.get("properties") or {}).items():
        if key not in instance and "default" in sub:
            instance[key] = json.loads(json.dumps(sub["default"]))
        if key in instance:
            _fill_defaults(instance[key], sub)
    extra = schema.get("additionalProperties")
    if isinstance(extra, dict):
        for key, value in instance.items():
            if key not in (schema.get("properties") or {}):
                _fill_defaults(value, extra)


def complete_config(config: dict, root: str | Path = ".") -> dict:
    """Check ``config`` (in place) against the schema of the repository at ``root`` and fill the schema's
    defaults; returns it. Raises StudyError naming every bad key."""
    schema = _schema(Path(root))
    check_config(config, schema)
    _fill_defaults(config, schema)
    return config


def load_config(*overlays: str | Path, root: str | Path = ".", updates: dict | None = None) -> dict:
    """The complete study config: ``config/config.yaml`` of ``root`` (the repository; default the working
    directory), each overlay file merged over it in order (paths relative to ``root`` unless absolute), then
    ``updates``; checked and completed (:func:`complete_config`).

    Raises
    ------
    StudyError
        A file that is not a YAML mapping, or a key the schema refuses (each named by its path).
    """
    root = Path(root)
    config = _read(root / DEFAULT_CONFIG)
    for overlay in overlays:
        path = Path(overlay)
        merge_config(config, _read(path if path.is_absolute() else root / path))
    merge_config(config, updates or {})
    return complete_config(config, root)
