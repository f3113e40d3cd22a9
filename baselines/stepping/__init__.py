"""Stepping push recovery on the humanoid (thesis 4.6, 5.6.5): foot contact from the force/torque sensors, and
the experimental PR-MPC + DBFC stepping policy (:mod:`hpe_baselines.stepping.policy`; see its status)."""

from humanoid_push_envs.contact import ContactDetectorConfig, ContactEvents, FootContactDetector

__all__ = ["ContactDetectorConfig", "ContactEvents", "FootContactDetector"]
