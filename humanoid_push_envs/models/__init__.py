"""The robot description (core layer): the parametric humanoid family, generated as MJCF (no downloaded assets),
and the simple-model parameters derived from it."""

from humanoid_push_envs.models.builder import HumanoidDescription, describe, segments_for_height
from humanoid_push_envs.models.params import (
                                             DEFAULT_JOINTS,
                                             JOINT_KINDS,
                                             PRESETS,
                                             PRIMUS,
                                             THESIS72,
                                             HumanoidParams,
                                             JointSpec,
                                             SegmentLengths,
                                             resolve_params,
)
from humanoid_push_envs.models.simple import SimpleModelParams, simple_params

__all__ = ["DEFAULT_JOINTS", "JOINT_KINDS", "PRESETS", "PRIMUS", "THESIS72", "HumanoidDescription", "HumanoidParams",
           "JointSpec", "SegmentLengths", "SimpleModelParams", "describe", "resolve_params",
           "segments_for_height", "simple_params"]
