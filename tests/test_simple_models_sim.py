"""The analytic stability regions predict fall / no fall of closed-loop simulations (Figs. 3.5-3.9)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from hpe_baselines.simple_models.controllers import FlywheelMPC
from hpe_baselines.simple_models.regions import cmp_stable, cop_stable
from hpe_baselines.simple_models.simulate import (
    agreement,
    flywheel_bang_bang_falls,
    flywheel_mpc_falls,
    pendulum_pd_falls,
)
from humanoid_push_envs.apps.simple_models import main as cli_main
from humanoid_push_envs.models import simple_params

p = simple_params("thesis72")


def _grid(n_x, n_v):
    xs, vs = np.linspace(-0.15, 0.15, n_x), np.linspace(-1.0, 1.0, n_v)
    return xs, vs, *np.meshgrid(xs, vs)


def test_nonlinear_pendulum_with_saturated_pd_ankle_matches_cop_region():
    xs, vs, X, V = _grid(17, 17)
    fell = np.array([[pendulum_pd_falls(p, x, v, dt=1e-3) for x in xs] for v in vs])
    assert agreement(cop_stable(p, X, V), fell) >= 0.97
    assert fell.any() and (~fell).any()


def test_bang_bang_flywheel_matches_corrected_cmp_region_and_refutes_printed_one():
    xs, vs, X, V = _grid(21, 21)
    fell = np.array([[flywheel_bang_bang_falls(p, x, v) for x in xs] for v in vs])
    assert agreement(cmp_stable(p, X, V), fell) >= 0.97
    # Beyond COP balancing: some states recover only thanks to the flywheel.
    assert np.any(~fell & ~cop_stable(p, X, V))
    # The margin of Eq. (3.26) as printed predicts recovery where the simulation falls.
    assert agreement(cmp_stable(p, X, V, form="thesis"), fell) < 0.95
    # From rest: the corrected bound 0.3582 m/s separates recovery from falling.
    assert not flywheel_bang_bang_falls(p, 0.0, 0.355) and flywheel_bang_bang_falls(p, 0.0, 0.365)


def test_receding_horizon_optimal_control_matches_cmp_region():
    xs, vs, X, V = _grid(9, 11)
    mpc = FlywheelMPC(p)
    fell = np.array([[flywheel_mpc_falls(p, x, v, duration=2.5, mpc=mpc) for x in xs] for v in vs])
    assert agreement(cmp_stable(p, X, V), fell) >= 0.97
    assert mpc.last_status.value == "solved"


def test_mpc_does_not_use_the_flywheel_for_small_pushes():
    """Fig. 3.9: for a small perturbation the optimal controller barely moves the flywheel."""
    _, small = flywheel_mpc_falls(p, 0.0, 0.1, duration=1.0, record=True)
    _, large = flywheel_mpc_falls(p, 0.0, 0.34, duration=1.0, record=True)
    assert np.abs(small[:, 2]).max() < 0.2 * np.abs(large[:, 2]).max()
    assert np.abs(large[:, 2]).max() <= p.theta_max + 1e-6


def test_limits_cli_table_and_json(tmp_path, capsys):
    out = tmp_path / "limits.json"
    assert cli_main(["limits", "--json", str(out)]) == 0
    text = capsys.readouterr().out
    assert "| ankle |" in text and "22.55" in text
    rows = json.loads(out.read_text())["rows"]
    by = {(r["strategy"], r["source"].split(",")[0]): r for r in rows}
    assert by[("ankle", "Eq. 3.15")]["impulse"] == pytest.approx(22.55, abs=0.01)
    sim = [r for r in rows if "simulated" in r["source"]][0]
    corrected = [r for r in rows if "corrected" in r["source"]][0]
    assert sim["delta_v"] == pytest.approx(corrected["delta_v"], abs=0.005)


def test_plots_cli_writes_the_six_figures(tmp_path):
    assert cli_main(["plots", "--out", str(tmp_path)]) == 0
    names = sorted(f.name for f in tmp_path.iterdir())
    assert names == sorted(f"fig3_{n}.png" for n in (4, 6, 8, 13, 16, 17))
    assert all(f.stat().st_size > 10_000 for f in tmp_path.iterdir())
