"""Connecting to Ray (the ``ray`` extra), for evaluation sweeps and multi-seed training sweeps.

``address=None`` starts a private local Ray instance with ``num_cpus`` CPUs (stopped again by
:meth:`RayConnection.close`); ``address="auto"`` or ``"ray://HOST:10001"`` / ``"HOST:6379"`` joins an existing
cluster (left running). The cluster's nodes must have this package installed in the same version (for
example from the same wheel or image): trials and runs are sent as Python function calls, not as code.
"""

from __future__ import annotations

import logging
import os
import signal
import sys
import threading
from typing import Any

from humanoid_push_envs.core.errors import ConfigError, check_range

#: The extra that installs Ray (``pip install "humanoid-push-envs[ray]"``).
RAY_EXTRA = "ray"


def import_ray() -> Any:
    """``ray``, or a :class:`ConfigError` saying how to install it."""
    try:
        import ray
    except ImportError:
        raise ConfigError(f"backend='ray' needs Ray: pip install 'humanoid-push-envs[{RAY_EXTRA}]' "
                          "(or pip install ray)") from None
    return ray


def _user_paths() -> list[str]:
    """This process's import folders outside the Python installation (its sys.path minus the environment's)."""
    roots = {os.path.realpath(p) for p in (sys.prefix, sys.base_prefix, sys.exec_prefix)}
    out = []
    for p in sys.path:
        real = os.path.realpath(p or os.getcwd())
        if os.path.isdir(real) and not any(real == r or real.startswith(r + os.sep) for r in roots) \
                and real not in out:
            out.append(real)
    return out


class RayConnection:
    """A connection to Ray made for one sweep. ``close()`` disconnects what this object connected (stopping a
    local instance it started); a Ray the caller had initialized before is used as it is and left running."""

    def __init__(self, address: str | None = None, num_cpus: int | None = None):
        self.ray = import_ray()
        if address is not None and (not isinstance(address, str) or not address.strip()):
            raise ConfigError(f"address must be a Ray address ('auto', 'HOST:6379', 'ray://HOST:10001'), "
                              f"got {address!r}")
        if num_cpus is not None:
            num_cpus = int(check_range("num_cpus", num_cpus, 1, 4096))
        self.started = False
        self.local = False  # True when this object started a local Ray (it stops it, workers included, on close)
        if self.ray.is_initialized():  # the caller's own ray.init(): use it, leave it running
            return
        kwargs: dict[str, Any] = dict(include_dashboard=False, logging_level=logging.WARNING,
                                      log_to_driver=False, configure_logging=False)
        main = threading.current_thread() is threading.main_thread()
        previous = signal.getsignal(signal.SIGTERM) if main else None
        try:
            if address is None:  # a local Ray imports what this process imports (its sys.path, e.g. a test's)
                job = self.ray.job_config.JobConfig(code_search_path=_user_paths())
                self.ray.init(num_cpus=num_cpus, job_config=job, **kwargs)
            else:
                self.ray.init(address=address, **kwargs)
        except (ConnectionError, RuntimeError, ValueError) as e:
            raise ConfigError(f"cannot connect to Ray at address={address!r}: {e}") from None
        finally:  # ray.init replaces the SIGTERM handler with sys.exit: the caller's (e.g. a CLI's) stays in charge
            if main and previous is not None:
                signal.signal(signal.SIGTERM, previous)
        self.started = True
        self.local = address is None

    def close(self) -> None:
        if self.started and self.ray.is_initialized():
            self.ray.shutdown()
        self.started = False
