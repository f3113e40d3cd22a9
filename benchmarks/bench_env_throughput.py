"""env.step throughput against raw MuJoCo stepping on the same model, substeps and states (run by hand).

For each case the env is stepped N times; before every step its MuJoCo integration state is recorded, and right
after the timed env step raw ``mj_step`` x substeps is timed from that state on a second ``MjData`` (restoring the
state is not timed; in pd and hydraulic mode the raw step keeps the control stored in that state, the torques of
the step before, so the ratio includes the whole servo or valve loop). The two are interleaved step by step, so a
change in the machine's load hits both alike (these machines are shared). Gymnasium's Humanoid-v5 is measured the
same way, at its own frame skip and at Stand-v0's (2 physics steps per env step), and so is a floor: the least a
Python env step of Stand-v0's robot does (check and clip the action, write the torques, the physics steps, copy
the sensors; no reward, termination or info), a lower bound for any env of this robot written in Python. Resets
are never timed. One process, one core, cases interleaved over ``--repeats`` rounds; the median round is
reported, with the ratio env / raw computed within each round.

    python benchmarks/bench_env_throughput.py --steps 4000 --repeats 3 --json runs/bench_env.json
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

import gymnasium as gym
import mujoco
import numpy as np

import humanoid_push_envs  # noqa: F401

STATE = mujoco.mjtState.mjSTATE_INTEGRATION


def _actions(space, kind: str, n: int, seed: int) -> list[np.ndarray]:
    if kind == "zero":
        return [np.zeros(space.shape, np.float32)] * n
    rng = np.random.default_rng(seed)
    return [rng.uniform(space.low, space.high).astype(np.float32) for _ in range(n)]


def _time_interleaved(env, actions, seed: int, substeps: int, ctrls: list[np.ndarray] | None) -> tuple[float, float]:
    """(env time, raw time) over ``actions``: each env step, then raw ``mj_step`` x substeps from its start state."""
    m, d = env.unwrapped.model, env.unwrapped.data
    raw = mujoco.MjData(m)
    s = np.empty(mujoco.mj_stateSize(m, STATE))
    env.reset(seed=seed)
    t_env = t_raw = 0.0
    for i, a in enumerate(actions):
        mujoco.mj_getState(m, d, s, STATE)
        t0 = time.perf_counter()
        _, _, term, trunc, _ = env.step(a)
        t_env += time.perf_counter() - t0
        mujoco.mj_setState(m, raw, s, STATE)
        if ctrls is not None:
            raw.ctrl[:] = ctrls[i]
        t0 = time.perf_counter()
        for _ in range(substeps):
            mujoco.mj_step(m, raw)
        t_raw += time.perf_counter() - t0
        if term or trunc:
            env.reset()
    return t_env, t_raw


class _FloorStep(gym.Wrapper):
    """The floor case: a step with only what every Gymnasium env of this robot must do (see the module doc)."""

    def __init__(self, env: gym.Env):
        super().__init__(env)
        u = env.unwrapped
        self._m, self._d, self._limits = u.model, u.data, u.torque_limits
        self._sensors, self._ctrl, self._n = u.data.sensordata, u.data.ctrl, u.n_substeps

    def step(self, action):
        a = np.asarray(action, np.float64)
        if not np.isfinite(a).all():
            raise ValueError("non-finite action")
        np.clip(a, -1.0, 1.0, out=a)
        np.multiply(a, self._limits, out=self._ctrl)
        for _ in range(self._n):
            mujoco.mj_step2(self._m, self._d)
            mujoco.mj_step1(self._m, self._d)
        done = bool(self._d.qpos[2] < 0.5)  # reset when down, as the other cases (never timed)
        return self._sensors.astype(np.float32), 0.0, done, False, {}


def measure(case: dict, steps: int, seed: int) -> dict:
    env = gym.make(case["id"], **case.get("kwargs", {}))
    if case.get("floor"):
        env = _FloorStep(env)
    u = env.unwrapped
    actions = _actions(env.action_space, case["actions"], steps, seed)
    if hasattr(u, "n_substeps"):  # HumanoidPush: torque mode, ctrl = a * tau_max
        substeps, control_dt = u.n_substeps, u.control_dt
        ctrls = [np.clip(a, -1, 1) * u.desc.torque_limits for a in actions] \
            if u.action_mode == "torque" else None
    else:  # Gymnasium MujocoEnv: ctrl = action, frame_skip physics steps
        substeps, control_dt = u.frame_skip, u.dt
        ctrls = [np.asarray(a, float) for a in actions]
    _time_interleaved(env, actions[: min(200, steps)], seed, substeps, ctrls)  # warm-up
    t_env, t_raw = _time_interleaved(env, actions, seed, substeps, ctrls)
    env.close()
    return {"env_steps_per_s": steps / t_env, "raw_steps_per_s": steps / t_raw,
            "real_time_factor": steps * control_dt / t_env, "overhead_ratio": t_env / t_raw,
            "control_dt": control_dt, "substeps": substeps}


CASES = [
    {"name": "Stand-v0 torque, zero actions", "id": "HumanoidPush/Stand-v0", "actions": "zero"},
    {"name": "Stand-v0 torque, random actions", "id": "HumanoidPush/Stand-v0", "actions": "random"},
    {"name": "Stand-v0 pd, zero actions", "id": "HumanoidPush/Stand-v0", "actions": "zero",
     "kwargs": {"action_mode": "pd"}},
    {"name": "Stand-v0 torque, zero actions, info_level=lean", "id": "HumanoidPush/Stand-v0", "actions": "zero",
     "kwargs": {"info_level": "lean"}},
    {"name": "Stand-v0 torque, random actions, info_level=lean", "id": "HumanoidPush/Stand-v0",
     "actions": "random", "kwargs": {"info_level": "lean"}},
    {"name": "Stand-v0 hydraulic, zero valve commands, numpy valve loop", "id": "HumanoidPush/Stand-v0",
     "actions": "zero", "kwargs": {"action_mode": "hydraulic", "actuator_options": {"valve_loop": "numpy"}}},
    {"name": "Stand-v0 hydraulic, zero valve commands, numba valve loop", "id": "HumanoidPush/Stand-v0",
     "actions": "zero", "kwargs": {"action_mode": "hydraulic", "actuator_options": {"valve_loop": "numba"}}},
    {"name": "Stand-v0 hydraulic, numba valve loop, info_level=lean", "id": "HumanoidPush/Stand-v0",
     "actions": "zero", "kwargs": {"action_mode": "hydraulic", "actuator_options": {"valve_loop": "numba"},
                                   "info_level": "lean"}},
    {"name": "Walk-v0 torque, random actions", "id": "HumanoidPush/Walk-v0", "actions": "random"},
    {"name": "Walk-v0 torque, random actions, info_level=lean", "id": "HumanoidPush/Walk-v0", "actions": "random",
     "kwargs": {"info_level": "lean"}},
    {"name": "Stand-v0 torque, random actions, info_level=lean, control_dt=0.015 (Humanoid-v5's control rate)",
     "id": "HumanoidPush/Stand-v0", "actions": "random", "kwargs": {"info_level": "lean", "control_dt": 0.015}},
    {"name": "Gymnasium Humanoid-v5, zero actions", "id": "Humanoid-v5", "actions": "zero"},
    {"name": "Gymnasium Humanoid-v5, random actions", "id": "Humanoid-v5", "actions": "random"},
    {"name": "Gymnasium Humanoid-v5, random actions, frame_skip=2 (Stand-v0's substeps)", "id": "Humanoid-v5",
     "actions": "random", "kwargs": {"frame_skip": 2}},
    {"name": "floor: the least Python step of Stand-v0's robot, random actions", "id": "HumanoidPush/Stand-v0",
     "actions": "random", "kwargs": {"info_level": "lean"}, "floor": True},
]


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--steps", type=int, default=4000)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--json", default=None, help="write the results here")
    args = p.parse_args()
    rounds: dict[str, list[dict]] = {c["name"]: [] for c in CASES}
    for _ in range(args.repeats):
        for case in CASES:
            rounds[case["name"]].append(measure(case, args.steps, args.seed))
    rows = []
    print("| case | env steps/s | raw steps/s | env/raw | real-time x | control dt (s) x substeps |")
    print("|---|---|---|---|---|---|")
    for case in CASES:
        rs = rounds[case["name"]]
        med = {k: statistics.median(r[k] for r in rs) for k in rs[0]}
        rows.append({"case": case["name"], **med})
        print(f"| {case['name']} | {med['env_steps_per_s']:,.0f} | {med['raw_steps_per_s']:,.0f} | "
              f"{med['overhead_ratio']:.2f} | {med['real_time_factor']:.1f} | "
              f"{med['control_dt']:g} x {int(med['substeps'])} |")
    if args.json:
        os.makedirs(os.path.dirname(args.json) or ".", exist_ok=True)
        with open(args.json, "w") as f:
            json.dump({"steps": args.steps, "repeats": args.repeats, "rows": rows}, f, indent=2)


if __name__ == "__main__":
    main()
