"""Motion-capture IK (thesis 7.2.2, Eq. 7.9), the generated clip, C3D I/O and the dance demo."""

from __future__ import annotations

import numpy as np
import pytest

from hpe_baselines.robot_model import mujoco_to_pin_q
from hpe_baselines.wbc.mocap import MarkerClip, MarkerIK, dance_motion, markers_of
from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.models import PRIMUS, THESIS72, describe


@pytest.mark.parametrize("params", [THESIS72, PRIMUS])
def test_marker_ik_recovers_a_known_joint_trajectory(params):
    """Markers recorded from a known motion: the IK (feet fixed, no COM objective) gives back the joints within
    0.02 rad and the markers within 2 mm RMS, never outside the joint limits."""
    desc = describe(params)
    q0 = mujoco_to_pin_q(desc.home_qpos)
    truth = dance_motion(desc, q0, seconds=2.0, rate=50.0)
    clip = markers_of(desc, truth, 50.0)
    q, rms = MarkerIK(desc, q0, hold_com=False).track(clip)
    assert np.abs(q[:, 7:] - truth[:, 7:]).max() < 0.02
    assert max(rms.values()) < 0.002
    lo, hi = np.asarray(desc.joint_ranges).T
    assert np.all(q[:, 7:] >= lo - 1e-9) and np.all(q[:, 7:] <= hi + 1e-9)


def test_balanced_marker_ik_keeps_feet_and_com():
    from hpe_baselines.wbc.ik import InverseKinematics

    desc = describe(THESIS72)
    q0 = mujoco_to_pin_q(desc.home_qpos)
    clip = markers_of(desc, dance_motion(desc, q0, seconds=2.0, rate=50.0), 50.0)
    ik = MarkerIK(desc, q0)
    q, rms = ik.track(clip)
    probe = InverseKinematics(desc, q0)
    start = probe.features(q0)
    worst_com, worst_foot = 0.0, 0.0
    for qk in q[::10]:
        f = probe.features(qk)
        worst_com = max(worst_com, float(np.linalg.norm(f["com"] - start["com"])))
        worst_foot = max(worst_foot, float(np.linalg.norm(f["left"].translation - start["left"].translation)))
    assert worst_com < 0.015 and worst_foot < 0.002  # the COM stays within ~1 cm of its start over the feet
    assert max(rms.values()) < 0.01  # the COM objective costs a few mm of marker error


def test_c3d_round_trip(tmp_path):
    pytest.importorskip("c3d")
    desc = describe(THESIS72)
    clip = markers_of(desc, dance_motion(desc, mujoco_to_pin_q(desc.home_qpos), seconds=0.5, rate=100.0), 100.0)
    back = MarkerClip.load_c3d(clip.save_c3d(tmp_path / "dance.c3d"))
    assert back.names == clip.names and back.rate == clip.rate
    np.testing.assert_allclose(back.positions, clip.positions, atol=1e-6)  # float32 mm in the file
    with pytest.raises(ConfigError, match="does not exist"):
        MarkerClip.load_c3d(tmp_path / "none.c3d")


def test_clip_validation():
    with pytest.raises(ConfigError, match="NaN"):
        MarkerClip(("a",), np.full((2, 1, 3), np.nan), 100.0)
    with pytest.raises(ConfigError, match="positions must be"):
        MarkerClip(("a", "b"), np.zeros((2, 1, 3)), 100.0)


@pytest.mark.slow
def test_dance_demo_keeps_balance(tmp_path):
    pytest.importorskip("c3d")
    from humanoid_push_envs.apps.wbc import dance

    out = dance(seconds=3.0, save_clip=tmp_path / "dance.c3d")
    assert not out["fell"] and (tmp_path / "dance.c3d").exists()
    assert max(out["ik_rms_mm"].values()) < 10.0
    assert set(out["robot_rms_mm"]) == set(out["ik_rms_mm"])
    plain = dance(seconds=3.0, track_accelerations=False)  # the joint bias alone lags the motion
    for hand in ("l_hand", "r_hand"):
        assert out["robot_rms_mm"][hand] < 0.7 * plain["robot_rms_mm"][hand]
    again = dance(clip_path=tmp_path / "dance.c3d")  # the same clip read back from the standard format
    assert not again["fell"] and again["clip_seconds"] == pytest.approx(3.0, abs=0.02)
