"""Anthropometric ratios used to size and weigh the generated humanoid.

Segment lengths are fractions of body height H and segment masses fractions of total mass, from
D. A. Winter, *Biomechanics and Motor Control of Human Movement* (4th ed., 2009), Tables 4.1 and
Fig. 4.1. Radii of gyration are about each segment's COM, as fractions of segment length. Where the
robot differs from a human (the feet, the hip width) the parameter set overrides the ratio.
"""

from __future__ import annotations

from types import MappingProxyType

#: Segment length as a fraction of body height H (Winter Fig. 4.1).
LENGTH_RATIO = MappingProxyType({
    "ankle_height": 0.039,   # sole to ankle joint centre
    "shank": 0.246,          # knee to ankle (0.285 - 0.039)
    "thigh": 0.245,          # hip to knee (0.530 - 0.285)
    "pelvis": 0.100,         # hip joint line to the waist (torso) joint
    "torso": 0.188,          # waist joint to shoulder joint line (0.818 - 0.630)
    "head": 0.182,           # shoulder line to the top of the head
    "upper_arm": 0.186,
    "forearm": 0.254,        # elbow to fingertips (forearm 0.146 + hand 0.108)
    "shoulder_width": 0.259,
})

#: Segment mass as a fraction of total body mass (Winter Table 4.1); they sum to 1.
MASS_RATIO = MappingProxyType({
    "foot": 0.0145,
    "shank": 0.0465,
    "thigh": 0.100,
    "upper_arm": 0.028,
    "forearm": 0.022,        # forearm 0.016 + hand 0.006
    "pelvis": 0.142,
    "torso": 0.355,          # thorax 0.216 + abdomen 0.139
    "head": 0.081,           # head and neck
})

#: COM position along the segment from its proximal joint, as a fraction of length (Winter Table 4.1).
COM_RATIO = MappingProxyType({
    "thigh": 0.433,
    "shank": 0.433,
    "upper_arm": 0.436,
    "forearm": 0.682,        # forearm and hand, elbow to ulnar styloid scaled to the hand tip
    "torso": 0.500,
})

#: Radius of gyration about the COM (transverse axes), as a fraction of segment length (Winter Table 4.1).
GYRATION_RATIO = MappingProxyType({
    "thigh": 0.323,
    "shank": 0.302,
    "upper_arm": 0.322,
    "forearm": 0.468,
})

#: Limb radius as a fraction of body height, for the collision capsules and the axial inertia.
RADIUS_RATIO = MappingProxyType({
    "thigh": 0.035,
    "shank": 0.026,
    "upper_arm": 0.022,
    "forearm": 0.018,
})

assert abs(sum(MASS_RATIO.values()) + sum(MASS_RATIO[k] for k in
           ("foot", "shank", "thigh", "upper_arm", "forearm")) - 1.0) < 1e-9, "mass ratios must sum to 1"
