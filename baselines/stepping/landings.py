"""Footstep placement, steps per push and leg crossing of the stepping policy over a fixed set of pushes (run by
hand).

    python -m hpe_baselines.stepping.landings            # thesis72, 14 pushes of 28-40 N·s x seeds 0 1 2

Each push is a 0.1 s mid-torso push at 1 s of a 4.15 s Stand-v0 episode (the protocol's timing); a trial is
recovered when the robot has not fallen and its COM moves slower than 0.1 m/s at the end. For the recovered
trials it prints the distance between each planned and landed footstep (``SteppingPolicy.landings``) and how
many steps each took; for every trial, the smallest lateral gap between the feet over all its ticks (the left
sole's position minus the right's along the left axis of the pelvis heading, m: negative means crossed legs) and
the largest turn of a foot about the vertical (its yaw against its yaw at reset; a stance foot twisting on the
ground shows here).
"""

from __future__ import annotations

import argparse

import gymnasium as gym
import numpy as np

import humanoid_push_envs  # noqa: F401  (registers the ids)
from hpe_baselines.stepping.policy import SteppingPolicy

#: (impulse N·s, direction deg): forward, backward, diagonal and sideways pushes the ankle strategy cannot hold.
PUSHES = ((28, 0), (34, 0), (38, 0), (30, 180), (36, 180), (40, 180), (28, 45), (28, 315), (29, 135), (29, 225),
          (36, 90), (38, 90), (36, 270), (38, 270))


def lateral_gap(foot_pos: np.ndarray, heading: float) -> float:
    """Left sole minus right sole (m) along the left axis of the robot's heading (``foot_pos`` (2, 3) m, world
    frame, left first; ``heading``: the pelvis yaw, rad); negative when the legs are crossed."""
    dx, dy = foot_pos[0, :2] - foot_pos[1, :2]
    return float(-np.sin(heading) * dx + np.cos(heading) * dy)


def foot_yaws(foot_quat: np.ndarray) -> np.ndarray:
    """Yaw (rad) of each foot from its world-frame quaternion (``foot_quat`` (2, 4), wxyz)."""
    w, x, y, z = foot_quat.T
    return np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def foot_turn(foot_quat: np.ndarray, yaw0: np.ndarray) -> float:
    """The larger turn of the two feet about the vertical since their yaws ``yaw0`` (rad, wrapped to [-π, π))."""
    turned = (foot_yaws(foot_quat) - yaw0 + np.pi) % (2 * np.pi) - np.pi
    return float(np.abs(turned).max())


def run(model: str = "thesis72", seeds=(0, 1, 2)) -> tuple[list[float], list[int], int, dict[int, float], float]:
    """(landing errors m, steps per recovered trial, number of trials, smallest lateral gap of the feet by push
    direction m, largest foot turn rad); the last two over every tick of the recovered trials."""
    errors: list[float] = []
    steps: list[int] = []
    gap: dict[int, float] = {}
    turn = 0.0
    for impulse, direction in PUSHES:
        for seed in seeds:
            push = dict(impulse_range=(impulse, impulse), direction_deg=direction, duration=0.1, first_time=1.0,
                        max_pushes=1)
            env = gym.make("HumanoidPush/Stand-v0", model=model, push=push, episode_length_s=4.15)
            policy = SteppingPolicy(env)
            obs, info = env.reset(seed=seed)
            fell, physics, yaw0 = False, env.unwrapped.physics, foot_yaws(info["foot_quat"])  # type: ignore[attr-defined]
            trial_gap, trial_turn = np.inf, 0.0
            for _ in range(1660):
                action, _ = policy.predict(obs)
                obs, _, fell, _, info = env.step(action)
                trial_gap = min(trial_gap, lateral_gap(info["foot_pos"], physics.heading()))
                trial_turn = max(trial_turn, foot_turn(info["foot_quat"], yaw0))
                if fell:
                    break
            env.close()
            if not fell and float(np.hypot(*info["com_vel"][:2])) < 0.1:
                gap[direction], turn = min(gap.get(direction, np.inf), trial_gap), max(turn, trial_turn)
                steps.append(policy.steps)
                errors += [float(np.hypot(*(planned - landed))) for planned, landed in policy.landings]
    return errors, steps, len(PUSHES) * len(seeds), gap, turn


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--model", default="thesis72")
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    args = ap.parse_args()
    errors, steps, n, gap, turn = run(args.model, args.seeds)
    counts = dict(zip(*np.unique(steps, return_counts=True))) if steps else {}
    print(f"recovered {len(steps)} of {n} trials; steps per recovered trial: "
          f"{ {int(k): int(v) for k, v in counts.items()} }")
    if errors:
        e = np.array(errors) * 1000
        print(f"{len(e)} landings: planned vs landed footstep median {np.median(e):.1f} mm, max {e.max():.1f} mm")
    gaps = ", ".join(f"{k}°: {v:.3f}" for k, v in sorted(gap.items()))
    print(f"recovered trials, every tick: smallest lateral gap between the feet by push direction (m; < 0: crossed "
          f"in the pelvis frame) {gaps}; largest foot turn {np.degrees(turn):.1f} deg")


if __name__ == "__main__":
    main()
