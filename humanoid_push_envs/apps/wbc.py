"""Command line for the whole-body reference policy: quiet standing and the push-recovery table.

    hpe-wbc stand --strategy ankle --seconds 60 [--state estimated] [--pushes] [--model thesis72]
    hpe-wbc stand --config configs/controllers/ankle_estimated.yaml   # options from YAML; flags override
    hpe-wbc dance [--seconds 6] [--clip clip.c3d] [--save-clip dance.c3d]   # motion-capture IK (7.2.2)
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
from humanoid_push_envs.core.errors import ConfigError, check_range, config_from_value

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


def dance(seconds: float = 6.0, model: str = "thesis72", clip_path: Path | None = None, arm_gain: float = 1.0,
          save_clip: Path | None = None, controller: dict | None = None, track_accelerations: bool = True) -> dict:
    """The standing force controller keeps balance while the upper body follows a marker clip (7.2.2): marker
    IK (Eq. 7.9, feet fixed, COM held) gives the reference pose of every clip frame; the DBFC-VMC ankle policy
    tracks it on the arms and torso with DBFC's joint-acceleration rows (``track_accelerations``: feed-forward of
    the reference q̈ plus PD) and its joint bias (``arm_gain`` × the default gains). Without a clip, the
    generated dance of :func:`hpe_baselines.wbc.mocap.dance_clip` is used (and written to ``save_clip``)."""
    import gymnasium as gym

    import humanoid_push_envs  # noqa: F401
    from hpe_baselines.robot_model import mujoco_to_pin_q
    from hpe_baselines.wbc.mocap import MarkerClip, MarkerIK, dance_motion, markers_of
    from hpe_baselines.wbc.standing import StandingBalancePolicy, StandingConfig

    env = gym.make("HumanoidPush/Stand-v0", model=model, push={"enabled": False}, episode_length_s=seconds + 1.5,
                   reset_noise_scale=0.0)
    u: Any = env.unwrapped
    q0 = mujoco_to_pin_q(u.desc.home_qpos)
    if clip_path is not None:
        clip = MarkerClip.load_c3d(clip_path)
    else:
        clip = markers_of(u.desc, dance_motion(u.desc, q0, seconds), 100.0)
        if save_clip is not None:
            clip.save_c3d(save_clip)
    q_ref, ik_rms = MarkerIK(u.desc, q0).track(clip)
    qd_ref = np.gradient(q_ref[:, 7:], 1.0 / clip.rate, axis=0)
    qdd_ref = np.gradient(qd_ref, 1.0 / clip.rate, axis=0)
    pol = StandingBalancePolicy(env, config_from_value(StandingConfig, {"strategy": "ankle", **(controller or {})},
                                                       "controller"))
    upper = np.array([i for i, n in enumerate(u.joint_names)
                      if n.startswith(("torso", "l_sh", "r_sh", "l_el", "r_el"))])
    pol.kq[upper] *= check_range("arm_gain", arm_gain, 0.0, 100.0)
    if track_accelerations:  # DBFC supplies the upper body's feed-forward torques (its q̈ rows, see DBFC.solve)
        pol.tracked = upper
    obs, info = env.reset(seed=0)
    t0, dt = 1.0, u.control_dt  # a second of quiet standing, then the clip
    sim_err, rel_err, fell = [], [], False
    hips = [clip.names.index(n) for n in ("l_hip", "r_hip") if n in clip.names]
    n = int(round((t0 + clip.duration) / dt))
    for k in range(n):
        e = max(0.0, k * dt - t0) * clip.rate
        i = min(int(e), len(q_ref) - 2)
        s = min(e - i, 1.0)
        pol.posture = (1 - s) * q_ref[i, 7:] + s * q_ref[i + 1, 7:]
        if k * dt >= t0:
            pol.posture_velocity = (1 - s) * qd_ref[i] + s * qd_ref[i + 1]
            pol.posture_acceleration = (1 - s) * qdd_ref[i] + s * qdd_ref[i + 1]
        a, _ = pol.predict(obs)
        obs, _, term, trunc, info = env.step(a)
        if k * dt >= t0 and (k % 4 == 0):  # the simulated robot's markers against the clip, 100 Hz
            frame = min(int(round(e)), len(clip.positions) - 1)
            q_now = mujoco_to_pin_q(u.data.qpos)
            got = markers_of(u.desc, q_now[None], clip.rate).positions[0]
            sim_err.append(np.linalg.norm(got - clip.positions[frame], axis=1))
            if hips:  # the same with the pelvis offset (mean hip marker error) removed: the motion itself
                shift = (got[hips] - clip.positions[frame][hips]).mean(axis=0)
                rel_err.append(np.linalg.norm(got - shift - clip.positions[frame], axis=1))
        if term or trunc:
            fell = bool(term)
            break
    env.close()
    def rms(e):
        return np.sqrt(np.mean(np.array(e) ** 2, axis=0)) if e else np.full(len(clip.names), np.nan)

    sim, rel = rms(sim_err), rms(rel_err)
    return {"model": model, "clip_seconds": clip.duration, "fell": fell, "markers": list(clip.names),
            "ik_rms_mm": {k: round(1000 * v, 2) for k, v in ik_rms.items()},
            "robot_rms_mm": {n: round(1000 * float(v), 1) for n, v in zip(clip.names, sim)},
            "robot_rms_about_pelvis_mm": {n: round(1000 * float(v), 1) for n, v in zip(clip.names, rel)}}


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
    dp = sub.add_parser("dance", help="balance while the upper body follows a marker clip (7.2.2)")
    dp.add_argument("--seconds", type=float, default=6.0, help="length of the generated clip (s)")
    dp.add_argument("--clip", type=Path, default=None, help="a C3D marker clip (default: the generated dance)")
    dp.add_argument("--save-clip", type=Path, default=None, help="write the generated clip as C3D here")
    dp.add_argument("--arm-gain", type=float, default=1.0, help="joint-bias gain scale on arms and torso")
    dp.add_argument("--no-feedforward", action="store_true",
                    help="track with the joint bias alone (no DBFC joint-acceleration rows)")
    dp.add_argument("--model", default="thesis72")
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
        if getattr(pre, "config", None) is not None:
            path = find_config(pre.config, "controllers" if pre.cmd == "stand" else "eval")
            apply_config_defaults(sp if pre.cmd == "stand" else tp, load_yaml_mapping(path), f"config {path}")
        args = ap.parse_args(argv)
        if args.cmd == "dance":
            print(json.dumps(dance(args.seconds, args.model, args.clip, args.arm_gain, args.save_clip,
                                   track_accelerations=not args.no_feedforward)))
            return 0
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
