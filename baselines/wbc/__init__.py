"""Whole-body models and control (thesis ch. 5, 7.2-7.3): Pinocchio dynamics, contact forces, DBFC(-VMC),
weighted-objective inverse dynamics, IK, swing trajectories and the standing reference policy."""

from hpe_baselines.wbc.contact_forces import ContactForceConfig, ContactForceSolver
from hpe_baselines.wbc.dbfc import DBFC, TaskWrench
from hpe_baselines.wbc.dynamics import ModelMismatch, RobotDynamics
from hpe_baselines.wbc.ik import FeatureTarget, IKConfig, InverseKinematics
from hpe_baselines.wbc.standing import StandingBalancePolicy, StandingConfig
from hpe_baselines.wbc.swing import SwingTrajectory
from hpe_baselines.wbc.weighted_id import WeightedIDConfig, WeightedInverseDynamics

__all__ = ["DBFC", "ContactForceConfig", "ContactForceSolver", "FeatureTarget", "IKConfig", "InverseKinematics",
           "ModelMismatch", "RobotDynamics", "StandingBalancePolicy", "StandingConfig", "SwingTrajectory",
           "TaskWrench", "WeightedIDConfig", "WeightedInverseDynamics"]
