"""The main job of the quick start: one ``HumanoidPush/Stand-v0`` episode under random pushes.

The reference policy, PR-MPC + DBFC (``hpe_baselines.stepping.policy:prmpc_dbfc``: the ankle strategy below its
limit, a step when a push needs one), the standing DBFC-VMC ankle strategy alone (``hpe_baselines.wbc.standing``)
or the joint-PD hold controls the robot; each push is printed (impulse in N·s, Δv in m/s, direction) and each step
(landed against planned footstep), then whether the robot fell; a plot of COM, COP and push force over time and a
JSON summary go to ``--out``. The defaults (thesis72, 25-35 N·s every 4-5 s: above the ankle strategy's forward
limit, below the stepping policy's maxima) make it step. Not every seed stays up: a second push soon after a
recovery is the stepping policy's known weakness (the README's stepping section has the measured rates). The
default seed is 1: on seed 0 the second push (33.9 N·s at 81.8°) ends in a fall with the momentum-adjusted
stepping default (an episode in 8-9 falls so, README).

    hpe-demo --model primus --seed 3 --duration 12 --policy ankle --impulse-range 10 40 --out runs/demo
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

import humanoid_push_envs  # noqa: F401  (registers the ids)
from hpe_baselines.pd_hold import JointPDHoldPolicy
from humanoid_push_envs.core.policy import Policy
from humanoid_push_envs.models import PRESETS

POLICIES = {"stepping": "PR-MPC + DBFC stepping (the reference policy)", "ankle": "DBFC-VMC ankle strategy",
            "reference": "DBFC-VMC ankle strategy", "pd_hold": "joint-PD hold"}  # "reference": the old name of ankle


def run_episode(model: str, seed: int, duration: float, impulse_range: tuple[float, float],
                action_mode: str = "torque", policy: str = "stepping", observer=None,
                interval_range: tuple[float, float] = (4.0, 5.0)) -> dict:
    """Run one episode; return the time series and the push records. ``observer(env, info)`` sees every step."""
    env = gym.make("HumanoidPush/Stand-v0", model=model, action_mode=action_mode, episode_length_s=duration,
                   push={"impulse_range": impulse_range, "first_time": 1.0, "interval_range": interval_range})
    pol: Policy
    if policy in ("ankle", "reference"):
        from hpe_baselines.wbc.standing import ankle

        pol = ankle(env)
    elif policy == "stepping":
        from hpe_baselines.stepping.policy import prmpc_dbfc

        pol = prmpc_dbfc(env)
    else:
        pol = JointPDHoldPolicy.from_env(env)
    obs, info = env.reset(seed=seed)
    series: dict[str, list[float]] = {k: [] for k in ("t", "com_x", "com_y", "cop_x", "cop_y", "force_x", "force_y")}
    pushes, steps, outcome = [], [], {"fell": False, "reason": None, "time": None}
    done = False
    while not done:
        action, _ = pol.predict(obs)
        obs, _, terminated, truncated, info = env.step(action)
        if observer is not None:
            observer(env, info)
        done = terminated or truncated
        series["t"].append(info["time"])
        for axis, i in (("x", 0), ("y", 1)):
            series[f"com_{axis}"].append(float(info["com_pos"][i]))
            series[f"cop_{axis}"].append(float(info["cop"][i]))
            series[f"force_{axis}"].append(float(info["push"]["force"][i]))
        last = getattr(pol, "last", {})
        if "touchdown" in last:
            steps.append({"time": info["time"], "foot": last["touchdown"], "landed": last["landed"].tolist(),
                          "planned": last["planned"].tolist()})
            print(f"  step: t = {info['time']:6.2f} s, {last['touchdown']} foot landed at "
                  f"({last['landed'][0]:.3f}, {last['landed'][1]:.3f}) m, planned ({last['planned'][0]:.3f}, "
                  f"{last['planned'][1]:.3f}) m", flush=True)
        if "push_finished" in info:
            rec = info["push_finished"]
            pushes.append(rec)
            print(f"  push {rec['index']}: t = {rec['start_time']:6.2f} s, J = {rec['impulse']:6.2f} N·s "
                  f"(Δv = {rec['delta_v']:.3f} m/s), direction {rec['direction_deg']:6.1f}°", flush=True)
        if terminated:
            outcome = {"fell": True, "reason": info.get("termination"), "time": info.get("time")}
    env.close()
    u: Any = env.unwrapped
    mass = float(u.total_mass)
    return {"model": model, "seed": seed, "mass_kg": mass, "series": series, "pushes": pushes, "steps": steps,
            "outcome": outcome}


def plot_episode(result: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    s = result["series"]
    t = np.asarray(s["t"])
    fig, axes = plt.subplots(3, 1, figsize=(9, 7), sharex=True)
    for ax, axis in zip(axes[:2], ("x", "y")):
        ax.plot(t, s[f"com_{axis}"], label=f"COM {axis}")
        ax.plot(t, s[f"cop_{axis}"], label=f"COP {axis}", alpha=0.8)
        ax.set_ylabel(f"{axis} (m)")
        ax.legend(loc="upper left")
        ax.grid(alpha=0.3)
    axes[2].plot(t, s["force_x"], label="push F_x")
    axes[2].plot(t, s["force_y"], label="push F_y")
    axes[2].set_ylabel("force (N)")
    axes[2].set_xlabel("time (s)")
    axes[2].legend(loc="upper left")
    axes[2].grid(alpha=0.3)
    o = result["outcome"]
    status = f"fell ({o['reason']}) at {o['time']:.2f} s" if o["fell"] else "stayed up"
    fig.suptitle(f"Stand-v0, {result['model']} ({result['mass_kg']:.0f} kg), seed {result['seed']}: {status}")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="hpe-demo", description=__doc__.splitlines()[0])
    p.add_argument("--model", default="thesis72", choices=sorted(PRESETS))
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--duration", type=float, default=10.0, help="episode length (s)")
    p.add_argument("--impulse-range", type=float, nargs=2, default=(25.0, 35.0), metavar=("LOW", "HIGH"),
                   help="push impulse range (N·s)")
    p.add_argument("--interval", type=float, nargs=2, default=(4.0, 5.0), metavar=("LOW", "HIGH"),
                   help="gap between the end of a push and the next (s)")
    p.add_argument("--policy", default="stepping", choices=sorted(POLICIES),
                   help="stepping: PR-MPC + DBFC, the reference policy (steps when the ankle strategy cannot hold a "
                        "push); ankle (or its old name reference): the DBFC-VMC ankle strategy alone; pd_hold: the "
                        "joint-PD baseline")
    p.add_argument("--action-mode", default="torque", choices=("torque", "pd"),
                   help="pd works with --policy pd_hold only (the reference policy outputs torques)")
    p.add_argument("--out", type=Path, default=Path("runs/demo"))
    p.add_argument("--video", type=Path, default=None,
                   help="also write an .mp4 of the episode (needs MUJOCO_GL=egl or osmesa and the video extra)")
    args = p.parse_args(argv)
    recorder = None
    if args.video is not None:
        from humanoid_push_envs.apps.video import LazyVideoRecorder, gl_available

        if not gl_available():
            p.error("--video needs an OpenGL context (try MUJOCO_GL=egl or osmesa)")
        recorder = LazyVideoRecorder()
    if not (math.isfinite(args.duration) and args.duration > 0):
        p.error(f"--duration must be positive, got {args.duration}")
    if args.policy != "pd_hold" and args.action_mode != "torque":
        p.error("--action-mode pd needs --policy pd_hold (the model-based policies output torques)")
    print(f"HumanoidPush/Stand-v0, model={args.model}, {POLICIES[args.policy]} ({args.action_mode} mode), "
          f"seed {args.seed}, {args.duration:g} s, pushes of {args.impulse_range[0]:g}-{args.impulse_range[1]:g} N·s")
    lo, hi = args.interval
    if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 <= lo <= hi):
        p.error(f"--interval must be 0 <= LOW <= HIGH (s), got {lo:g} {hi:g}")
    result = run_episode(args.model, args.seed, args.duration, tuple(args.impulse_range), args.action_mode,
                         args.policy, recorder, (lo, hi))
    result["policy"] = args.policy
    o = result["outcome"]
    print(f"fell: {'yes' if o['fell'] else 'no'}" + (f" ({o['reason']} at t = {o['time']:.2f} s)" if o["fell"] else "")
          + f"; {len(result['pushes'])} push(es) completed, {len(result['steps'])} step(s) taken")
    args.out.mkdir(parents=True, exist_ok=True)
    plot_path = args.out / "stand_episode.png"
    plot_episode(result, plot_path)
    summary = {k: result[k] for k in ("model", "policy", "seed", "mass_kg", "pushes", "steps", "outcome")}
    (args.out / "summary.json").write_text(json.dumps(summary, indent=2))
    print(f"wrote {plot_path} and {args.out / 'summary.json'}")
    if recorder is not None and recorder.recorder is not None:
        print(f"wrote {recorder.recorder.save(args.video)} ({len(recorder.recorder.frames)} frames)")
        recorder.recorder.close()
    return 0


if __name__ == "__main__":
    os.environ.setdefault("MPLBACKEND", "Agg")
    sys.exit(main())
