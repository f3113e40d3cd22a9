"""Phase-plane figures like thesis Figs. 3.4, 3.6, 3.8, 3.13, 3.16 and 3.17 (matplotlib, written to files)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from hpe_baselines.simple_models.controllers import FlywheelMPC
from hpe_baselines.simple_models.regions import cmp_margin
from hpe_baselines.simple_models.simulate import flywheel_bang_bang_falls, flywheel_mpc_falls
from hpe_baselines.simple_models.stepping import capture_step, hofmann_step, lipm_trajectory
from humanoid_push_envs.models.simple import SimpleModelParams


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _finish(fig, path: Path, *, grid=None, legend=None) -> None:
    """Grid/legend on the given axes, tight layout, save at 110 dpi, close (the end of every figure here)."""
    if grid is not None:
        grid.grid(alpha=0.3)
    if legend is not None:
        legend.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    _plt().close(fig)


def _regions(ax, p: SimpleModelParams, xlim=(-0.3, 0.3), with_cmp: bool = False):
    w = p.omega
    x = np.linspace(xlim[0], xlim[1], 2)
    m = cmp_margin(p)
    if with_cmp:
        ax.fill_between(x, (p.foot_back - m - x) * w, (p.foot_front + m - x) * w, color="tab:blue", alpha=0.2,
                        label="CMP balancing (3.26, corrected)")
    ax.fill_between(x, (p.foot_back - x) * w, (p.foot_front - x) * w, color="tab:green", alpha=0.3,
                    label="COP balancing (3.15)")
    ax.set_xlim(*xlim)
    ax.set_ylim(-1.2, 1.2)
    ax.set_xlabel("COM x (m)")
    ax.set_ylabel("COM ẋ (m/s)")
    ax.grid(alpha=0.3)


def fig_3_4(p: SimpleModelParams, path: Path) -> None:
    """Open-loop trajectories after impulses, saturated ankle torque (COP at the toe)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 5))
    _regions(ax, p)
    t = np.linspace(0, 1.5, 300)
    for v0 in np.linspace(0.1, 0.6, 6):
        x, xd = lipm_trajectory(p.omega, 0.0, v0, p.foot_front, t)
        keep = (x < 0.3) & (x > -0.3) & (xd > -0.05)
        ax.plot(x[keep], xd[keep], color="tab:red" if v0 > p.foot_front * p.omega else "k", lw=1)
    ax.set_title("Fig. 3.4: COP balancing, impulses from rest")
    ax.legend(loc="lower left", fontsize=8)
    _finish(fig, path)


def _flywheel_fig(p, path: Path, title: str, rollout):
    plt = _plt()
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11, 4.5))
    _regions(ax, p, with_cmp=True)
    for v0 in (0.2, 0.33, 0.355, 0.45):
        fell, tr = rollout(v0)
        ax.plot(tr[:, 1], tr[:, 3], color="tab:red" if fell else "k", lw=1)
        ax2.plot(tr[:, 0], tr[:, 2], label=f"ẋ0 = {v0:g} m/s" + (" (falls)" if fell else ""))
    ax2.axhline(p.theta_max, ls="--", color="grey")
    ax2.set_xlabel("time (s)")
    ax2.set_ylabel("flywheel θ (rad)")
    ax2.legend(fontsize=8)
    ax2.grid(alpha=0.3)
    ax.set_title(title)
    ax.legend(loc="lower left", fontsize=8)
    _finish(fig, path)


def fig_3_6(p: SimpleModelParams, path: Path) -> None:
    """Bang-bang flywheel control (Figs. 3.6-3.7)."""
    _flywheel_fig(p, path, "Fig. 3.6: bang-bang CMP balancing",
                  lambda v: flywheel_bang_bang_falls(p, 0.0, v, duration=2.0, record=True))


def fig_3_8(p: SimpleModelParams, path: Path) -> None:
    """Receding-horizon optimal control (Figs. 3.8-3.9)."""
    mpc = FlywheelMPC(p)
    _flywheel_fig(p, path, "Fig. 3.8: optimal control (3.27-3.28)",
                  lambda v: flywheel_mpc_falls(p, 0.0, v, duration=2.0, record=True, mpc=mpc))


def fig_3_13(p: SimpleModelParams, path: Path) -> None:
    """LIPM capture-step trajectories in x-y for increasing forward pushes (world frame: the left foot, at
    y = +W/2, is the stance foot; the COM starts between the feet)."""
    from scipy.optimize import brentq

    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 5))
    w, half = p.omega, p.stance_width / 2
    for v0 in (0.4, 0.55, 0.7):
        s = capture_step(p, 0.0, v0, 0.0, 0.0, y_p=half)
        t = np.linspace(0, s.time, 100)
        x, _ = lipm_trajectory(w, 0.0, v0, p.foot_front, t)
        y, _ = lipm_trajectory(w, 0.0, 0.0, half, t)
        ax.plot(y, x, "b")
        # Return phase on the new foot until the lateral speed vanishes (Eq. 3.34: the COM stops W/2 away).
        t_stop = brentq(lambda tt, s=s: float(lipm_trajectory(w, s.y2, s.yd2, s.y_step, tt)[1]), 0.0, 5.0)
        t2 = np.linspace(0, t_stop, 100)
        x3, _ = lipm_trajectory(w, s.x2, s.xd2, s.x_step, t2)
        y3, _ = lipm_trajectory(w, s.y2, s.yd2, s.y_step, t2)
        ax.plot(y3, x3, "r")
        ax.plot([s.y_step], [s.x_step], "ks", ms=5)
    ax.plot([half, -half], [0, 0], "ks", ms=5, label="feet")
    ax.set_xlabel("y (m)")
    ax.set_ylabel("x (m)")
    ax.set_title("Fig. 3.13: LIPM stepping (blue capture step, red return)")
    ax.axis("equal")
    _finish(fig, path, grid=ax)


def fig_3_16(p: SimpleModelParams, path: Path) -> None:
    """Step transitions in the phase plane (velocities scaled by √z, as in the thesis)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 5))
    L = p.com_height
    for v0 in (0.4, 0.6, 0.8, 1.0):
        s = hofmann_step(p, v0)
        th = np.linspace(0, s.theta, 100)
        td = np.sqrt((v0 / L) ** 2 + 2 * p.gravity / L * (1 - np.cos(th)))
        ax.plot(L * np.sin(th), L * np.cos(th) * td / np.sqrt(L), "k")
        x_after = -L * np.sin(s.theta)
        z_after = L * np.cos(s.theta)
        ax.plot([L * np.sin(s.theta), x_after], [s.v_before / np.sqrt(z_after), s.v_after / np.sqrt(z_after)], ":",
                color="tab:blue")
    x = np.linspace(-0.5, 0.5, 2)
    ax.plot(x, -x * np.sqrt(p.gravity), "k--", label="v⁺ + x ω = 0 (3.38)")
    ax.set_xlabel("COM x relative to the stance foot (m)")
    ax.set_ylabel("ẋ / √z")
    ax.set_title("Fig. 3.16: Hofmann step transitions")
    _finish(fig, path, grid=ax, legend=ax)


def fig_3_17(p: SimpleModelParams, path: Path) -> None:
    """Optimal step distance against initial speed, with the range of stable steps as error bars."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    v = np.linspace(0.1, 1.5, 15)
    steps = [hofmann_step(p, x) for x in v]
    d = np.array([s.distance for s in steps])
    lo = np.array([s.stable_range[0] for s in steps])
    hi = np.array([s.stable_range[1] for s in steps])
    ax.errorbar(v, d, yerr=[d - lo, hi - d], fmt="o", capsize=3)
    w = p.omega
    ax.axvspan(0, p.foot_front * w, color="tab:green", alpha=0.2, label="ankle")
    ax.axvspan(p.foot_front * w, (p.foot_front + cmp_margin(p)) * w, color="tab:blue", alpha=0.2, label="hip")
    ax.axvspan((p.foot_front + cmp_margin(p)) * w, v[-1], color="tab:orange", alpha=0.15, label="step")
    ax.set_xlabel("initial COM speed (m/s)")
    ax.set_ylabel("step distance (m)")
    ax.set_title("Fig. 3.17: optimal step distance (Hofmann)")
    _finish(fig, path, grid=ax, legend=ax)


FIGURES = {"fig3_4": fig_3_4, "fig3_6": fig_3_6, "fig3_8": fig_3_8, "fig3_13": fig_3_13, "fig3_16": fig_3_16,
           "fig3_17": fig_3_17}


def write_all(p: SimpleModelParams, out: Path) -> list[Path]:
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, fn in FIGURES.items():
        path = out / f"{name}.png"
        fn(p, path)
        paths.append(path)
    return paths
