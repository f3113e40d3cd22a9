"""Exception hierarchy of the project, rooted at :class:`HumanoidPushError`, and the field-naming validators.

Three families, so that a caller can tell bad input from a failure at run time::

    HumanoidPushError
    ├── ConfigError (ValueError)        an invalid keyword, parameter or file: names the field and the allowed range
    ├── ActionError (ValueError)        an action of the wrong shape, or containing NaN or inf
    ├── ResetNeededError (RuntimeError) stepping an env that has no episode (never reset, or ended by divergence)
    │   └── PhysicsDivergedError        the episode ended because the simulation diverged
    ├── NumericalError (RuntimeError)   a computation met NaN/inf or an unsolvable problem at run time
    │   └── (hpe_baselines.qp) QPSolveError
    └── PolicyError (RuntimeError)      a policy raised or returned an invalid action during an evaluation

This module is the neutral core: it imports nothing of the project.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any, TypeVar

T = TypeVar("T")


class HumanoidPushError(Exception):
    """Root of every error raised on purpose by humanoid-push-envs, baselines and agents."""


class ConfigError(HumanoidPushError, ValueError):
    """An invalid keyword argument, parameter value or configuration file.

    The message always names the field and the allowed range or choices.
    """


class ActionError(HumanoidPushError, ValueError):
    """An action of the wrong shape, or containing NaN or inf."""


class ResetNeededError(HumanoidPushError, RuntimeError):
    """``step()`` on an env without a running episode: call ``reset()`` first (Gymnasium's ResetNeeded rule)."""


class PhysicsDivergedError(ResetNeededError):
    """Raised when stepping an episode that already ended because the physics diverged."""


class NumericalError(HumanoidPushError, RuntimeError):
    """A run-time numerical failure: a non-finite value where a finite one is required, an unsolvable problem."""


class PolicyError(HumanoidPushError, RuntimeError):
    """A policy raised, or returned an action of the wrong shape or with NaN/inf, during an evaluation."""


def check_range(name: str, value: float, lo: float | None = None, hi: float | None = None,
                *, lo_open: bool = False, hi_open: bool = False) -> float:
    """Return ``float(value)`` if it is finite and inside the interval, else raise :class:`ConfigError`.

    ``lo_open``/``hi_open`` make the corresponding bound strict.
    """
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ConfigError(f"{name} must be a number, got {value!r}") from None
    lo_s = "-inf" if lo is None else f"{lo:g}"
    hi_s = "inf" if hi is None else f"{hi:g}"
    interval = f"{'(' if lo_open or lo is None else '['}{lo_s}, {hi_s}{')' if hi_open or hi is None else ']'}"
    bad = v != v or v in (float("inf"), float("-inf"))
    if lo is not None:
        bad |= v < lo or (lo_open and v == lo)
    if hi is not None:
        bad |= v > hi or (hi_open and v == hi)
    if bad:
        raise ConfigError(f"{name}={value!r} is out of range; allowed {interval}")
    return v


def check_bool(name: str, value: object) -> bool:
    """Return ``value`` if it is ``True`` or ``False`` (not a truthy string such as ``"no"``), else raise."""
    if isinstance(value, bool):
        return value
    if type(value).__name__ == "bool_":  # numpy.bool_
        return bool(value)
    raise ConfigError(f"{name}={value!r} must be true or false")


def check_vector(name: str, value: object, n: int, unit: str = "") -> tuple[float, ...]:
    """Return ``value`` as ``n`` finite floats (a list, tuple or array of length n), else raise naming the field."""
    try:
        v = tuple(float(x) for x in value)  # type: ignore[attr-defined]
    except (TypeError, ValueError):
        v = ()
    if len(v) != n or not all(x == x and abs(x) != float("inf") for x in v):
        raise ConfigError(f"{name}={value!r} must be {n} finite numbers{f' ({unit})' if unit else ''}")
    return v


def check_keys(name: str, given: Mapping[str, Any], allowed: Any) -> None:
    """Raise :class:`ConfigError` when ``given`` has keys outside ``allowed``, naming both."""
    unknown = set(given) - set(allowed)
    if unknown:
        raise ConfigError(f"{name} has unknown keys {sorted(unknown)}; allowed {sorted(allowed)}")


def check_choice(name: str, value: object, choices: tuple[str, ...]) -> str:
    """Return ``value`` if it is one of ``choices``, else raise :class:`ConfigError` listing them."""
    if value not in choices:
        raise ConfigError(f"{name}={value!r} is not allowed; choose one of {', '.join(map(repr, choices))}")
    return value


def config_from_value(cls: type[T], value: Any, name: str) -> T:
    """Accept an instance of the dataclass ``cls``, a dict of its fields (unknown keys rejected) or ``None``.

    ``name`` is the keyword the value came from, used in error messages.
    """
    if value is None:
        return cls()
    if isinstance(value, cls):
        return value
    if isinstance(value, Mapping):
        fields = dataclasses.fields(cls)  # type: ignore[arg-type]
        names = {f.name for f in fields}
        unknown = set(value) - names
        if unknown:
            raise ConfigError(f"{name} has unknown fields {sorted(unknown)}; allowed {sorted(names)}")
        missing = [f.name for f in fields if f.name not in value and f.init and f.default is dataclasses.MISSING
                   and f.default_factory is dataclasses.MISSING]
        if missing:
            raise ConfigError(f"{name} is missing the required fields {missing}")
        return cls(**value)
    raise ConfigError(f"{name} must be a {cls.__name__} or dict, got {type(value).__name__}")


def merge_weights(defaults: Mapping[str, float], overrides: Mapping[str, float] | None,
                  name: str = "reward_weights") -> dict[str, float]:
    """``defaults`` updated by ``overrides``; an unknown term or a non-finite weight raises :class:`ConfigError`."""
    weights = dict(defaults)
    for k, v in (overrides or {}).items():
        if k not in weights:
            raise ConfigError(f"{name} has unknown term {k!r}; terms are {sorted(weights)}")
        weights[k] = check_range(f"{name}[{k!r}]", v, -1e6, 1e6)
    return weights
