"""Command line for walking: the gait table and the plot of one (pushed) walk.

    hpe-walk table [--policy hpe_baselines.walking.policy:prmpc_walk] [--models thesis72 primus]
                   [--commands 0.2 0.4 0.6] [--seeds 0 1 2] [--duration 20] [--window 10] [--workers 2] [--out DIR]
    hpe-walk plot [--model thesis72] [--command 0.4] [--seed 0] [--duration 8] [--push 30 --direction 90
                  --gait-phase left:0.5 --push-time 3] [--out DIR]

``table`` walks each (model, command, seed) with :func:`humanoid_push_envs.evaluation.walking.run_walk` and prints
whether it fell, the mean speed over the last ``--window`` seconds, step length and width (mean ± std) and the
episode return; ``walks.json`` in ``--out``. ``plot`` walks once (pushed, if asked; phase-locked to the env's
gait clock) and writes ``walk.png``: COM, COP, capture point and the footholds against time (x and y) and from
above, with the push marked.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

from humanoid_push_envs.core.errors import ConfigError

DEFAULT_POLICY = "hpe_baselines.walking.policy:prmpc_walk"


def _walk(args: tuple) -> dict:
    from humanoid_push_envs.evaluation.walking import run_walk

    policy, model, command, seed, duration, window = args
    return run_walk(policy, model, command, seed, duration, window).as_dict()


def _fmt(v, spec: str = ".3f") -> str:
    return "–" if v is None else format(v, spec)


def table(policy: str, models, commands, seeds, duration: float, window: float, workers: int | None,
          backend: str | None = None) -> list[dict]:
    """Every walk's record (as dicts), in (model, command, seed) order."""
    from humanoid_push_envs.evaluation.backends import make_backend

    items = {f"{m}|{c}|{s}": (policy, m, float(c), int(s), duration, window) for m in models for c in commands
             for s in seeds}
    out: dict[str, dict] = {}
    b = make_backend(backend, workers)
    try:
        b.run(_walk, items, lambda key, rec: out.__setitem__(key, rec))
    finally:
        b.close()
    return [out[k] for k in items]


def markdown(records: list[dict]) -> str:
    rows = ["| model | command (m/s) | seed | fell | mean speed (m/s) | step length (m) | step width (m) | return |",
            "|---|---|---|---|---|---|---|---|"]
    for r in records:
        rows.append(f"| {r['model']} | {r['command']:.2f} | {r['seed']} | {r['reason'] or 'no'} | "
                    f"{_fmt(r['mean_speed'])} | {_fmt(r['step_length'])} ± {_fmt(r['step_length_std'])} | "
                    f"{_fmt(r['step_width'])} ± {_fmt(r['step_width_std'])} | {r['ret']:.0f} |")
    return "\n".join(rows)


def plot(policy: str, model: str, command: float, seed: int, duration: float, push: dict | None, out: Path) -> dict:
    """One walk with its trajectories recorded; writes ``walk.png`` in ``out``; returns the record."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from humanoid_push_envs.evaluation.walking import run_walk

    log: dict[str, list] = {k: [] for k in ("t", "com", "cop", "xi", "feet", "contact", "push")}

    def observer(env, info, pol):
        log["t"].append(info["time"])
        log["com"].append(info["com_pos"][:2].copy())
        log["cop"].append(info["cop"].copy())
        log["xi"].append(info["capture_point"].copy())
        log["feet"].append(info["foot_pos"][:, :2].copy())
        log["contact"].append(np.array(info["gait"]["contact"]))
        log["push"].append(bool(info["push"]["active"]))

    rec = run_walk(policy, model, command, seed, duration, min(duration / 2, 10.0), push=push, observer=observer)
    t, com, cop, xi = (np.array(log[k]) for k in ("t", "com", "cop", "xi"))
    feet, contact, pushed = np.array(log["feet"]), np.array(log["contact"]), np.array(log["push"])
    fig, axes = plt.subplots(3, 1, figsize=(9, 11))
    for ax, i, name in ((axes[0], 0, "x"), (axes[1], 1, "y")):
        ax.plot(t, com[:, i], label="COM")
        ax.plot(t, cop[:, i], lw=0.7, label="COP")
        ax.plot(t, xi[:, i], "--", lw=0.8, label="capture point")
        for j, (side, color) in enumerate((("left", "tab:green"), ("right", "tab:red"))):
            f = np.where(contact[:, j], feet[:, j, i], np.nan)
            ax.plot(t, f, color=color, lw=3, alpha=0.5, label=f"{side} foot (in contact)")
        if pushed.any():
            ax.axvspan(t[pushed][0], t[pushed][-1], color="k", alpha=0.15, label="push")
        ax.set_xlabel("t (s)")
        ax.set_ylabel(f"{name} (m)")
    axes[0].legend(fontsize=7, ncol=3)
    top = axes[2]
    top.plot(com[:, 0], com[:, 1], label="COM")
    top.plot(cop[:, 0], cop[:, 1], lw=0.5, label="COP")
    for j, color in enumerate(("tab:green", "tab:red")):
        f = feet[contact[:, j], j]
        top.plot(f[:, 0], f[:, 1], "s", color=color, ms=3, alpha=0.4)
    if pushed.any():
        top.plot(*com[pushed].T, "k", lw=3, label="pushed")
    top.set_aspect("equal")
    top.set_xlabel("x (m)")
    top.set_ylabel("y (m)")
    top.legend(fontsize=7)
    fig.suptitle(f"{policy} on {model}, command {command} m/s, seed {seed}")
    fig.tight_layout()
    out.mkdir(parents=True, exist_ok=True)
    fig.savefig(out / "walk.png", dpi=110)
    plt.close(fig)
    return rec.as_dict()


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="hpe-walk", description=__doc__.split("\n")[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    t = sub.add_parser("table", help="walk at several commands, models and seeds")
    t.add_argument("--policy", default=DEFAULT_POLICY)
    t.add_argument("--models", nargs="+", default=["thesis72"])
    t.add_argument("--commands", type=float, nargs="+", default=[0.2, 0.4, 0.6])
    t.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    t.add_argument("--duration", type=float, default=20.0)
    t.add_argument("--window", type=float, default=10.0)
    t.add_argument("--workers", type=int, default=None)
    t.add_argument("--backend", default=None, choices=("serial", "process", "ray"))
    t.add_argument("--out", type=Path, default=None)
    q = sub.add_parser("plot", help="plot one (pushed) walk")
    q.add_argument("--policy", default=DEFAULT_POLICY)
    q.add_argument("--model", default="thesis72")
    q.add_argument("--command", type=float, default=0.4)
    q.add_argument("--seed", type=int, default=0)
    q.add_argument("--duration", type=float, default=8.0)
    q.add_argument("--push", type=float, default=None, help="impulse (N·s); none: an unpushed walk")
    q.add_argument("--direction", type=float, default=90.0, help="degrees, 0 forward, 90 left")
    q.add_argument("--gait-phase", default="left:0.5", help="support:fraction of the env's gait clock")
    q.add_argument("--push-time", type=float, default=3.0, help="the push comes at the first such phase after this")
    q.add_argument("--out", type=Path, default=Path("runs/walk"))
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        if args.cmd == "table":
            recs = table(args.policy, args.models, args.commands, args.seeds, args.duration, args.window,
                         args.workers, args.backend)
            print(markdown(recs))
            if args.out is not None:
                args.out.mkdir(parents=True, exist_ok=True)
                (args.out / "walks.json").write_text(json.dumps({"policy": args.policy, "records": recs}, indent=1))
                print(f"wrote {args.out / 'walks.json'}")
            return 0 if not any(r["fell"] for r in recs) else 1
        push: dict[str, Any] | None = None
        if args.push is not None:
            push = {"impulse_range": (args.push, args.push), "direction_deg": args.direction, "max_pushes": 1,
                    "first_time": args.push_time, "gait_phase": args.gait_phase}
        rec = plot(args.policy, args.model, args.command, args.seed, args.duration, push, args.out)
        print(markdown([rec]))
        print(f"pushes: {rec['pushes']}")
        print(f"wrote {args.out / 'walk.png'}")
        return 0
    except (ConfigError, ValueError) as e:
        print(f"hpe-walk: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
