"""Push Recovery Model Predictive Control (thesis ch. 4): PR-MPC, Multi-Strategy and Perturbed PR-MPC."""

from hpe_baselines.mpc.config import PRMPCConfig
from hpe_baselines.mpc.controller import PRMPC, lipm_state
from hpe_baselines.mpc.plan import MPCPlan, PlanStatus

__all__ = ["PRMPC", "MPCPlan", "PRMPCConfig", "PlanStatus", "lipm_state"]
