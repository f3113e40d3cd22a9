"""Train, resume and log stable-baselines3 agents on the HumanoidPush envs from a :class:`TrainConfig`.

A run folder holds ``config.yaml``, ``model.zip``, ``vecnormalize.pkl`` (the normalization statistics,
saved with the model), ``checkpoints/``, ``eval/evaluations.npz`` (the training curve), ``monitor/``
episode logs, ``tb/`` TensorBoard logs, ``metrics.json`` (throughput) and ``training_curve.png``.
"""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import yaml

import humanoid_push_envs  # noqa: F401
from hpe_agents.config import TrainConfig, algorithm, load_config
from hpe_agents.policy import CONFIG_FILE, MODEL_FILE, VECNORM_FILE
from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.core.threads import single_threaded_blas_children


def _env_fn(cfg: TrainConfig, rank: int, monitor_dir: Path | None):
    def make():
        from stable_baselines3.common.monitor import Monitor

        if cfg.residual is not None:
            r = cfg.residual
            env = gym.make("HumanoidPush/Residual-v0", env_id=cfg.env.id, base_policy=r.base_policy,
                           residual_scale=r.scale, residual_clip=r.clip, base_in_obs=r.base_in_obs,
                           residual_period=r.period, residual_space=r.space, task_scale=r.task_scale,
                           residual_penalty=r.penalty, residual_rate_penalty=r.rate_penalty,
                           residual_penalty_gate=r.penalty_gate, **cfg.env.kwargs)
        else:
            env = gym.make(cfg.env.id, **cfg.env.kwargs)
        return Monitor(env, str(monitor_dir / f"env{rank}") if monitor_dir else None)

    return make


def make_vec_env(cfg: TrainConfig, n_envs: int, seed: int, monitor_dir: Path | None):
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecEnv

    fns = [_env_fn(cfg, i, monitor_dir) for i in range(n_envs)]
    venv: VecEnv
    if cfg.vec_env == "subproc":
        with single_threaded_blas_children():  # each env process: one BLAS thread (the cores are taken)
            venv = SubprocVecEnv(fns, start_method="spawn")
    else:
        venv = DummyVecEnv(fns)
    venv.seed(seed)
    return venv


def env_mirrors_of(cfg: TrainConfig):
    """(observation mirror, action mirror) of the config's training env (one env built to read them)."""
    from hpe_agents.symmetry import env_mirrors

    env = _env_fn(cfg, 0, None)()
    try:
        return env_mirrors(env)
    finally:
        env.close()


def _model(cfg: TrainConfig, venv, tb_dir: Path, mirrors=None):
    if cfg.algo == "SAC" and "log_std_init" in cfg.policy_kwargs and not cfg.zero_init \
            and not cfg.hyperparameters.get("use_sde", False):
        # SB3's SAC actor reads log_std_init only with gSDE; its plain log-std head starts at random weights (a
        # pre-squash std of about 1: residuals at full scale from the first step). Checked here, for new models
        # only: runs saved with such a config still load and evaluate.
        raise ConfigError("policy_kwargs.log_std_init has no effect for SAC without hyperparameters.use_sde; set "
                          "zero_init: true to start the actor's log-std head at it, or remove it")
    policy: Any = cfg.policy  # an SB3 alias, or the policy class itself
    kwargs = dict(cfg.policy_kwargs)
    if mirrors is not None:  # symmetric: the mirror-equivariant MLP policy
        from hpe_agents.symmetry import MirrorPolicy

        policy, kwargs = MirrorPolicy, {**kwargs, "obs_mirror": mirrors[0], "action_mirror": mirrors[1]}
    try:  # the values of the user's hyperparameters meet SB3's own checks here
        model = algorithm(cfg.algo)(policy, venv, seed=cfg.seed, device=cfg.device, tensorboard_log=str(tb_dir),
                                    policy_kwargs=kwargs or None, verbose=0, **cfg.hyperparameters)
    except (TypeError, ValueError, AssertionError) as e:
        raise ConfigError(f"{cfg.algo} rejected the config's hyperparameters/policy_kwargs: {type(e).__name__}: "
                          f"{e}") from None
    if cfg.zero_init:
        zero_action_head(model)
    return model


def zero_action_head(model) -> None:
    """Zero the output layer of ``model``'s mean action (weights and biases): the deterministic action is 0 for
    every observation until training moves it — for a residual agent, its base exactly. SAC's actor (without
    gSDE) has a state-dependent log-std head too, which SB3 starts at random weights whatever
    ``log_std_init`` says (that setting is gSDE's): its weights are zeroed and its biases set to the actor's
    ``log_std_init``, a pre-squash std of exp(log_std_init) everywhere. PPO's log-std is a parameter SB3 already
    starts at ``log_std_init``."""
    import torch
    from stable_baselines3 import SAC

    heads: list[tuple[Any, float]]
    if isinstance(model, SAC):
        mu = model.actor.mu
        heads = [(mu[0] if isinstance(mu, torch.nn.Sequential) else mu, 0.0)]
        if not model.actor.use_sde:
            heads.append((model.actor.log_std, float(model.actor.log_std_init)))
    else:
        heads = [(model.policy.action_net, 0.0)]
    with torch.no_grad():
        for layer, bias in heads:
            layer.weight.zero_()
            layer.bias.fill_(bias)


def resume_point(run: Path) -> tuple[Path, Path | None]:
    """(model, normalization) to continue ``run`` from: its ``model.zip``, else its newest checkpoint."""
    if (run / MODEL_FILE).exists():
        return run / MODEL_FILE, (run / VECNORM_FILE) if (run / VECNORM_FILE).exists() else None
    ckpts = sorted((run / "checkpoints").glob("model_*_steps.zip"), key=lambda p: int(p.stem.split("_")[1]))
    if not ckpts:
        raise ConfigError(f"{run} has neither {MODEL_FILE} nor a checkpoint in {run / 'checkpoints'}: nothing to "
                          "resume (the run stopped before its first checkpoint; train it again)")
    steps = ckpts[-1].stem.split("_")[1]
    vec = run / "checkpoints" / f"model_vecnormalize_{steps}_steps.pkl"
    return ckpts[-1], vec if vec.exists() else None


def _save(model, venv, out: Path) -> None:
    from stable_baselines3.common.vec_env import VecNormalize

    model.save(out / MODEL_FILE)
    if isinstance(venv, VecNormalize):
        venv.save(str(out / VECNORM_FILE))


def train(cfg: TrainConfig, out: str | Path, resume: bool = False, extra_timesteps: int | None = None,
          progress_bar: bool = True) -> dict:
    """Train (or, with ``resume``, continue) and save the run in ``out``; returns the metrics."""
    import torch

    out = Path(out)
    if not resume and (out / MODEL_FILE).exists():
        raise ConfigError(f"{out} already holds a trained model; use resume or another --out")
    torch.set_num_threads(cfg.torch_threads)  # the learner's; the env workers are separate processes
    out.mkdir(parents=True, exist_ok=True)
    (out / "monitor").mkdir(exist_ok=True)
    (out / CONFIG_FILE).write_text(yaml.safe_dump(cfg.to_dict(), sort_keys=False))
    venv = make_vec_env(cfg, cfg.n_envs, cfg.seed, out / "monitor")
    try:
        eval_env = make_vec_env(cfg, 1, cfg.eval.seed, None)
    except BaseException:
        venv.close()
        raise
    try:
        return _train(cfg, out, venv, eval_env, resume, extra_timesteps, progress_bar)
    finally:  # the subprocess workers never outlive the run, also when learn() raises or is interrupted
        venv.close()
        eval_env.close()


def _train(cfg: TrainConfig, out: Path, venv, eval_env, resume: bool, extra_timesteps: int | None,
           progress_bar: bool) -> dict:
    from stable_baselines3.common.callbacks import CallbackList, CheckpointCallback, EvalCallback
    from stable_baselines3.common.vec_env import VecNormalize

    n = cfg.normalize
    model_file, vec_file = resume_point(out) if resume else (None, None)
    mirrors = env_mirrors_of(cfg) if cfg.symmetric and not resume else None
    if n.observations or n.rewards:
        if resume:
            if vec_file is None:
                raise ConfigError(f"{out} has no saved normalization ({VECNORM_FILE}) to resume with")
            venv = VecNormalize.load(str(vec_file), venv)
        else:
            venv = VecNormalize(venv, norm_obs=n.observations, norm_reward=n.rewards, clip_obs=n.clip_obs,
                                gamma=cfg.hyperparameters.get("gamma", 0.99))
            if mirrors is not None and n.observations:  # statistics that commute with the mirror
                from hpe_agents.symmetry import MirrorRunningMeanStd

                venv.obs_rms = MirrorRunningMeanStd(mirrors[0], shape=venv.observation_space.shape)
        eval_env = VecNormalize(eval_env, norm_obs=n.observations, norm_reward=False, clip_obs=n.clip_obs,
                                training=False)
    if resume:
        model = algorithm(cfg.algo).load(model_file, env=venv, device=cfg.device)
        model.tensorboard_log = str(out / "tb")
    else:
        model = _model(cfg, venv, out / "tb", mirrors)
    steps = extra_timesteps if resume and extra_timesteps else cfg.total_timesteps
    per_env = lambda k: max(1, k // cfg.n_envs)
    schedule = []
    if cfg.curriculum is not None:
        from hpe_agents.curriculum import ImpulseCurriculum

        schedule.append(ImpulseCurriculum(cfg.curriculum, cfg.total_timesteps))
    callbacks = CallbackList([
        *schedule,
        CheckpointCallback(per_env(cfg.checkpoint_freq), str(out / "checkpoints"), name_prefix="model",
                           save_vecnormalize=True),
        EvalCallback(eval_env, n_eval_episodes=cfg.eval.n_episodes, eval_freq=per_env(cfg.eval.freq),
                     log_path=str(out / "eval"), best_model_save_path=str(out / "best"), deterministic=True,
                     verbose=0),
    ])
    t0 = time.perf_counter()
    start = model.num_timesteps
    try:
        model.learn(steps, callback=callbacks, progress_bar=progress_bar, reset_num_timesteps=not resume,
                    tb_log_name=cfg.algo)
    except KeyboardInterrupt:  # Ctrl-C (or SIGTERM, which the CLI turns into one): keep a resumable run
        _save(model, venv, out)
        raise
    wall = time.perf_counter() - t0
    _save(model, venv, out)
    # A residual agent with period k runs k env steps per agent step (fewer only at an episode's end: ≈)
    period = cfg.residual.period if cfg.residual is not None else 1
    rate = (model.num_timesteps - start) / wall
    metrics = {"timesteps": int(model.num_timesteps), "steps_this_run": int(model.num_timesteps - start),
               "wall_time_s": wall, "agent_steps_per_s": rate, "period": period, "env_steps_per_s": rate * period,
               "n_envs": cfg.n_envs}
    prev = json.loads((out / "metrics.json").read_text()) if resume and (out / "metrics.json").exists() else {}
    metrics["runs"] = prev.get("runs", []) + [dict(metrics)]
    (out / "metrics.json").write_text(json.dumps(metrics, indent=2))
    plot_training_curve(out)
    return metrics


def resume(run: str | Path, extra_timesteps: int, progress_bar: bool = True) -> dict:
    run = Path(run)
    if not (run / CONFIG_FILE).exists():
        raise ConfigError(f"{run} is not a training run folder (no {CONFIG_FILE})")
    return train(load_config(run / CONFIG_FILE), run, resume=True, extra_timesteps=extra_timesteps,
                 progress_bar=progress_bar)


def plot_training_curve(run: Path) -> Path | None:
    """Evaluation return (mean ± std over the eval episodes) against timesteps, from eval/evaluations.npz."""
    f = run / "eval" / "evaluations.npz"
    if not f.exists():
        return None
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    d = np.load(f)
    t, r = d["timesteps"], d["results"]
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(t, r.mean(axis=1), "o-")
    ax.fill_between(t, r.mean(axis=1) - r.std(axis=1), r.mean(axis=1) + r.std(axis=1), alpha=0.3)
    ax.set_xlabel("timesteps")
    ax.set_ylabel("evaluation return")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    path = run / "training_curve.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
