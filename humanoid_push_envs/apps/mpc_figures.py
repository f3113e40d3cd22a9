"""Figures of thesis ch. 4 from :mod:`hpe_baselines.mpc.examples`, and the ``hpe-mpc`` command line.

    hpe-mpc figures --out runs/ch4      # Figs. 4.4, 4.5, 4.9, 4.11, 4.12, 4.13, 4.16 (+ JSON of the numbers)
    hpe-mpc table                       # Table 4.1's model column, 1- and 2-step, both replanning modes
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from hpe_baselines.mpc import examples as ex
from hpe_baselines.mpc.config import PRMPCConfig
from hpe_baselines.mpc.controller import PRMPC, lipm_state
from hpe_baselines.simple_models.plots import _plt, _regions

_COLORS = {"NS": "tab:green", "LS1": "tab:blue", "RS1": "tab:orange", "LS2": "tab:purple", "RS2": "tab:red"}


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    _plt().close(fig)
    return path


def _plan_axes(plan, title: str, path: Path, extra=None) -> Path:
    plt = _plt()
    fig, axs = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    for i, (ax, name) in enumerate(zip(axs, "XY")):
        ax.plot(plan.t, plan.com[:, i], label="COM")
        ax.plot(plan.t, plan.cop[:, i], label="COP")
        for t, p in zip(plan.touchdown_times, plan.footsteps):
            ax.plot([t], [p[i]], "ks", label="footstep")
        if extra is not None:
            extra(ax, i)
        ax.set_ylabel(f"{name} (m)")
        ax.grid(alpha=0.3)
    axs[0].legend(fontsize=8)
    axs[0].set_title(title)
    axs[1].set_xlabel("t (s)")
    return _save(fig, path)


def strategy_figure(skewed: bool, path: Path) -> Path:
    xs, xds, names = ex.strategy_map(skewed)
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 5))
    _regions(ax, ex.THESIS72, xlim=(xs[0], xs[-1]))
    for name, color in _COLORS.items():
        ii, jj = np.nonzero(names == name)
        ax.scatter(xs[jj], xds[ii], s=12, color=color, label=name)
    ax.set_ylim(xds[0], xds[-1])
    ax.legend(fontsize=8, loc="upper right")
    ax.set_title(f"Multi-Strategy PR-MPC, {'5 cm skewed' if skewed else 'parallel'} feet "
                 f"(Fig. {'4.11' if skewed else '4.9'})")
    return _save(fig, path)


def write_all(out: Path) -> list[Path]:
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    plan = PRMPC(PRMPCConfig(n_steps=1, horizon_steps=15, dt=0.1, phase_resolution=0.005, step_time=0.4,
                             shift_time=0.1)).plan(lipm_state([0, 0], [0.4, 0.1], [0, 0]), ex.LEFT, ex.RIGHT)
    paths.append(_plan_axes(plan, "PR-MPC example trajectory (Fig. 4.4)", out / "fig_4_4.png"))
    paths.append(strategy_figure(False, out / "fig_4_9.png"))
    paths.append(strategy_figure(True, out / "fig_4_11.png"))
    p12, w = ex.fig_4_12()
    paths.append(_plan_axes(p12, "Perturbed PR-MPC, sinusoidal side force (Fig. 4.12)", out / "fig_4_12.png",
                            extra=lambda ax, i: i == 1 and ax.plot(p12.t[1:], w[:, 1] / ex.THESIS72.omega ** 2, "--",
                                                                   label="a/ω²")))
    plain, pert = ex.fig_4_13()
    paths.append(_plan_axes(pert, f"constant side force: step to y = {pert.footsteps[0, 1]:.2f} m "
                                  f"(in place: {plain.footsteps[0, 1]:.2f} m) (Fig. 4.13)", out / "fig_4_13.png"))
    v, f, d = ex.fig_4_16()
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 4))
    for fi, di in zip(f, d):
        ax.plot(v, di, label=f"F = {fi:g} N")
    ax.set_xlabel("initial forward velocity (m/s)")
    ax.set_ylabel("forward step distance (m)")
    ax.set_title("One-step PR-MPC on the LIPM + constant force (Fig. 4.16)")
    ax.legend()
    ax.grid(alpha=0.3)
    paths.append(_save(fig, out / "fig_4_16.png"))
    f45 = ex.fig_4_5()
    fig, ax = plt.subplots(figsize=(6, 4))
    labels = list(f45)
    for k, rp in enumerate(("touchdown", "every_tick")):
        ax.bar(np.arange(len(labels)) + 0.4 * k, [f45[lab][rp] for lab in labels], 0.4, label=rp)
    ax.set_xticks(np.arange(len(labels)) + 0.2, labels)
    ax.set_ylabel("max push force over 0.1 s (N)")
    ax.set_title("Re-optimizing at touchdown vs continuously (Fig. 4.5)")
    ax.legend()
    paths.append(_save(fig, out / "fig_4_5.png"))
    numbers = {"fig_4_5_max_force_N": f45, "fig_4_13_step_y": {"plain": float(plain.footsteps[0, 1]),
                                                               "perturbed": float(pert.footsteps[0, 1])}}
    (out / "ch4_numbers.json").write_text(json.dumps(numbers, indent=2))
    paths.append(out / "ch4_numbers.json")
    return paths


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="hpe-mpc", description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    sub.add_parser("figures").add_argument("--out", type=Path, default=Path("runs/ch4"))
    sub.add_parser("table")
    args = ap.parse_args(argv)
    if args.cmd == "figures":
        for p in write_all(args.out):
            print(f"wrote {p}")
        return 0
    rows = ex.table_4_1()
    print("| strategy | thesis model (N·s) | every_tick (N·s) | touchdown (N·s) |")
    print("|---|---|---|---|")
    for name, ref in (("1-step", 39), ("2-step", 42)):
        print(f"| {name} | {ref} | {rows[name]['every_tick']} | {rows[name]['touchdown']} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
