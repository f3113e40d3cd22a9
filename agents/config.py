"""Training configuration: YAML files in ``configs/agents/``, validated field by field.

Unknown keys and wrong types raise :class:`ConfigError` naming the key's path (``eval.freq``) and the
expected type; algorithm hyperparameters are checked against the stable-baselines3 constructor.
"""

from __future__ import annotations

import dataclasses
import inspect
import numbers
import types
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from humanoid_push_envs.core.config_files import load_yaml_mapping
from humanoid_push_envs.core.errors import ConfigError, check_choice, check_range

ALGOS = ("PPO", "SAC")


def algorithm(name: str) -> Any:
    """The stable-baselines3 class of ``name`` (one of :data:`ALGOS`): the one place the names are mapped. SAC is
    :class:`hpe_agents.sac.ResidualSAC` (SB3's SAC with two more hyperparameters, ``warmup`` and
    ``critic_burn_in``, whose defaults leave it SB3's)."""
    if name not in ALGOS:
        raise ConfigError(f"algo={name!r}; choose one of {ALGOS}")
    if name == "SAC":
        from hpe_agents.sac import ResidualSAC

        return ResidualSAC
    import stable_baselines3

    return getattr(stable_baselines3, name)


def init_parameters(cls) -> set:
    """The named constructor parameters of ``cls``, through the bases an ``__init__(*args, **kwargs)`` forwards to."""
    names: set = set()
    for klass in cls.__mro__:
        if "__init__" not in vars(klass):
            continue
        params = inspect.signature(klass.__init__).parameters.values()
        names |= {p.name for p in params if p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)}
        if not any(p.kind == p.VAR_KEYWORD for p in params):
            break
    return names


VEC_ENVS = ("dummy", "subproc")
DEVICES = ("cpu", "cuda", "auto")


@dataclass
class EnvSpec:
    id: str
    kwargs: dict = field(default_factory=dict)


@dataclass
class NormalizeSpec:
    observations: bool = True
    rewards: bool = True
    clip_obs: float = 10.0


@dataclass
class EvalSpec:
    freq: int = 20_000  # env steps between evaluations (all envs together)
    n_episodes: int = 5
    seed: int = 10_000


def check_period(period) -> int:
    """``period`` (env steps per agent step) as an int in [1, 1000], or a ConfigError naming it."""
    if isinstance(period, bool) or not isinstance(period, numbers.Integral) or not 1 <= int(period) <= 1000:
        raise ConfigError(f"residual period must be an integer in [1, 1000] (env steps per agent step), "
                          f"got {period!r}")
    return int(period)


RESIDUAL_SPACES = ("torque", "task")


@dataclass
class ResidualSpec:
    base_policy: str  # "module:attribute"
    scale: float = 0.2
    clip: float = 1.0
    base_in_obs: bool = True
    period: int = 1  # env steps per agent step (hpe_agents.residual)
    space: str = "torque"  # or "task": an offset to the base's C̈_des, Ḣ_des (hpe_baselines.wbc.task_residual)
    task_scale: list | None = None  # space "task": SI units per unit residual (5,); None: the seam's default
    penalty: float = 0.0  # training reward − penalty · mean(residual²) per env step (hpe_agents.residual)
    rate_penalty: float = 0.0  # training reward − rate_penalty · mean(Δresidual²) per agent step
    penalty_gate: float | None = None  # m: the penalty weighted by exp(−(|ξ − c| / penalty_gate)²) (residual.py)

    def __post_init__(self) -> None:
        self.period = check_period(self.period)
        check_choice("residual.space", self.space, RESIDUAL_SPACES)
        check_range("residual.penalty", self.penalty, 0.0, 100.0)
        check_range("residual.rate_penalty", self.rate_penalty, 0.0, 100.0)
        if self.penalty_gate is not None:
            check_range("residual.penalty_gate", self.penalty_gate, 0.0, 1.0, lo_open=True)
        if self.task_scale is not None and self.space != "task":
            raise ConfigError("residual.task_scale is for residual.space: task")


@dataclass
class CurriculumSpec:
    """Push-impulse curriculum: the training envs' ``push.impulse_range`` (N·s) moves linearly from
    ``impulse_start`` to ``impulse_end`` over the first ``fraction`` of ``total_timesteps`` (updated every
    ``every`` env steps), then stays at ``impulse_end`` (:mod:`hpe_agents.curriculum`)."""

    impulse_start: list = field(default_factory=lambda: [0.0, 10.0])
    impulse_end: list = field(default_factory=lambda: [10.0, 30.0])
    fraction: float = 0.8
    every: int = 10_000

    def __post_init__(self) -> None:
        for name in ("impulse_start", "impulse_end"):
            v = getattr(self, name)
            if (not isinstance(v, (list, tuple)) or len(v) != 2 or not all(isinstance(x, (int, float))
                                                                            and not isinstance(x, bool) for x in v)
                    or not 0.0 <= v[0] <= v[1] <= 1e4):
                raise ConfigError(f"curriculum.{name} must be [low, high] N·s with 0 <= low <= high <= 1e4, "
                                  f"got {v!r}")
            setattr(self, name, [float(x) for x in v])
        check_range("curriculum.fraction", self.fraction, 0.0, 1.0, lo_open=True)
        if self.every < 1:
            raise ConfigError(f"curriculum.every={self.every} must be >= 1 (env steps)")


@dataclass
class TrainConfig:
    algo: str
    env: EnvSpec
    total_timesteps: int
    policy: str = "MlpPolicy"
    n_envs: int = 2
    vec_env: str = "dummy"
    seed: int = 0
    normalize: NormalizeSpec = field(default_factory=NormalizeSpec)
    hyperparameters: dict = field(default_factory=dict)
    policy_kwargs: dict = field(default_factory=dict)
    eval: EvalSpec = field(default_factory=EvalSpec)
    checkpoint_freq: int = 50_000
    residual: ResidualSpec | None = None
    curriculum: CurriculumSpec | None = None
    device: str = "cpu"
    symmetric: bool = False  # a left-right mirror-equivariant policy (hpe_agents.symmetry; PPO, MlpPolicy)
    #: torch's intra-op threads in the learner. 1 by default: the networks are small MLPs, and the subprocess env
    #: workers need the cores (torch's OpenMP threads spin after each op on the core a worker waits for). On 2
    #: cores (benchmarks/bench_training_throughput.py --torch-threads 1 2): ppo_residual_ankle_task_sym_p5 learns
    #: at 137 agent steps/s with 1 and 107 with 2; ppo_stand_scratch_rest at 512 and 529 env steps/s.
    torch_threads: int = 1
    #: the policy's mean action starts at exactly 0 (its output layer zeroed: a residual agent starts as its base,
    #: action for action); for SAC also its state-dependent log-std head starts flat at
    #: ``policy_kwargs.log_std_init`` (hpe_agents.train.zero_action_head)
    zero_init: bool = False

    def __post_init__(self) -> None:
        if self.algo not in ALGOS:
            raise ConfigError(f"algo={self.algo!r}; choose one of {ALGOS}")
        if self.symmetric and (self.algo != "PPO" or self.policy != "MlpPolicy"):
            raise ConfigError(f"symmetric: true is for algo PPO with policy MlpPolicy, got algo={self.algo!r}, "
                              f"policy={self.policy!r}")
        if self.vec_env not in VEC_ENVS:
            raise ConfigError(f"vec_env={self.vec_env!r}; choose one of {VEC_ENVS}")
        if isinstance(self.torch_threads, bool) or not isinstance(self.torch_threads, int) or not (
                1 <= self.torch_threads <= 1024):
            raise ConfigError(f"torch_threads={self.torch_threads!r} must be an integer in [1, 1024]")
        for name in ("total_timesteps", "n_envs", "checkpoint_freq"):
            if getattr(self, name) < 1:
                raise ConfigError(f"{name}={getattr(self, name)} must be >= 1")
        if self.eval.freq < 1 or self.eval.n_episodes < 1:
            raise ConfigError("eval.freq and eval.n_episodes must be >= 1")
        check_choice("device", self.device, DEVICES)
        cls = algorithm(self.algo)
        policies = sorted(getattr(cls, "policy_aliases", {}))
        if policies and self.policy not in policies:
            raise ConfigError(f"policy={self.policy!r} is not a {self.algo} policy; choose one of {policies}")
        allowed = init_parameters(cls) - {"self", "policy", "env", "seed", "device", "tensorboard_log",
                                          "policy_kwargs", "verbose", "_init_setup_model"}
        unknown = set(self.hyperparameters) - allowed
        if unknown:
            raise ConfigError(f"hyperparameters has unknown keys {sorted(unknown)} for {self.algo}; allowed "
                              f"{sorted(allowed)}")

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)


def _check_type(path: str, value, tp):
    origin = typing.get_origin(tp)
    if origin in (typing.Union, types.UnionType):
        args = typing.get_args(tp)
        if value is None and type(None) in args:
            return None
        tp = next(a for a in args if a is not type(None))
    if dataclasses.is_dataclass(tp):
        return from_dict(tp, value, path)
    expect = {int: (int,), float: (int, float), bool: (bool,), str: (str,), dict: (dict,)}.get(tp)
    if expect is None:
        return value
    if isinstance(value, bool) and tp in (int, float):
        raise ConfigError(f"{path} must be {tp.__name__}, got bool {value!r}")
    if not isinstance(value, expect):
        raise ConfigError(f"{path} must be {tp.__name__}, got {type(value).__name__} {value!r}")
    return float(value) if tp is float else value  # type: ignore[arg-type]


def from_dict(cls, data, path: str = ""):
    """Build dataclass ``cls`` from a mapping, rejecting unknown keys and wrong types."""
    if not isinstance(data, dict):
        raise ConfigError(f"{path or 'config'} must be a mapping, got {type(data).__name__}")
    hints = typing.get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = set(data) - set(fields)
    if unknown:
        where = f" in {path}" if path else ""
        raise ConfigError(f"unknown key(s) {sorted(unknown)}{where}; allowed {sorted(fields)}")
    missing = [n for n, f in fields.items() if n not in data and f.default is dataclasses.MISSING
               and f.default_factory is dataclasses.MISSING]
    if missing:
        raise ConfigError(f"missing key(s) {missing}" + (f" in {path}" if path else ""))
    values = {k: _check_type(f"{path}.{k}" if path else k, v, hints[k]) for k, v in data.items()}
    return cls(**values)


def load_config(path: str | Path, overrides: dict | None = None) -> TrainConfig:
    """Read a YAML training config (``overrides`` replace top-level keys); every error names the file or key."""
    data = load_yaml_mapping(path)
    data.update(overrides or {})
    return from_dict(TrainConfig, data)
