"""PR-MPC against the thesis's examples: Figs. 4.9, 4.11, 4.12, 4.13, 4.16 and Table 4.1 (closed loop)."""

import numpy as np
import pytest

from hpe_baselines.mpc import PRMPCConfig
from hpe_baselines.mpc import examples as ex
from hpe_baselines.mpc.simulate import max_impulse, simulate_push
from humanoid_push_envs.models.simple import simple_params

THESIS72 = simple_params("thesis72")


W = THESIS72.omega


def test_fig_4_9_no_step_region_inside_the_ankle_region():
    xs, xds, names = ex.strategy_map(False, np.linspace(-0.15, 0.15, 7), np.linspace(-0.9, 0.9, 13))
    X, XD = np.meshgrid(xs, xds)
    xi = X + XD / W
    ns = names == "NS"
    analytic = np.abs(xi) < THESIS72.foot_front
    assert ns.any()
    assert np.all(np.abs(xi[ns]) <= THESIS72.foot_front)  # never stands where the LIPM cannot
    assert ns.sum() >= 0.3 * analytic.sum()  # conservative, but not degenerate (measured: 13 of 32 cells)
    one = np.isin(names, ["LS1", "RS1"])
    assert (one & analytic).any() and (one & ~analytic).any()  # the one-step band overlaps the boundary
    far = np.abs(xi) > 0.35
    assert np.all(np.isin(names[far], ["LS2", "RS2"]))  # big pushes take two steps


def test_fig_4_11_skewed_feet_flip_the_first_stance_foot():
    xs, xds, names = ex.strategy_map(True, np.linspace(-0.1, 0.1, 5), np.linspace(-0.9, 0.9, 10))
    X, XD = np.meshgrid(xs, xds)
    xi = X + XD / W
    fwd, back = (xi > 0.15), (xi < -0.15)
    assert np.mean([n.startswith("RS") for n in names[fwd]]) > 0.9  # pushed forward: right foot first
    assert np.mean([n.startswith("LS") for n in names[back]]) > 0.9  # pushed backward: left foot first


def test_fig_4_12_sinusoidal_disturbance_gives_a_sinusoidal_cop():
    plan, w = ex.fig_4_12(force=30.0, period=1.0)
    ideal = w[:, 1] / W ** 2  # COP that cancels the force with the COM at rest: z = y + a/ω²
    cop = plan.cop[1:, 1]
    assert np.corrcoef(cop, ideal)[0, 1] > 0.95
    assert np.ptp(cop) == pytest.approx(np.ptp(ideal), rel=0.15)
    assert np.max(np.abs(plan.com[:, 1])) < 0.01  # the COM hardly moves


def test_fig_4_13_constant_side_force_steps_out():
    plain, pert = ex.fig_4_13(force=-40.0)  # pushed to the right; the right foot steps first
    assert plain.ok and pert.ok
    assert plain.footsteps[0, 1] == pytest.approx(-0.125, abs=0.05)  # roughly in place
    assert pert.footsteps[0, 1] < plain.footsteps[0, 1] - 0.15  # out to the side of the force


def test_fig_4_16_step_distance_jumps_with_velocity_and_force():
    v, f, d = ex.fig_4_16(np.linspace(0, 0.8, 17), np.array([0.0, 40.0]))
    assert np.all(np.diff(d, axis=1) >= -1e-6)  # longer steps for faster pushes
    assert np.all(d[1] >= d[0] - 1e-6)  # and with a forward force
    slope = np.diff(d[0]) / np.diff(v)
    assert slope.max() > 5 * slope[0]  # the "apparent change in strategy"
    assert d[0, -1] == pytest.approx(0.5, abs=1e-6)  # saturates at the maximum stance width


@pytest.mark.slow
def test_table_4_1_closed_loop_limits():
    one = max_impulse(PRMPCConfig(n_steps=1), duration=4.0)
    two = max_impulse(PRMPCConfig(n_steps=2), duration=4.0)
    ankle = THESIS72.mass * THESIS72.foot_front * W  # 22.5 N·s
    assert ankle < one < two
    assert one == pytest.approx(39, rel=0.15)  # thesis model column: 39 N·s (1-step), 42 N·s (2-step)
    assert two == pytest.approx(42, rel=0.2)


def test_closed_loop_recovery_trajectory_is_consistent():
    sim = simulate_push(PRMPCConfig(n_steps=2), v0=(0.5, 0.0), duration=4.0)
    assert sim.recovered and sim.non_optimal == 0
    assert [f for _, f, _ in sim.footsteps] == ["right", "left"]
    assert [round(t, 2) for t, _, _ in sim.footsteps] == [0.5, 0.9]
    assert np.all(np.isfinite(sim.com))
    fell = simulate_push(PRMPCConfig(n_steps=1), v0=(1.2, 0.0), duration=4.0)
    assert not fell.recovered


def test_cli_writes_the_chapter_4_figures(tmp_path):
    import json

    from humanoid_push_envs.apps.mpc_figures import main

    assert main(["figures", "--out", str(tmp_path)]) == 0
    for name in ("fig_4_4", "fig_4_5", "fig_4_9", "fig_4_11", "fig_4_12", "fig_4_13", "fig_4_16"):
        assert (tmp_path / f"{name}.png").stat().st_size > 10_000
    numbers = json.loads((tmp_path / "ch4_numbers.json").read_text())
    f45 = numbers["fig_4_5_max_force_N"]
    assert f45["2-step"]["every_tick"] > f45["2-step"]["touchdown"]  # continuous re-optimization helps
