"""Comparing evaluation runs: a Markdown table, overlaid success curves, and the recovery envelope (a polar plot
of the maximum recoverable impulse by push direction) for any number of runs on one set of axes."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from humanoid_push_envs.evaluation.results import EvaluationResult, save_success_figure


def _names(results: list[EvaluationResult], names: list[str] | None) -> list[str]:
    if names is not None and len(names) != len(results):
        raise ValueError(f"{len(names)} names for {len(results)} runs")
    return list(names) if names is not None else [r.policy for r in results]


def compare_table(results: list[EvaluationResult], names: list[str] | None = None,
                  at_impulses: tuple[float, ...] = ()) -> str:
    """Markdown: per direction, each run's maximum impulse (N·s) and Δv (m/s), and its success rate at
    ``at_impulses`` (from its grid or bisection trials; "—" where it ran none)."""
    names = _names(results, names)
    directions = sorted({d for r in results for d in r.maxima})
    head = ["direction (deg)", *[f"{n}: max J (N·s) / Δv (m/s)" for n in names]]
    head += [f"{n}: success at {j:g} N·s" for j in at_impulses for n in names]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for d in directions:
        cells = [f"{d:g}"]
        for r in results:
            m = r.maxima.get(d)
            cells.append("—" if m is None else f"{m['impulse']:.2f} / {m['delta_v']:.3f}")
        for j in at_impulses:
            for r in results:
                try:
                    cells.append(f"{r.success_rate(j, d):.2f}")
                except KeyError:
                    cells.append("—")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_envelope(results: list[EvaluationResult], path: str | Path, names: list[str] | None = None) -> Path:
    """The recovery envelope: maximum recoverable impulse (N·s, radius) against push direction (0° forward,
    90° to the left, counter-clockwise), one closed curve per run."""
    plt = _plt()
    names = _names(results, names)
    fig = plt.figure(figsize=(5.5, 5.5))
    ax = fig.add_subplot(projection="polar")
    for r, name in zip(results, names):
        ds = sorted(r.maxima)
        if not ds:
            continue
        th = np.radians(ds + [ds[0]])
        rad = [r.maxima[d]["impulse"] for d in ds] + [r.maxima[ds[0]]["impulse"]]
        ax.plot(th, rad, "o-", label=name)
    ax.set_theta_zero_location("N")  # forward up, left to the left: the robot seen from above
    ax.set_theta_direction(1)
    ax.set_title("maximum recoverable impulse (N·s) by push direction", fontsize=10)
    ax.legend(fontsize=8, loc="lower left", bbox_to_anchor=(-0.1, -0.12))
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def plot_curves(results: list[EvaluationResult], out_dir: str | Path, names: list[str] | None = None) -> list[Path]:
    """Per direction, every run's success-rate-vs-impulse curve (grid and bisection trials) on one figure."""
    plt = _plt()
    names = _names(results, names)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    for d in sorted({d for r in results for d in r.directions}):
        fig, ax = plt.subplots(figsize=(6, 3.5))
        for r, name in zip(results, names):
            recs = [x for x in r.records + r.bisection_records if x.direction_deg == d]
            js = sorted({x.target_impulse for x in recs})
            if js:
                rates = [np.mean([x.success for x in recs if x.target_impulse == j]) for j in js]
                ax.plot(js, rates, "o-", ms=3, label=name)
        path = out_dir / f"compare_{int(round(d)) % 360:03d}deg.png"
        paths.append(save_success_figure(fig, ax, f"push {d:g}°", path))
    return paths

