"""YAML configuration files (the ``configs/`` folder): one loader, one rule for unknown keys.

Every command that takes ``--config FILE`` reads it with :func:`load_yaml_mapping`; a file's keys are the
command's option names (``env_kwargs`` for ``--env-kwargs``) and become its defaults, so flags given on the
command line still win (:func:`apply_config_defaults`).
"""

from __future__ import annotations

import argparse
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml

from humanoid_push_envs.core.errors import ConfigError

#: The folders of the shipped configs (package ``humanoid_push_envs.configs``, the repo's ``configs/``).
CONFIG_KINDS = ("agents", "controllers", "envs", "eval", "zoo")


def shipped_configs(kind: str) -> dict[str, Path]:
    """The shipped YAML files of one kind, by stem (``{"ppo_lipm": .../agents/ppo_lipm.yaml, ...}``)."""
    from importlib.resources import files

    if kind not in CONFIG_KINDS:
        raise ConfigError(f"config kind {kind!r} is unknown; choose one of {CONFIG_KINDS}")
    folder = files("humanoid_push_envs.configs").joinpath(kind)
    return {p.name[:-5]: Path(str(p)) for p in folder.iterdir() if p.name.endswith(".yaml")}


def find_config(name_or_path: str | Path, kind: str) -> Path:
    """A config file: an existing path as it is, else the shipped config of that stem (``ppo_lipm``)."""
    path = Path(name_or_path)
    if path.exists() or path.suffix in (".yaml", ".yml") or len(path.parts) > 1:
        return path  # a path: load_yaml_mapping says what is wrong with it
    shipped = shipped_configs(kind)
    if str(name_or_path) not in shipped:
        raise ConfigError(f"config {str(name_or_path)!r} is neither a file nor a shipped {kind} config; shipped: "
                          f"{sorted(shipped)}")
    return shipped[str(name_or_path)]


def load_yaml_mapping(path: str | Path) -> dict[str, Any]:
    """The top-level mapping of a YAML file; :class:`ConfigError` for a missing file, a folder, invalid YAML or
    a document that is not a mapping (a list, a scalar)."""
    path = Path(path)
    if not path.exists():
        raise ConfigError(f"config file {path} does not exist")
    if not path.is_file():
        raise ConfigError(f"config path {path} is a {'folder' if path.is_dir() else 'special file'}, not a file")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as e:
        raise ConfigError(f"{path} is not valid YAML: {e}") from None
    if data is None:
        return {}
    if not isinstance(data, Mapping):
        raise ConfigError(f"{path} must hold a mapping of option names to values, got a {type(data).__name__}")
    return {str(k): v for k, v in data.items()}


def apply_config_defaults(parser: argparse.ArgumentParser, config: Mapping[str, Any], source: str) -> None:
    """Make ``config``'s entries the defaults of ``parser``'s options; an unknown key raises
    :class:`ConfigError` naming it and the allowed keys."""
    allowed = sorted(a.dest for a in parser._actions if a.dest not in ("help", "config"))
    unknown = sorted(set(config) - set(allowed))
    if unknown:
        raise ConfigError(f"{source} has unknown keys {unknown}; allowed {allowed}")
    parser.set_defaults(**dict(config))
