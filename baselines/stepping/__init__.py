"""Stepping push recovery on the humanoid (thesis 4.6, 5.6.5): the pieces the PR-MPC + DBFC stepping policy is
assembled from. So far: foot contact from the force/torque sensors."""

from hpe_baselines.stepping.contact import ContactDetectorConfig, ContactEvents, FootContactDetector

__all__ = ["ContactDetectorConfig", "ContactEvents", "FootContactDetector"]
