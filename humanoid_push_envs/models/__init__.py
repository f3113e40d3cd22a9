"""Parametric humanoid model family, generated as MJCF (no downloaded assets)."""

from humanoid_push_envs.models.builder import HumanoidDescription, describe, segments_for_height
from humanoid_push_envs.models.params import (DEFAULT_JOINTS, JOINT_KINDS, PRESETS, PRIMUS, THESIS72,
                                             HumanoidParams, JointSpec, SegmentLengths, resolve_params)

__all__ = ["DEFAULT_JOINTS", "JOINT_KINDS", "PRESETS", "PRIMUS", "THESIS72", "HumanoidDescription", "HumanoidParams",
           "JointSpec", "SegmentLengths", "describe", "resolve_params", "segments_for_height"]
