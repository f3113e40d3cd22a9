"""``hpe-agents``: train, resume and evaluate stable-baselines3 agents.

    hpe-agents train ppo_lipm --out runs/agents/ppo_lipm      # a shipped config by name, or a YAML path
    hpe-agents resume runs/agents/ppo_lipm --timesteps 100000
    hpe-agents evaluate runs/agents/ppo_lipm --directions 8 --seeds 0 1 2     (any hpe-eval option)
    hpe-agents sweep ppo_lipm --seeds 0 1 2 --out runs/agents/ppo_lipm_sweep --backend ray [--address ADDR]
    hpe-agents zoo-conf ppo    # the path of the shipped RL Baselines3 Zoo hyperparameters (rl_zoo3.train -conf)
"""

from __future__ import annotations

import argparse
import signal
import sys
from pathlib import Path

from humanoid_push_envs.core.errors import ConfigError


def _terminate(signum, frame):
    raise KeyboardInterrupt(f"signal {signum}")


def _sweep(args) -> int:
    from hpe_agents.config import load_config
    from hpe_agents.sweep import SUMMARY_FILE, summary_table, sweep
    from humanoid_push_envs.core.config_files import find_config

    cfg = load_config(find_config(args.config, "agents"),
                      {"total_timesteps": args.timesteps} if args.timesteps else None)
    rows = sweep(cfg, args.out, args.seeds, args.backend, args.address, args.workers, args.cpus_per_run)
    print(summary_table(rows))
    print(f"wrote {args.out / SUMMARY_FILE}")
    failed = [r for r in rows if r["status"] == "error"]
    for r in failed:
        print(f"seed {r['seed']} failed: {r['error']}", file=sys.stderr)
    return 1 if failed else 0


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    p = argparse.ArgumentParser(prog="hpe-agents", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    t = sub.add_parser("train")
    t.add_argument("config", help="a YAML file, or the name of a shipped config (ppo_lipm, ppo_stand_pd, ...)")
    t.add_argument("--out", type=Path, required=True)
    t.add_argument("--timesteps", type=int, default=None, help="override total_timesteps")
    t.add_argument("--no-progress", action="store_true")
    r = sub.add_parser("resume")
    r.add_argument("run", type=Path)
    r.add_argument("--timesteps", type=int, required=True)
    r.add_argument("--no-progress", action="store_true")
    sw = sub.add_parser("sweep", help="train one config for several seeds (OUT/seed_<k>), then a summary table")
    sw.add_argument("config")
    sw.add_argument("--seeds", type=int, nargs="+", required=True)
    sw.add_argument("--out", type=Path, required=True)
    sw.add_argument("--timesteps", type=int, default=None, help="override total_timesteps")
    sw.add_argument("--backend", default=None, choices=("serial", "process", "ray"),
                    help="where the runs train (default: serial, one after another)")
    sw.add_argument("--address", default=None, help="with --backend ray: an existing Ray cluster's address")
    sw.add_argument("--workers", type=int, default=None,
                    help="parallel runs (process backend) or the local Ray's CPUs (ray backend; default all)")
    sw.add_argument("--cpus-per-run", type=float, default=None,
                    help="CPUs each Ray task reserves (default: n_envs for a subproc vec env, else 1)")
    z = sub.add_parser("zoo-conf", help="print the path of the shipped rl-zoo3 hyperparameter file of an algorithm")
    z.add_argument("algo", help="ppo")
    e = sub.add_parser("evaluate", help="hpe-eval on the run's env with the saved policy")
    e.add_argument("run", type=Path, help="a run folder, its model.zip or a checkpoint (checkpoints/model_N_steps.zip)")
    if argv[:1] == ["evaluate"]:
        args, rest = p.parse_known_args(argv)
    else:
        args, rest = p.parse_args(argv), []
    signal.signal(signal.SIGTERM, _terminate)
    try:
        if args.cmd == "train":
            from hpe_agents.config import load_config
            from hpe_agents.train import train
            from humanoid_push_envs.core.config_files import find_config

            cfg = load_config(find_config(args.config, "agents"),
                              {"total_timesteps": args.timesteps} if args.timesteps else None)
            m = train(cfg, args.out, progress_bar=not args.no_progress)
        elif args.cmd == "sweep":
            return _sweep(args)
        elif args.cmd == "zoo-conf":
            from humanoid_push_envs.core.config_files import find_config

            print(find_config(args.algo, "zoo"))
            return 0
        elif args.cmd == "resume":
            from hpe_agents.train import resume

            m = resume(args.run, args.timesteps, progress_bar=not args.no_progress)
        else:
            import json

            from hpe_agents.config import load_config
            from hpe_agents.policy import CONFIG_FILE, run_dir_of
            from humanoid_push_envs.apps.evaluate import main as eval_main

            run = run_dir_of(args.run)
            cfg = load_config(run / CONFIG_FILE)
            # Training-time push schedule and episode length are the protocol's to set.
            # (and the info level: the protocol reads the full privileged info).
            kwargs = {k: v for k, v in cfg.env.kwargs.items() if k not in ("push", "episode_length_s", "info_level")}
            base = ["--policy", str(args.run), "--env", cfg.env.id, "--env-kwargs", json.dumps(kwargs)]
            return eval_main(base + rest)
    except ConfigError as err:
        print(f"hpe-agents: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        where = getattr(args, "out", None) or getattr(args, "run", None)
        print(f"hpe-agents: interrupted; the model and normalization so far are saved in {where}: continue with "
              f"hpe-agents resume {where} --timesteps N", file=sys.stderr)
        return 130
    per = f" ({m['agent_steps_per_s']:.0f} agent steps/s, {m['period']} env steps each)" if m.get("period", 1) > 1 \
        else ""
    print(f"{m['steps_this_run']} steps in {m['wall_time_s']:.1f} s: {m['env_steps_per_s']:.0f} env steps/s{per} "
          f"with {m['n_envs']} envs")
    return 0


if __name__ == "__main__":
    sys.exit(main())
