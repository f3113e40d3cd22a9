"""Training throughput with 2 envs (run by hand): env steps/s of the vectorized envs alone (random actions)
and of PPO learning (sampling + updates), side by side in one run, for the shipped configs.

    python benchmarks/bench_training_throughput.py --steps 20000
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np

from hpe_agents.config import load_config
from hpe_agents.train import make_vec_env, train

CONFIGS = ["configs/agents/ppo_lipm.yaml", "configs/agents/ppo_stand_pd.yaml"]


def vec_rate(cfg, steps: int) -> float:
    venv = make_vec_env(cfg, cfg.n_envs, 0, None)
    venv.reset()
    rng = np.random.default_rng(0)
    t0 = time.perf_counter()
    for _ in range(steps // cfg.n_envs):
        venv.step(rng.uniform(-1, 1, (cfg.n_envs, *venv.action_space.shape)).astype(np.float32))
    rate = steps / (time.perf_counter() - t0)
    venv.close()
    return rate


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=20_000)
    args = ap.parse_args()
    print("| config | vec env | env steps/s, env only | env steps/s, PPO learning |")
    print("|---|---|---|---|")
    for c in CONFIGS:
        cfg = load_config(c, {"total_timesteps": args.steps})
        cfg.eval.freq = 10 * args.steps  # no evaluation inside the timed run
        env_only = vec_rate(cfg, args.steps)
        with tempfile.TemporaryDirectory() as d:
            m = train(cfg, Path(d) / "run", progress_bar=False)
        print(f"| {Path(c).name} | {cfg.vec_env} x {cfg.n_envs} | {env_only:,.0f} | {m['env_steps_per_s']:,.0f} |")


if __name__ == "__main__":
    main()
