"""The kinematic base velocity fused with the pelvis accelerometer (hpe_baselines.estimation.inertial) and its use
as the feet-EKF state's default COM velocity (``FeetEKFState(velocity="fused")``)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import humanoid_push_envs  # noqa: F401
from hpe_baselines.estimation.inertial import InertialVelocityFilter
from hpe_baselines.stepping.config import earlier_stepping
from hpe_baselines.stepping.policy import SteppingPolicy
from hpe_baselines.wbc.standing import StandingBalancePolicy, StandingConfig
from humanoid_push_envs.core import GRAVITY, ConfigError

DT = 0.0025


def _rotation(angle: float) -> np.ndarray:
    """A pelvis tilted by ``angle`` (rad) about the world x axis (IMU to world)."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _specific_force(R: np.ndarray, acc_world: np.ndarray) -> np.ndarray:
    """What an ideal accelerometer reads (IMU frame) for a world acceleration: R^T (a − g)."""
    return R.T @ (acc_world - np.array([0.0, 0.0, -GRAVITY]))


def test_a_consistent_motion_is_followed_without_lag():
    """Kinematics and accelerometer agreeing on v(t) = v0 + a t (a tilted pelvis: gravity leaves the specific
    force in the IMU frame) give v(t) exactly: the filter adds no lag where neither sensor errs."""
    f = InertialVelocityFilter(0.2, DT)
    R = _rotation(0.4)
    v0, a = np.array([0.1, -0.3, 0.05]), np.array([1.5, 0.7, -0.2])
    for k in range(400):
        t = k * DT
        got = f.update(v0 + a * t, R, _specific_force(R, a))
        np.testing.assert_allclose(got, v0 + a * t, atol=1e-12)


def test_a_slip_is_bridged_by_the_accelerometer_in_closed_form():
    """The linear correction (``slip_speed=None``): the body at rest (the accelerometer reads gravity alone) while
    the kinematics read a stance foot's slip s as body velocity for n ticks: the estimate moves toward s as
    s (1 − (1 − k)ⁿ), k = T / (τ + T) — 1 − e⁻¹ = 63 % of a slip that lasts τ (0.2 s), 21 % of one that lasts
    0.05 s, where the kinematic velocity alone is all of it — and decays back the same way."""
    tau = 0.2
    f = InertialVelocityFilter(tau, DT, slip_speed=None)
    R, rest = np.eye(3), _specific_force(np.eye(3), np.zeros(3))
    f.update(np.zeros(3), R, rest)
    slip = np.array([0.0, 0.2, 0.0])
    k = DT / (tau + DT)
    for n in range(1, 81):
        got = f.update(slip, R, rest)
        np.testing.assert_allclose(got, slip * (1.0 - (1.0 - k) ** n), atol=1e-12)
        if n == 20:
            assert got[1] / slip[1] == pytest.approx(0.22, abs=0.01)
    assert got[1] / slip[1] == pytest.approx(1.0 - np.exp(-1.0), abs=0.01)
    peak = got.copy()
    for n in range(1, 41):
        got = f.update(np.zeros(3), R, rest)
        np.testing.assert_allclose(got, peak * (1.0 - k) ** n, atol=1e-12)


def test_a_large_slip_moves_the_estimate_by_at_most_the_slip_speed_share():
    """The robust correction (``slip_speed`` c = 0.1 m/s, the default): a 2 m/s jump of the kinematic velocity
    (an impact, a slipping foot) with the body at rest moves the estimate by k c per tick along the jump, n k c
    after n ticks (1.2 cm/s after 0.025 s, 24 cm/s with the linear correction), until the innovation is within c;
    from there on it is the linear filter."""
    tau, c = 0.2, 0.1
    f = InertialVelocityFilter(tau, DT)
    assert f.slip_speed == c
    linear = InertialVelocityFilter(tau, DT, slip_speed=None)
    R, rest = np.eye(3), _specific_force(np.eye(3), np.zeros(3))
    for g in (f, linear):
        g.update(np.zeros(3), R, rest)
    jump = np.array([1.2, -1.6, 0.0])  # 2 m/s
    k = DT / (tau + DT)
    for n in range(1, 11):
        got, lin = f.update(jump, R, rest), linear.update(jump, R, rest)
        np.testing.assert_allclose(got, n * k * c * jump / 2.0, atol=1e-12)
    assert np.linalg.norm(got) == pytest.approx(0.0123, abs=1e-4) and np.linalg.norm(lin) > 0.2
    small = np.array([0.05, 0.0, 0.0])  # within c: the linear step
    g = InertialVelocityFilter(tau, DT)
    g.update(np.zeros(3), R, rest)
    np.testing.assert_allclose(g.update(small, R, rest), k * small, atol=1e-15)


@pytest.mark.parametrize("bias, settles", [(0.1, True), (0.4, True), (0.6, False)])
def test_an_accelerometer_bias_costs_bias_times_tau_up_to_the_correctable_one(bias, settles):
    """A constant accelerometer bias b with the body at rest: below c / (τ + T) = 0.494 m/s² (the defaults) the
    estimate settles at b τ (the fixed point of v = (1 − k)(v + b T)), 0.02 m/s for 0.1 m/s² and 0.08 for 0.4;
    above it the capped correction cannot keep up and the estimate drifts at b − c / (τ + T) m/s² (0.106 for
    0.6): the bias the robust correction tolerates."""
    tau, c = 0.2, 0.1
    f = InertialVelocityFilter(tau, DT)
    direction = np.array([0.6, -0.8, 0.0])
    b = bias * direction
    R = _rotation(-0.2)
    f.update(np.zeros(3), R, _specific_force(R, np.zeros(3)))
    history = []
    for _ in range(4000):
        history.append(f.update(np.zeros(3), R, _specific_force(R, np.zeros(3)) + R.T @ b))
    if settles:
        np.testing.assert_allclose(history[-1], b * tau, atol=1e-9)
    else:
        rate = (history[-1] - history[-401]) / (400 * DT)
        np.testing.assert_allclose(rate, (bias - c / (tau + DT)) * direction, atol=1e-9)


def test_first_update_and_reset_take_the_kinematic_velocity():
    f = InertialVelocityFilter(0.2, DT)
    v = np.array([0.3, 0.1, 0.0])
    np.testing.assert_array_equal(f.update(v, np.eye(3), np.zeros(3)), v)
    fell = f.update(v, np.eye(3), np.zeros(3))  # free fall read as such: v leaves by g T (1 − k)
    np.testing.assert_allclose(fell, v + np.array([0.0, 0.0, -GRAVITY * DT * (1.0 - f.gain)]), atol=1e-12)
    f.reset()
    np.testing.assert_array_equal(f.update(2 * v, np.eye(3), np.zeros(3)), 2 * v)


@pytest.mark.parametrize("value", [0.0, -0.1, 10.5, float("nan"), "fast"])
@pytest.mark.parametrize("option", ["fusion_time", "slip_speed"])
def test_a_bad_option_names_the_option_and_its_range(option, value):
    """A bad time constant or slip speed names the option and, for a number, its range (0, 10]."""
    expected = option + (" must be a number" if isinstance(value, str) else r".*\(0, 10\]")
    kwargs = {"tau": 0.2, "slip_speed": 0.1, ("tau" if option == "fusion_time" else option): value}
    with pytest.raises(ConfigError, match=expected):
        InertialVelocityFilter(dt=DT, **kwargs)
    env = gym.make("HumanoidPush/Stand-v0", model="thesis72")
    with pytest.raises(ConfigError, match=option):
        StandingBalancePolicy(env, StandingConfig(state="feet_ekf", state_options={option: value}))


@pytest.mark.parametrize("seed", [1, 4])
def test_the_fused_com_velocity_survives_the_stance_foot_slipping_in_a_recovery_step(seed):
    """Stand-v0 pushed 45 N·s backward, the privileged stepping policy recovering with one step (the earlier one,
    :func:`~hpe_baselines.stepping.config.earlier_stepping`, the slip this was measured on; the default's stance
    foot slides less, the kinematic velocity's peak error 0.35 m/s on seed 1): its stance foot slides and spins
    under the swing (up to ~0.25 m/s and ~2.7 rad/s, traced) and the landing foot hits the ground. The feet-EKF
    sources read alongside (the README's sensor noise, plus 0.1 m/s² of noise and a bias of (0.1, −0.1, 0.05) m/s²
    on the accelerometer, ``model_error``): over the 3 s after the push the fused COM
    velocity (the default) stays within 0.2 m/s of the truth with an RMS below 0.08 m/s, the kinematic one's RMS
    is over 1.6 times as large and its peak above 0.5 m/s (measured, seeds 0-5: fused RMS 0.045-0.067, peak
    0.09-0.16; kinematic 0.111-0.129 and 0.66-1.02; the linear correction, ``slip_speed=None``, 0.062-0.078 and
    0.18-0.23)."""
    noise = {"joint_pos": 0.001, "imu_gyro": 0.01, "ft_force": 2.0, "imu_accel": 0.1}
    push = {"impulse_range": (45.0, 45.0), "direction_deg": 180.0, "duration": 0.1, "first_time": 1.0,
            "max_pushes": 1}
    bias = {"sensor_offsets": {"imu_accel": (0.1, -0.1, 0.05)}}
    env = gym.make("HumanoidPush/Stand-v0", model="thesis72", sensor_noise=noise, push=push, model_error=bias)
    actor = SteppingPolicy(env, earlier_stepping())
    readers = {v: StandingBalancePolicy(env, StandingConfig(state="feet_ekf", state_options={"velocity": v}))
               for v in ("fused", "kinematic")}
    assert StandingBalancePolicy(env, StandingConfig(state="feet_ekf")).source.velocity == "fused"
    obs, info = env.reset(seed=seed)
    for r in readers.values():
        r.source.reset(obs)
    errors: dict[str, list[float]] = {v: [] for v in readers}
    physics = env.unwrapped.physics
    for _ in range(int(4.0 / env.unwrapped.control_dt)):
        truth = physics.com_velocity()[:2].copy()  # the state the observation was read in
        for v, r in readers.items():
            st = r.source.read(obs, r.dyn)
            assert np.all(np.isfinite(st.com_vel))
            if info["time"] >= 1.0:
                errors[v].append(float(np.linalg.norm(st.com_vel - truth)))
        obs, _, terminated, _, info = env.step(actor.predict(obs)[0])
        assert not terminated
    assert actor.steps >= 1
    rms = {v: float(np.sqrt(np.mean(np.square(e)))) for v, e in errors.items()}
    peak = {v: max(e) for v, e in errors.items()}
    assert rms["fused"] < 0.08 and peak["fused"] < 0.2, (rms, peak)
    assert rms["kinematic"] > 1.6 * rms["fused"] and peak["kinematic"] > 0.5, (rms, peak)


def test_imu_offsets_are_added_to_the_observation_and_checked():
    """``model_error={"sensor_offsets": {"imu_accel": b, "imu_gyro": w}}``: the observation's IMU channels read
    the truth plus the offset (IMU frame), nothing else moves; a wrong length names the channel."""
    offsets = {"imu_accel": (0.1, -0.2, 0.3), "imu_gyro": (0.01, 0.0, -0.02)}
    plain = gym.make("HumanoidPush/Stand-v0", model="thesis72")
    biased = gym.make("HumanoidPush/Stand-v0", model="thesis72", model_error={"sensor_offsets": offsets})
    a, _ = plain.reset(seed=2)
    b, _ = biased.reset(seed=2)
    layout = plain.unwrapped.obs_layout
    expected = a.astype(float).copy()
    for channel, value in offsets.items():
        expected[layout[channel]] += value
    np.testing.assert_allclose(b, expected, atol=1e-6)  # float32 observations
    with pytest.raises(ConfigError, match="imu_accel"):
        gym.make("HumanoidPush/Stand-v0", model_error={"sensor_offsets": {"imu_accel": (0.1, 0.2)}}).reset(seed=0)
