"""Command line for the whole-body reference policy: quiet standing and the push-recovery table.

    hpe-wbc stand --strategy ankle --seconds 60 [--state estimated] [--pushes] [--model thesis72]
    hpe-wbc stand --config configs/controllers/ankle_estimated.yaml   # options from YAML; flags override
    hpe-wbc table [--directions 1|8] [--seeds 0 1 2] [--workers 2] [--out runs/wbc] [--model thesis72]

``stand`` takes the standing controller's settings (:class:`hpe_baselines.wbc.standing.StandingConfig` fields) as
``--controller '{"k_xi": 1.5}'`` (or a ``controller:`` mapping in the YAML) and env keywords as ``--env-kwargs``.

``table`` runs the push-recovery evaluation (thesis72 Stand-v0, pushes at mid torso for 0.1 s) for the
zero-torque and joint-PD baselines and the ankle and hip strategies, and prints the maxima side by side.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

from humanoid_push_envs.core.config_files import apply_config_defaults, find_config, load_yaml_mapping
from humanoid_push_envs.core.errors import ConfigError, config_from_value

POLICIES = {"zero torque": "hpe_baselines.policies:zero_torque", "joint-PD hold": "hpe_baselines.policies:pd_hold",
            "DBFC-VMC ankle": "hpe_baselines.wbc.standing:ankle", "weighted-ID hip": "hpe_baselines.wbc.standing:hip"}
THESIS = {"DBFC-VMC ankle": "18 (model 22)", "weighted-ID hip": "27 (model 31)"}


def stand(strategy: str, seconds: float, state: str, seed: int = 0, pushes: bool = False, model: str = "thesis72",
          env_kwargs: dict | None = None, controller: dict | None = None) -> dict:
    """Quiet standing (no push; or the env's default random pushes with ``pushes``): the fall flag and the
    largest COM excursion, speed and torso tilt after the first second. ``controller``: StandingConfig
    fields beside ``strategy`` and ``state``; ``env_kwargs``: further env keywords."""
    import gymnasium as gym

    import humanoid_push_envs  # noqa: F401
    from hpe_baselines.wbc.standing import StandingBalancePolicy, StandingConfig

    kwargs = {"model": model, **({} if pushes else {"push": {"enabled": False}}), **(env_kwargs or {})}
    env = gym.make("HumanoidPush/Stand-v0", episode_length_s=seconds, **kwargs)
    kw = {**({"joint_kp_scale": 0.02} if strategy == "hip" else {}), **(controller or {})}
    pol = StandingBalancePolicy(env, config_from_value(StandingConfig, {"strategy": strategy, "state": state, **kw},
                                                       "controller"))
    obs, info = env.reset(seed=seed)
    com0, drift, speed, tilt, fell, t = None, 0.0, 0.0, 0.0, False, 0.0
    ticks = []
    u: Any = env.unwrapped
    for _ in range(int(round(seconds / u.control_dt))):
        a, _ = pol.predict(obs)
        ticks.append(pol.last["timing"]["total"])
        obs, _, term, trunc, info = env.step(a)
        t = float(info["time"])
        if t > 1.0:  # after the initial settling from the reset pose
            com0 = info["com_pos"][:2].copy() if com0 is None else com0
            drift = max(drift, float(np.hypot(*(info["com_pos"][:2] - com0))))
            speed = max(speed, float(np.hypot(*info["com_vel"][:2])))
            tilt = max(tilt, float(info["torso_tilt"]))
        if term or trunc:
            fell = bool(term)
            break
    env.close()
    return {"strategy": strategy, "state": state, "pushes": pushes, "seconds": t, "fell": fell,
            "max_com_drift_m": drift,
            "max_com_speed_mps": speed, "max_torso_tilt_rad": tilt,
            "tick_median_us": float(np.median(ticks) * 1e6)}


def table(directions: list[float], seeds: list[int], workers: int | None, out: Path | None,
          model: str = "thesis72") -> dict:
    from humanoid_push_envs.evaluation.protocol import PushScenario
    from humanoid_push_envs.evaluation.sweep import evaluate

    scenario = PushScenario(env_kwargs={"model": model})
    rows = {}
    for name, spec in POLICIES.items():
        res = evaluate(spec, scenario, directions=directions, seeds=seeds, workers=workers, policy_name=name)
        rows[name] = {d: res.maxima[d]["impulse"] for d in directions}
        if out is not None:
            res.save(out / f"{spec.split(':')[1]}.json")
    return rows


def _json_dict(text: str) -> dict:
    value = json.loads(text)
    if not isinstance(value, dict):
        raise argparse.ArgumentTypeError("must be a JSON object")
    return value


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="hpe-wbc", description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    sp = sub.add_parser("stand")
    sp.add_argument("--strategy", choices=("ankle", "hip"), default="ankle")
    sp.add_argument("--seconds", type=float, default=60.0)
    sp.add_argument("--state", choices=("privileged", "estimated"), default="privileged")
    sp.add_argument("--pushes", action="store_true", help="keep the env's default random pushes")
    sp.add_argument("--seed", type=int, default=0)
    sp.add_argument("--controller", type=_json_dict, default={}, help="StandingConfig fields, JSON object")
    tp = sub.add_parser("table")
    tp.add_argument("--directions", type=int, choices=(1, 8), default=1)
    tp.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    tp.add_argument("--workers", type=int, default=None)
    tp.add_argument("--out", type=Path, default=None)
    for p in (sp, tp):
        p.add_argument("--model", default="thesis72", help="robot preset (or a dict of HumanoidParams in YAML)")
        p.add_argument("--config", default=None, help="YAML file (or a shipped config's name) of these options; flags "
                                                  "override it")
    sp.add_argument("--env-kwargs", type=_json_dict, default={}, help="further env keywords, JSON object")
    try:
        pre, _ = ap.parse_known_args(argv)
        if pre.config is not None:
            path = find_config(pre.config, "controllers" if pre.cmd == "stand" else "eval")
            apply_config_defaults(sp if pre.cmd == "stand" else tp, load_yaml_mapping(path), f"config {path}")
        args = ap.parse_args(argv)
        if args.cmd == "stand":
            print(json.dumps(stand(args.strategy, args.seconds, args.state, seed=args.seed, pushes=args.pushes,
                                   model=args.model, env_kwargs=args.env_kwargs, controller=args.controller)))
            return 0
        dirs = [0.0] if args.directions == 1 else [45.0 * k for k in range(8)]
        if args.out is not None:
            args.out.mkdir(parents=True, exist_ok=True)
        rows = table(dirs, args.seeds, args.workers, args.out, model=args.model)
    except ConfigError as e:
        print(f"hpe-wbc: error: {e}", file=sys.stderr)
        return 2
    print("| policy | " + " | ".join(f"{d:g}°" for d in dirs) + " | thesis sim, forward (N·s) |")
    print("|---|" + "---|" * len(dirs) + "---|")
    for name, r in rows.items():
        print(f"| {name} | " + " | ".join(f"{r[d]:.2f}" for d in dirs) + f" | {THESIS.get(name, '')} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
