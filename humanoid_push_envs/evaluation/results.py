"""The results object of a sweep: per-trial records, success curves and maxima; JSON round trip; table; plot."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from humanoid_push_envs.evaluation.protocol import PushScenario, SuccessRule, TrialRecord

FORMAT_VERSION = 1


def save_success_figure(fig, ax, title: str, path: Path) -> Path:
    """Label a success-rate-vs-impulse axes (legend only when something is labelled), save at 100 dpi, close."""
    import matplotlib.pyplot as plt

    ax.set_xlabel("impulse (N·s)")
    ax.set_ylabel("success rate")
    ax.set_ylim(-0.05, 1.05)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


@dataclass
class EvaluationResult:
    policy: str
    scenario: dict
    rule: dict
    mass: float  # kg
    impulses: list[float]
    directions: list[float]
    seeds: list[int]
    records: list[TrialRecord] = field(repr=False)  # the grid trials
    bisection_records: list[TrialRecord] = field(repr=False)
    maxima: dict[float, dict]  # direction -> {"impulse", "delta_v", "first_failure", "censored", ...}
    resolution: float
    bisect_success: float
    adapter: str | None = None  # the action adapter the policy ran through ("hydraulic"), if any

    @classmethod
    def build(cls, policy, scenario: PushScenario, rule: SuccessRule, impulses, directions, seeds, grid,
              bisection, maxima, resolution, bisect_success, adapter: str | None = None) -> EvaluationResult:
        import gymnasium as gym

        env = gym.make(scenario.env_id, **scenario.env_kwargs)
        u: Any = env.unwrapped
        mass = float(u.total_mass)
        env.close()
        for m in maxima.values():
            m["delta_v"] = m["impulse"] / mass
        return cls(policy, scenario.as_dict(), vars(rule).copy(), mass, list(impulses), list(directions),
                   list(seeds), list(grid), list(bisection), dict(maxima), resolution, bisect_success, adapter)

    # --- views --------------------------------------------------------------------------------------
    @property
    def trials(self) -> list[TrialRecord]:
        """Every trial, grid first then bisection, in run order: ``trials[k]`` is trial k of ``hpe-eval replay``."""
        return self.records + self.bisection_records

    def curve(self, direction: float) -> list[tuple[float, float]]:
        """(impulse, success rate) over the grid for one direction."""
        out = []
        for j in self.impulses:
            recs = [r for r in self.records if r.direction_deg == direction and r.target_impulse == j]
            if recs:
                out.append((j, sum(r.success for r in recs) / len(recs)))
        return out

    def success_rate(self, impulse: float, direction: float | None = None) -> float:
        recs = [r for r in self.records + self.bisection_records if r.target_impulse == impulse
                and (direction is None or r.direction_deg == direction)]
        if not recs:
            raise KeyError(f"no trials at {impulse} N·s" + ("" if direction is None else f", {direction}°"))
        return sum(r.success for r in recs) / len(recs)

    def table(self) -> str:
        via = f" (through the {self.adapter} adapter)" if self.adapter else ""
        lines = [f"policy {self.policy}{via} on {self.scenario['env_id']} ({self.mass:.1f} kg), seeds {self.seeds}",
                 "| direction (deg) | max impulse (N·s) | Δv (m/s) | note |", "|---|---|---|---|"]
        for d in self.directions:
            m = self.maxima.get(d)
            if m is None:
                continue
            note = "falls without a push" if m.get("fails_without_push") else (
                "at the search limit" if m.get("censored") else f"±{self.resolution:g} N·s")
            lines.append(f"| {d:g} | {m['impulse']:.2f} | {m['delta_v']:.3f} | {note} |")
        if self.impulses:
            lines += ["", "success rate by impulse (N·s):",
                      "| direction | " + " | ".join(f"{j:g}" for j in self.impulses) + " |",
                      "|---|" + "---|" * len(self.impulses)]
            for d in self.directions:
                rates = dict(self.curve(d))
                lines.append(f"| {d:g} | " + " | ".join(f"{rates.get(j, float('nan')):.2f}" for j in self.impulses)
                             + " |")
        return "\n".join(lines)

    # --- persistence ----------------------------------------------------------------------------------
    def to_dict(self) -> dict:
        return {"format_version": FORMAT_VERSION, "policy": self.policy, "scenario": self.scenario,
                "rule": self.rule, "mass": self.mass, "impulses": self.impulses, "directions": self.directions,
                "seeds": self.seeds, "records": [r.as_dict() for r in self.records],
                "bisection_records": [r.as_dict() for r in self.bisection_records],
                "maxima": {str(d): m for d, m in self.maxima.items()}, "resolution": self.resolution,
                "bisect_success": self.bisect_success, "adapter": self.adapter}

    def save(self, path: str | Path) -> Path:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(self.to_dict(), indent=1))
        return path

    @classmethod
    def load(cls, path: str | Path) -> EvaluationResult:
        d = json.loads(Path(path).read_text())
        if d.get("format_version") != FORMAT_VERSION:
            raise ValueError(f"{path}: unsupported results format {d.get('format_version')!r}")
        # Fields added after a file was written take their defaults (the protocol those runs used).
        scenario = {"gait_phase": None, **d["scenario"]}
        if scenario.get("point") is not None:
            scenario["point"] = tuple(scenario["point"])
        rule = {"criterion": "rest", **d["rule"]}
        return cls(d["policy"], scenario, rule, d["mass"], d["impulses"], d["directions"], d["seeds"],
                   [TrialRecord(**r) for r in d["records"]], [TrialRecord(**r) for r in d["bisection_records"]],
                   {float(k): v for k, v in d["maxima"].items()}, d["resolution"], d["bisect_success"],
                   d.get("adapter"))

    def plot(self, out_dir: str | Path) -> list[Path]:
        """One success-rate-vs-impulse figure per direction (grid points, and the bisected maximum), and the
        recovery envelope (``recovery_envelope.png``, the maxima by direction) when there are maxima."""
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        out_dir = Path(out_dir)
        out_dir.mkdir(parents=True, exist_ok=True)
        paths = []
        for d in self.directions:
            fig, ax = plt.subplots(figsize=(6, 3.5))
            c = self.curve(d)
            if c:
                js, rates = zip(*c)
                ax.plot(js, rates, "o-", label="grid")
            m = self.maxima.get(d)
            if m is not None and not m.get("fails_without_push"):
                ax.axvline(m["impulse"], color="tab:red", ls="--", label=f"max {m['impulse']:.1f} N·s")
            paths.append(save_success_figure(fig, ax, f"{self.policy} on {self.scenario['env_id']}, push {d:g}°",
                                             out_dir / f"success_vs_impulse_{int(round(d)):03d}deg.png"))
        if self.maxima:
            from humanoid_push_envs.evaluation.compare import plot_envelope

            paths.append(plot_envelope([self], out_dir / "recovery_envelope.png"))
        return paths

    def __eq__(self, other) -> bool:
        return isinstance(other, EvaluationResult) and self.to_dict() == other.to_dict()

    def grid_array(self) -> np.ndarray:
        """Success (0/1) indexed [impulse, direction, seed] for the grid trials."""
        out = np.zeros((len(self.impulses), len(self.directions), len(self.seeds)))
        for r in self.records:
            out[self.impulses.index(r.target_impulse), self.directions.index(r.direction_deg),
                self.seeds.index(r.seed)] = r.success
        return out
