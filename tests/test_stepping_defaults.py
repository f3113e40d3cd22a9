"""The stepping default against the policy before it (thirty-first session: the momentum-damping weight 1e-2 and
PR-MPC planning on the force controller's feet; :func:`hpe_baselines.stepping.config.earlier_stepping`)."""

import pytest

from hpe_baselines.stepping.config import STEP_WEIGHTS, SteppingConfig, earlier_stepping
from hpe_baselines.stepping.policy import prmpc_dbfc, prmpc_dbfc_earlier
from humanoid_push_envs.evaluation.protocol import PushScenario, run_trial


def test_the_default_and_the_earlier_settings():
    """The decision's two settings, and ``earlier_stepping`` changing those two alone (on any config)."""
    cfg = SteppingConfig()
    assert cfg.weights["ANG"] == STEP_WEIGHTS["ANG"] == 1e-2 and cfg.plan_support_scale is None
    old = earlier_stepping(SteppingConfig(step_time=0.3))
    assert old.weights == {**STEP_WEIGHTS, "ANG": 1e-3} and old.plan_support_scale == 1.0 and old.step_time == 0.3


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
