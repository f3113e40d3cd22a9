"""The stepping default against the policies before it: the thirty-second session's COP lead in the weight shift
(:func:`hpe_baselines.stepping.config.held_cop_stepping` before), the thirty-first session's momentum-damping weight
1e-2 and PR-MPC planning on the force controller's feet (:func:`hpe_baselines.stepping.config.earlier_stepping`
before both)."""

import numpy as np
import pytest

from hpe_baselines.stepping.config import STEP_WEIGHTS, SteppingConfig, earlier_stepping, held_cop_stepping
from hpe_baselines.stepping.policy import SteppingPolicy, prmpc_dbfc, prmpc_dbfc_earlier, prmpc_dbfc_held_cop
from humanoid_push_envs.evaluation.protocol import PushScenario, run_trial
from tests.helpers.rollouts import pushed_stand_env, run_episode


def test_the_default_and_the_earlier_settings():
    """The decisions' three settings; ``held_cop_stepping`` and ``earlier_stepping`` change theirs alone (on any
    config)."""
    cfg = SteppingConfig()
    assert cfg.weights["ANG"] == STEP_WEIGHTS["ANG"] == 1e-2 and cfg.plan_support_scale is None
    assert cfg.cop_lead == 0.005
    held = held_cop_stepping(SteppingConfig(step_time=0.3))
    assert held.cop_lead == 0.0 and held.weights == STEP_WEIGHTS and held.plan_support_scale is None
    assert held.step_time == 0.3
    old = earlier_stepping(SteppingConfig(step_time=0.3))
    assert old.weights == {**STEP_WEIGHTS, "ANG": 1e-3} and old.plan_support_scale == 1.0 and old.step_time == 0.3
    assert old.cop_lead == 0.0


def _shift_cops(cfg: SteppingConfig, impulse: float, direction: float, seed: int) -> np.ndarray:
    """COP_des (m, world) on every tick of the first step's weight shift after one push."""
    cops: list = []

    def hook(p, info):
        if p.last.get("phase") == "shift" and p.steps == 0:
            cops.append(p.last["cop_des"].copy())

    env = pushed_stand_env(impulse, direction)
    run_episode(env, SteppingPolicy(env, cfg), seed=seed, hook=hook)
    return np.array(cops)


def test_the_weight_shift_applies_the_plans_cop_motion():
    """The shift re-optimizes PR-MPC every tick from the COP commanded last: without a lead the COP stays put
    (measured: within 0.08 mm over the 0.1 s shift at 30 N·s forward, seed 0), with the default's 5 ms it follows
    the plan (measured: 5.6 cm toward the stance foot)."""
    held = _shift_cops(held_cop_stepping(), 30.0, 0.0, 0)
    lead = _shift_cops(SteppingConfig(), 30.0, 0.0, 0)
    assert len(held) == len(lead) == 40  # 0.1 s at 400 Hz
    assert np.abs(held - held[0]).max() < 1e-3
    assert np.linalg.norm(lead[-1] - lead[0]) > 0.03


@pytest.mark.slow
@pytest.mark.parametrize("impulse, direction, seed", [(50.0, 0.0, 0), (45.0, 225.0, 2)])
def test_the_default_ends_a_recovery_the_earlier_policy_ran_on_to_a_fall(impulse, direction, seed):
    """Two protocol probes (thesis72 Stand-v0, 0.1 s at mid torso, the rest rule) where the earlier policy's recovery
    ran on to a fall (measured: 6 and 5 steps) and the default comes to rest within 5 steps (measured: 3 and 4),
    the failure mode behind the non-monotone success curves (README, stepping)."""
    scenario = PushScenario(env_kwargs={"model": "thesis72"})
    before = run_trial(scenario, prmpc_dbfc_earlier, impulse, direction, seed)
    now = run_trial(scenario, prmpc_dbfc, impulse, direction, seed)
    assert not before.success and before.reason == "fall" and before.steps_taken >= 3, before
    assert now.success and 1 <= now.steps_taken <= 5, now


@pytest.mark.slow
@pytest.mark.parametrize("impulse, direction, seed", [(51.25, 45.0, 0), (51.56, 315.0, 100)])
def test_the_cop_lead_ends_a_recovery_the_held_cop_ran_on_to_a_fall(impulse, direction, seed):
    """Two protocol probes where the held COP's recovery ran on to a fall (measured: 7 and 9 steps; the first is
    one of its non-monotone pairs) and the default comes to rest (measured: 2 steps each)."""
    scenario = PushScenario(env_kwargs={"model": "thesis72"})
    before = run_trial(scenario, prmpc_dbfc_held_cop, impulse, direction, seed)
    now = run_trial(scenario, prmpc_dbfc, impulse, direction, seed)
    assert not before.success and before.reason == "fall" and before.steps_taken >= 5, before
    assert now.success and 1 <= now.steps_taken <= 3, now
