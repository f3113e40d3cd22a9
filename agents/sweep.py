"""Multi-seed training sweeps: one training config, several seeds, each run its own normal run folder.

    hpe-agents sweep ppo_lipm --seeds 0 1 2 --out runs/agents/ppo_lipm_sweep --backend ray

Each seed trains ``OUT/seed_<k>`` exactly as ``hpe-agents train`` would with ``seed: k`` (config.yaml, model,
normalization, TensorBoard logs, training curve), as a call of the chosen backend
(:mod:`humanoid_push_envs.evaluation.backends`: in this process, in spawned processes, or as Ray tasks of
``cpus_per_run`` CPUs on a local Ray or a cluster). A run that raises is recorded with its error and the others
go on; ``OUT/sweep.json`` and :func:`summary_table` report every run's final evaluation (the saved model's
evaluation return, mean ± std, :func:`final_evaluation`), its training curve's best, steps, wall time and
throughput.
A run folder that already holds a finished model is reported again, not retrained (a sweep can be re-run to
complete an interrupted one).
"""

from __future__ import annotations

import dataclasses
import json
import traceback
from pathlib import Path
from typing import Any

import numpy as np

from hpe_agents.config import TrainConfig, from_dict
from hpe_agents.policy import MODEL_FILE, VECNORM_FILE
from humanoid_push_envs.core.errors import ConfigError, check_range
from humanoid_push_envs.evaluation.backends import backend_name, make_backend

SUMMARY_FILE = "sweep.json"


def final_evaluation(run: Path, cfg: TrainConfig) -> dict[str, float | None]:
    """The saved model's evaluation return (mean ± std over ``cfg.eval.n_episodes`` deterministic episodes on the
    eval env, seed ``cfg.eval.seed``, with the run's frozen normalization), and the best mean of the training
    curve (``eval/evaluations.npz``; None when no evaluation fell inside the run)."""
    from stable_baselines3.common.evaluation import evaluate_policy
    from stable_baselines3.common.vec_env import VecNormalize

    from hpe_agents.config import algorithm
    from hpe_agents.train import make_vec_env

    venv = make_vec_env(cfg, 1, cfg.eval.seed, None)
    try:
        if (run / VECNORM_FILE).exists():
            venv = VecNormalize.load(str(run / VECNORM_FILE), venv)
            venv.training, venv.norm_reward = False, False
        model = algorithm(cfg.algo).load(run / MODEL_FILE, device="cpu")
        rewards, _ = evaluate_policy(model, venv, n_eval_episodes=cfg.eval.n_episodes, deterministic=True,
                                     return_episode_rewards=True)
    finally:
        venv.close()
    f = run / "eval" / "evaluations.npz"
    best = float(np.load(f)["results"].mean(axis=1).max()) if f.exists() else None
    return {"final_return_mean": float(np.mean(rewards)), "final_return_std": float(np.std(rewards)),
            "best_return_mean": best}


def _metrics(run: Path) -> dict:
    m = json.loads((run / "metrics.json").read_text()) if (run / "metrics.json").exists() else {}
    return {k: m.get(k) for k in ("timesteps", "wall_time_s", "env_steps_per_s")}


def train_one(args: tuple[dict, str]) -> dict:
    """Train one seed's run (a backend call: plain data in, plain data out)."""
    from hpe_agents.train import train

    cfg_dict, folder = args
    cfg = from_dict(TrainConfig, cfg_dict)
    run = Path(folder)
    row: dict[str, Any] = {"seed": cfg.seed, "run": str(run), "status": "trained"}
    try:
        if (run / MODEL_FILE).exists():
            row["status"] = "existing"
        else:
            train(cfg, run, progress_bar=False)
        row.update(final_evaluation(run, cfg))
    except Exception as e:  # one run's failure is its row, not the sweep's end
        row.update(status="error", error=f"{type(e).__name__}: {e}", traceback=traceback.format_exc(limit=5),
                   final_return_mean=None, final_return_std=None, best_return_mean=None)
    return {**row, **_metrics(run)}


def sweep(cfg: TrainConfig, out: str | Path, seeds: list[int], backend: str | None = None,
          address: str | None = None, workers: int | None = None, cpus_per_run: float | None = None) -> list[dict]:
    """Train ``cfg`` once per seed into ``out/seed_<k>``; returns (and writes to ``out/sweep.json``) one row per
    seed in ``seeds`` order. ``workers``: parallel runs for the process backend, the local Ray's CPUs for
    ``backend="ray"`` (default: one run at a time, resp. all cores). ``cpus_per_run``: the CPUs each Ray task
    reserves (default: ``n_envs`` for a subprocess vec env, else 1)."""
    seeds = [int(s) for s in seeds]
    if not seeds or len(set(seeds)) != len(seeds):
        raise ConfigError(f"seeds must be a non-empty list of distinct integers, got {seeds}")
    workers = 1 if workers is None and backend != "ray" else workers
    if workers is not None:
        workers = int(check_range("workers", workers, 1, 4096))
    cpus = cpus_per_run if cpus_per_run is not None else float(cfg.n_envs if cfg.vec_env == "subproc" else 1)
    name = backend_name(backend, workers or 1, address)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    items = {str(s): (dataclasses.replace(cfg, seed=s).to_dict(), str(out / f"seed_{s}")) for s in seeds}
    rows: dict[str, dict] = {}
    runner = make_backend(name, workers, address, retries=0, cpus_per_task=cpus)
    try:
        runner.run(train_one, items, lambda key, row: rows.__setitem__(key, row))
    finally:
        runner.close(terminate=len(rows) < len(items))
        done = [rows[str(s)] for s in seeds if str(s) in rows]
        (out / SUMMARY_FILE).write_text(json.dumps({"config": cfg.to_dict(), "backend": name, "runs": done},
                                                   indent=2, default=str))
    return done


def summary_table(rows: list[dict]) -> str:
    """A markdown table of the runs and, below it, the mean ± std of the final evaluations over the seeds."""
    fmt = lambda v, spec: "—" if v is None else format(v, spec)
    lines = ["| seed | status | timesteps | wall (s) | env steps/s | final return (mean ± std) | best return |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        final = "—" if r["final_return_mean"] is None else \
            f"{r['final_return_mean']:.2f} ± {r['final_return_std']:.2f}"
        lines.append(f"| {r['seed']} | {r['status']} | {fmt(r['timesteps'], 'd')} | {fmt(r['wall_time_s'], '.1f')} | "
                     f"{fmt(r['env_steps_per_s'], ',.0f')} | {final} | {fmt(r['best_return_mean'], '.2f')} |")
    finals = [r["final_return_mean"] for r in rows if r["final_return_mean"] is not None]
    if finals:
        lines.append(f"\nfinal return over {len(finals)} seed(s): {np.mean(finals):.2f} ± {np.std(finals):.2f}")
    return "\n".join(lines)
