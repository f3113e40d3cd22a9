"""Training throughput with 2 envs (run by hand): env steps/s of the bare vectorized env (the config's env id and
kwargs, no residual base policy; random actions), of the config's own training env (with its base policy, for
the residual configs), and of learning (sampling + updates, the config's algorithm), side by side in one run.
A residual config with a period k > 1 takes k env steps per agent step: its rates are given in env steps/s (agent
steps/s × k; ``--steps`` counts agent steps), with the agent steps/s in brackets.

    python benchmarks/bench_training_throughput.py --steps 20000
    python benchmarks/bench_training_throughput.py --steps 10000 --configs sac_residual_ankle ppo_stand_scratch
    python benchmarks/bench_training_throughput.py --steps 4000 --configs ppo_residual_ankle_task --torch-threads 1 2

``--torch-threads``: learning is timed once per value of the learner's ``torch_threads``, one row each, back to
back in the same run (the bare and training env rates are the config's, measured once).
"""

from __future__ import annotations

import argparse
import dataclasses
import tempfile
import time
from pathlib import Path

import numpy as np

from hpe_agents.config import load_config
from hpe_agents.train import make_vec_env, train
from humanoid_push_envs.core.config_files import find_config

CONFIGS = ["ppo_lipm", "ppo_stand_pd", "ppo_stand_scratch", "ppo_residual_ankle", "sac_residual_ankle",
           "ppo_residual_stepping", "ppo_residual_ankle_50hz", "ppo_residual_stepping_50hz", "ppo_residual_ankle_task"]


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
    ap.add_argument("--configs", nargs="+", default=CONFIGS, help="shipped config names or YAML paths")
    ap.add_argument("--torch-threads", type=int, nargs="+", default=None,
                    help="time learning with each of these torch_threads values (default: the config's)")
    args = ap.parse_args()
    print("| config | vec env | torch threads | bare env, steps/s | training env, steps/s | learning, steps/s | "
          "learning / bare |")
    print("|---|---|---|---|---|---|---|")
    for c in args.configs:
        cfg = load_config(find_config(c, "agents"), {"total_timesteps": args.steps})
        cfg.eval.freq = 10 * args.steps  # no evaluation inside the timed run
        bare = vec_rate(dataclasses.replace(cfg, residual=None), args.steps)
        own = vec_rate(cfg, args.steps) if cfg.residual is not None else bare
        k = cfg.residual.period if cfg.residual is not None else 1
        own *= k  # train() counts k env steps per agent step already
        for threads in args.torch_threads or [cfg.torch_threads]:
            with tempfile.TemporaryDirectory() as d:
                m = train(dataclasses.replace(cfg, torch_threads=threads), Path(d) / "run", progress_bar=False)
            rate = m["env_steps_per_s"]
            print(f"| {Path(c).stem} ({cfg.algo}) | {cfg.vec_env} x {cfg.n_envs} | {threads} | {bare:,.0f} | "
                  f"{_rate(own, k)} | {_rate(rate, k)} | {rate / bare:.2f} |")


def _rate(env_steps_per_s: float, period: int) -> str:
    """env steps/s, with the agent steps/s in brackets when an agent step is ``period`` > 1 env steps."""
    return f"{env_steps_per_s:,.0f}" + (f" ({env_steps_per_s / period:,.0f})" if period > 1 else "")


if __name__ == "__main__":
    main()
