"""The walking protocol: walk for a while at a commanded speed (optionally pushed) and measure the gait.

One walk: ``HumanoidPush/Walk-v0`` reset with a seed and the commanded forward speed fixed
(``reset(options={"command_speed": v})``), the policy run for ``duration`` seconds (or until a fall). Measured,
policy-agnostic (from the env's ``info``, so an RL walker is measured the same way):

* ``fell`` and ``reason`` (the env's termination, or ``"diverged"`` / ``"policy_error"``);
* ``mean_speed``: the COM's mean velocity along the initial heading over the last ``window`` seconds (m/s),
  displacement / time; ``lateral_speed`` across it;
* footholds: each touchdown from the env's F/T gait clock (``info["gait"]``: a single support ending in double
  support) with the landed sole's position (bounces and scuffs are no steps, see :class:`FootholdLog`);
  ``step_length`` (along the heading, between consecutive footholds) and ``step_width`` (across it), mean and
  standard deviation over the footholds of the last ``window``; ``alternating``: every foothold is the other
  foot's than the one before; ``crossed``: a left foothold ever landed right of the right foot's last one (or
  vice versa), in the heading frame;
* ``ret``: the episode return on the env's reward (Walk-v0's terms), to put RL walkers next to the reference.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import numpy as np

import humanoid_push_envs  # noqa: F401  (registers the ids)
from humanoid_push_envs.core.errors import ConfigError, PolicyError, check_range
from humanoid_push_envs.core.policy import as_policy, reset_policy
from humanoid_push_envs.evaluation.policies import policy_factory
from humanoid_push_envs.evaluation.protocol import _act
from humanoid_push_envs.evaluation.steps import STEP_MIN_DISTANCE
from humanoid_push_envs.gait import MIN_PHASE_DURATION

SIDES = ("left", "right")


@dataclass
class WalkRecord:
    """One walk's outcome (SI units; see the module docstring)."""

    model: str
    command: float
    seed: int
    duration: float
    fell: bool
    reason: str | None
    end_time: float
    mean_speed: float | None
    lateral_speed: float | None
    footholds: int
    step_length: float | None
    step_length_std: float | None
    step_width: float | None
    step_width_std: float | None
    alternating: bool
    crossed: bool
    ret: float
    pushes: list = field(default_factory=list)

    def as_dict(self) -> dict:
        return dataclasses.asdict(self)


class FootholdLog:
    """Touchdowns from the env's gait clock: feed every step's ``info``; ``footholds`` lists (t, side, x, y).

    A landing that ends a single support shorter than the gait clock's ``MIN_PHASE_DURATION`` is no step (the
    foot was barely off the ground: a bounce at landing, or a scuff just after lift-off while the other foot
    carried the weight); it moves the foot's last foothold when that is the latest one. A foot that lands again
    within ``STEP_MIN_DISTANCE`` of its own foothold just before (no other foot landed between) bounced: one
    foothold. Stepping in place (each foot back where it stood, the feet alternating) counts every step."""

    def __init__(self) -> None:
        self.footholds: list[tuple[float, str, float, float]] = []
        self._support: str | None = None
        self._since = 0.0  # s, start of the current support phase

    def update(self, info: dict[str, Any]) -> None:
        support, t = info["gait"]["support"], float(info["time"])
        if self._support in SIDES and support == "double":
            side = SIDES[1 - SIDES.index(self._support)]  # the stance foot stayed; the other one landed
            p = info["foot_pos"][SIDES.index(side)]
            new = (t, side, float(p[0]), float(p[1]))
            last = self.footholds[-1] if self.footholds else None
            if t - self._since < MIN_PHASE_DURATION:
                if last is not None and last[1] == side:
                    self.footholds[-1] = new
            elif last is not None and last[1] == side and math.hypot(new[2] - last[2], new[3] - last[3]) < \
                    STEP_MIN_DISTANCE:
                self.footholds[-1] = new
            else:
                self.footholds.append(new)
        if support != self._support:
            self._since = t
        self._support = support


def gait_statistics(footholds, heading: float, since: float) -> dict[str, Any]:
    """Step length/width (mean, std) of the footholds after ``since`` (s), alternation and crossing over all."""
    c, s = math.cos(heading), math.sin(heading)
    local = [(t, side, c * x + s * y, -s * x + c * y) for t, side, x, y in footholds]
    alternating = all(a[1] != b[1] for a, b in itertools.pairwise(local))
    crossed, last = False, {}  # type: bool, dict[str, float]
    for _, side, _, y in local:
        other = last.get(SIDES[1 - SIDES.index(side)])
        if other is not None and (y < other if side == "left" else y > other):
            crossed = True
        last[side] = y
    pairs = [(a, b) for a, b in itertools.pairwise(local) if b[0] >= since and a[1] != b[1]]
    lengths = np.array([b[2] - a[2] for a, b in pairs])
    widths = np.array([abs(b[3] - a[3]) for a, b in pairs])
    stat = (lambda v: (float(v.mean()), float(v.std()))) if len(pairs) else (lambda v: (None, None))
    (lm, ls), (wm, ws) = stat(lengths), stat(widths)
    return {"step_length": lm, "step_length_std": ls, "step_width": wm, "step_width_std": ws,
            "alternating": alternating, "crossed": crossed}


def run_walk(policy, model: str = "thesis72", command: float = 0.4, seed: int = 0, duration: float = 20.0,
             window: float = 10.0, env_kwargs: dict | None = None, push: dict | None = None,
             observer=None) -> WalkRecord:
    """Walk once (see the module docstring). ``policy``: a reference string or ``factory(env)``; ``push``: the
    env's push configuration (default: none); ``observer(env, info, policy)`` sees every step."""
    check_range("duration", duration, 0.0, 1e4, lo_open=True)
    check_range("window", window, 0.0, duration, lo_open=True)
    kwargs = dict(env_kwargs or {})
    for key in ("push", "episode_length_s", "model"):
        if key in kwargs:
            raise ConfigError(f"env_kwargs must not set {key!r}: run_walk sets it")
    env = gym.make("HumanoidPush/Walk-v0", model=model, push=push or {"enabled": False},
                   episode_length_s=duration + 1.0, **kwargs)
    u: Any = env.unwrapped
    pol = as_policy(policy_factory(policy)(env))
    reset_policy(pol)
    obs, info = env.reset(seed=seed, options={"command_speed": command})
    heading = u.physics.heading()
    log = FootholdLog()
    com = [(0.0, info["com_pos"][:2].copy())]
    state, first, reason, ret, t = None, True, None, 0.0, 0.0
    while t < duration - 1e-9:
        try:
            action, state = _act(pol, obs, state, first, u.action_space)
        except PolicyError as e:
            reason = f"policy_error: {e}"
            break
        first = False
        obs, r, terminated, truncated, info = env.step(action)
        ret += float(r)
        t = float(info["time"])
        if observer is not None:
            observer(env, info, pol)
        if info.get("physics_diverged"):
            reason = "diverged"
            break
        log.update(info)
        com.append((t, info["com_pos"][:2].copy()))
        if terminated:
            reason = info.get("termination", "fall")
            break
    env.close()
    fell = reason is not None
    speed = lateral = None
    start = duration - window
    if not fell:
        t0, p0 = next((tc, p) for tc, p in com if tc >= start - 1e-9)
        t1, p1 = com[-1]
        d = (p1 - p0) / max(t1 - t0, 1e-9)
        speed = float(math.cos(heading) * d[0] + math.sin(heading) * d[1])
        lateral = float(-math.sin(heading) * d[0] + math.cos(heading) * d[1])
    stats = gait_statistics(log.footholds, heading, start)
    return WalkRecord(model=model, command=command, seed=seed, duration=duration, fell=fell, reason=reason,
                      end_time=t, mean_speed=speed, lateral_speed=lateral, footholds=len(log.footholds), ret=ret,
                      pushes=[p.as_dict() for p in u.push_history], **stats)
