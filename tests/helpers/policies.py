"""Test-only policies, importable by spawned evaluation workers as ``tests.helpers.policies:NAME``."""

from __future__ import annotations

import os
import time
from pathlib import Path

import numpy as np


class _Const:
    def __init__(self, n: int, delay: float = 0.0, fail: bool = False):
        self.n, self.delay, self.fail = n, delay, fail

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        if self.fail:
            raise RuntimeError("this policy always fails")
        if self.delay:
            time.sleep(self.delay)
        return np.zeros(self.n, np.float32), state


def sleepy(env):
    """Sleeps 0.2 s per action: a trial takes minutes."""
    return _Const(env.action_space.shape[0], delay=0.2)


def broken(env):
    return _Const(env.action_space.shape[0], fail=True)


def counted(env):
    """Zero action; appends one line per trial to $HPE_TEST_COUNTER (how many trials really ran)."""
    with Path(os.environ["HPE_TEST_COUNTER"]).open("a") as f:
        f.write("trial\n")
    return _Const(env.action_space.shape[0])


def interrupting(env):
    """Like :func:`counted`, but raises KeyboardInterrupt (as Ctrl-C would) once $HPE_TEST_LIMIT trials ran
    (when that variable is set)."""
    path = Path(os.environ["HPE_TEST_COUNTER"])
    done = len(path.read_text().splitlines()) if path.exists() else 0
    if "HPE_TEST_LIMIT" in os.environ and done >= int(os.environ["HPE_TEST_LIMIT"]):
        raise KeyboardInterrupt
    with path.open("a") as f:
        f.write("trial\n")
    return _Const(env.action_space.shape[0])


def dies_once(env):
    """Zero action; the first trial to run (no $HPE_TEST_MARKER yet) creates the marker and kills its worker
    process, as an out-of-memory kill would: the backend must retry it and count it once."""
    marker = Path(os.environ["HPE_TEST_MARKER"])
    if not marker.exists():
        marker.write_text("died\n")
        os._exit(1)
    return counted(env)


def slow(env):
    """Zero action, 5 ms per action: a LIPM trial takes about a second."""
    return _Const(env.action_space.shape[0], delay=0.005)
