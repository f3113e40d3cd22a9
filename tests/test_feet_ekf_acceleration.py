"""The feet EKF's extensions: the IMU's acceleration rows (``accel_std``), the F/T ground force as the process's
contact acceleration (``force_input``), and the EKF's nonlinear measurement and input under them: closed forms,
derivatives, a push and a non-LIPM motion, the robot's sensors."""

from __future__ import annotations

import gymnasium as gym
import mujoco
import numpy as np
import pytest

import humanoid_push_envs  # noqa: F401
from hpe_baselines.estimation.feet import IA, IFX, IVX, IX, IXL, IXR, IYL, IYR, N, make_feet_ekf, measure
from hpe_baselines.estimation.kalman import ExtendedKalmanFilter
from hpe_baselines.estimation.walking import WalkingStateEstimator
from hpe_baselines.wbc.standing import StandingBalancePolicy, StandingConfig
from humanoid_push_envs.core.errors import ConfigError
from humanoid_push_envs.core.geometry import skew

OMEGA, DT = 3.3, 0.0025


def _state(alpha: float, seed: int = 1) -> np.ndarray:
    X = np.random.default_rng(seed).normal(size=N)
    X[IA] = alpha
    return X


def test_an_ekf_with_a_linear_h_is_the_linear_filter():
    lin = make_feet_ekf(OMEGA, DT, _state(0.5))
    C = lin.C
    non = ExtendedKalmanFilter(lin.f, lin.F, lin.Q, C, lin.R, lin.x, lin.P, h=lambda x: C @ x, H=lambda x: C)
    rng = np.random.default_rng(0)
    for _ in range(20):
        y = measure(_state(0.5)) + rng.normal(0, 1e-3, 9)
        np.testing.assert_array_equal(lin.step(y), non.step(y))
    np.testing.assert_array_equal(lin.P, non.P)
    with pytest.raises(ConfigError, match="both h and its Jacobian H"):
        ExtendedKalmanFilter(lin.f, lin.F, lin.Q, C, lin.R, lin.x, lin.P, h=lambda x: C @ x)


@pytest.mark.parametrize("alpha", [0.0, 0.3, 1.0])
def test_acceleration_rows_are_eq_6_37_and_their_jacobian_its_derivative(alpha):
    """h(X) = (6.40's rows, ω²(x − p) + f) with p of Eqs. (6.34)-(6.35), and H(X) against central differences of
    h; with ``force_input`` the rows are f itself (linear, the EKF's C)."""
    ekf = make_feet_ekf(OMEGA, DT, np.zeros(N), accel_std=3.0)
    X = _state(alpha)
    y = ekf.h(X)
    assert y.shape == (11,) and ekf.R.shape == (11, 11)
    np.testing.assert_array_equal(y, measure(X, OMEGA, accel=True))
    px = alpha * (X[IXL] + X[6]) + (1 - alpha) * (X[IXR] + X[10])  # 6, 10: the left and right COP x offsets
    assert y[9] == pytest.approx(OMEGA ** 2 * (X[IX] - px) + X[IFX], rel=1e-12)
    np.testing.assert_allclose(np.diag(ekf.R)[9:], [9.0, 9.0], rtol=1e-12)
    E = 1e-6 * np.eye(N)
    numeric = np.column_stack([(ekf.h(X + e) - ekf.h(X - e)) / 2e-6 for e in E])
    np.testing.assert_allclose(ekf.H(X), numeric, atol=1e-7)
    lin = make_feet_ekf(OMEGA, DT, np.zeros(N), accel_std=3.0, force_input=True)
    assert lin.h is None
    np.testing.assert_array_equal(lin.C @ X, measure(X, accel=True, force_input=True))
    assert make_feet_ekf(OMEGA, DT, np.zeros(N)).h is None  # the thesis's filter keeps its linear C


@pytest.mark.parametrize("alpha", [0.0, 0.3, 1.0])
def test_force_input_process_is_the_measured_contact_acceleration(alpha):
    """With ``force_input`` the velocity advances by dt (u + f) whatever the COM and COPs, and F is the exact
    (constant) derivative; without it, by dt (ω²(x − p) + f) (Eqs. 6.37-6.39)."""
    ekf = make_feet_ekf(OMEGA, DT, np.zeros(N), force_input=True)
    X, u = _state(alpha), np.array([0.7, -0.2])
    out = ekf.f(X, u)
    np.testing.assert_allclose(out[[IVX, IVX + 1]], X[[IVX, IVX + 1]] + DT * (u + X[[IFX, IFX + 1]]), rtol=1e-14)
    np.testing.assert_array_equal(np.delete(out, [IX, IX + 1, IVX, IVX + 1]), np.delete(X, [IX, IX + 1, IVX, IVX + 1]))
    E = 1e-6 * np.eye(N)
    numeric = np.column_stack([(ekf.f(X + e, u) - ekf.f(X - e, u)) / 2e-6 for e in E])
    np.testing.assert_allclose(ekf.F(X, u), numeric, atol=1e-8)


def test_the_force_input_tracks_a_motion_the_lipm_does_not_describe():
    """Truth: the COM driven by a contact acceleration u(t) = 0.8 sin(2π·2 t) m/s² that the COPs do not explain
    (in the thesis's model it would be ω²(x − p)), measured by the F/T sensors at 0.05 m/s². The LIPM filter
    puts the unexplained acceleration on its slow external force and falls behind; the force input follows."""
    X = np.zeros(N)
    X[IYL], X[IYR], X[IA] = 0.1, -0.1, 0.5
    truth, inputs = [], []
    for k in range(800):
        u = np.array([0.8 * np.sin(2 * np.pi * 2 * k * DT), 0.0])
        X[IX] += DT * X[IVX]
        X[IVX] += DT * u[0]
        truth.append(X.copy())
        inputs.append(u)
    rng = np.random.default_rng(0)
    err = {}
    for force_input in (False, True):
        ekf = make_feet_ekf(OMEGA, DT, truth[0], force_input=force_input)
        est = []
        for X, u in zip(truth, inputs):
            y = measure(X)
            y[:8] += rng.normal(0, 1e-3, 8)
            est.append(ekf.step(y, u + rng.normal(0, 0.05, 2)) if force_input else ekf.step(y))
        err[force_input] = np.sqrt(np.mean([(e[IVX] - X[IVX]) ** 2 for e, X in zip(est[200:], truth[200:])]))
    assert err[True] < 0.01 and err[False] > 0.04, err  # measured: 0.0017 and 0.079 m/s RMS


def test_bad_options_name_the_option_and_the_range():
    with pytest.raises(ConfigError, match="omega"):
        measure(np.zeros(N), accel=True)
    with pytest.raises(ConfigError, match=r"accel_std.*\(0, 1e\+06\]"):
        make_feet_ekf(OMEGA, DT, np.zeros(N), accel_std=0.0)
    with pytest.raises(ConfigError, match="unknown feet EKF option 'accel'.*accel_std"):
        WalkingStateEstimator(gym.make("HumanoidPush/Stand-v0"), accel=3.0)
    with pytest.raises(ConfigError, match="force_input=1: must be True or False"):
        make_feet_ekf(OMEGA, DT, np.zeros(N), force_input=1)
    with pytest.raises(ConfigError, match="privileged state takes no options"):
        StandingConfig(state_options={"accel_std": 3.0})


def _pushed_lipm(push: float = 3.0, t0: float = 0.5, duration: float = 0.1, seconds: float = 0.8):
    """Truth of a LIPM standing on both feet (α = 0.5, COPs at the soles' centres) pushed in x by ``push`` m/s²:
    ẍ = ω²(x − p) + f (Eqs. 6.37-6.38), Euler over DT; rows of the EKF's state layout."""
    X = np.zeros(N)
    X[IYL], X[IYR], X[IA] = 0.1, -0.1, 0.5
    rows = []
    for k in range(int(round(seconds / DT))):
        X[IFX] = push if t0 <= k * DT < t0 + duration else 0.0
        acc = OMEGA ** 2 * (X[IX] - 0.5 * (X[IXL] + X[IXR]))
        X[IX] += DT * X[IVX]
        X[IVX] += DT * (acc + X[IFX])
        rows.append(X.copy())
    return np.array(rows)


def test_the_imu_row_measures_a_push_at_once_the_positions_only_after_a_delay():
    """A 0.1 s push of 3 m/s² (a 21.6 N·s push of the 72 kg robot): at its end the COM velocity is 0.3 m/s.
    The thesis's filter (positions at 1 mm, 6.40; a slow external force) leaves the estimate behind by more
    than half of it; the IMU row at 3 m/s² (the pelvis's error against the COM acceleration measured while
    walking) with a fast external force brings it within 0.05 m/s (0.01-0.025 on four noise seeds; 0.21 without)."""
    truth = _pushed_lipm()
    end = int(round(0.6 / DT)) - 1
    rng = np.random.default_rng(0)
    noise_pos, noise_acc = rng.normal(0, 1e-3, (len(truth), 8)), rng.normal(0, 3.0, (len(truth), 2))
    err = {}
    for accel in (False, True):
        ekf = make_feet_ekf(OMEGA, DT, truth[0], **({"accel_std": 3.0, "q_force": 1e-2} if accel else {}))
        for k, X in enumerate(truth):
            y = measure(X, OMEGA, accel=accel)
            y[:8] += noise_pos[k]
            if accel:
                y[9:] += noise_acc[k]
            est = ekf.step(y)
            if k == end:
                err[accel] = abs(est[IVX] - X[IVX])
    assert truth[end, IVX] == pytest.approx(0.3, abs=0.01)
    assert err[False] > 0.15 and err[True] < 0.05, err


def test_the_robot_estimator_feeds_the_imu_rows_and_the_force_input_in_world_axes():
    """On the standing robot: the input is the F/T ground force over the total mass, the acceleration rows
    R(imu_quat)·imu_accel (the horizontal proper acceleration in world axes) less it, both near zero at rest;
    the estimate runs with them on a balancing policy (no NaN, the COM velocity at rest below 2 cm/s)."""
    env = gym.make("HumanoidPush/Stand-v0", model="thesis72")
    policy = StandingBalancePolicy(env, StandingConfig(state="feet_ekf",
                                                       state_options={"accel_std": 3.0, "force_input": True}))
    est = policy.source.estimator
    obs, _ = env.reset(seed=0)
    for _ in range(400):
        obs, *_ = env.step(policy.predict(obs)[0])
    L = env.unwrapped.obs_layout
    m = est.sensors.measure_feet(obs)
    u = est._input(m)
    y = est._y(m, obs, u)
    assert y.shape == (11,)
    np.testing.assert_allclose(u, m.force / env.unwrapped.total_mass, rtol=1e-12)
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, obs[L["imu_quat"]] / np.linalg.norm(obs[L["imu_quat"]]))  # an independent conversion
    np.testing.assert_allclose(y[9:11] + u, (R.reshape(3, 3) @ obs[L["imu_accel"]])[:2], rtol=1e-9, atol=1e-9)
    assert np.abs(y[9:]).max() < 0.5 and np.abs(u).max() < 0.5
    e = est.update(obs)
    assert np.all(np.isfinite(e.com_vel)) and np.linalg.norm(e.com_vel) < 0.02
    assert abs(e.com_pos[1]) < 0.05



def test_the_kinematic_com_velocity_follows_a_push_the_ekf_state_lags():
    """Stand-v0, the ankle policy balancing on the privileged state, pushed sideways (20 N·s over 0.1 s, the
    README's sensor-noise example): the feet-EKF state source read alongside. At the push's end the kinematic
    COM velocity (``velocity="kinematic"``: J_com v of the loaded feet's no-slip base velocity and the joint
    rates) and the default, that base velocity fused with the accelerometer (``"fused"``), are within 0.06 m/s of
    the truth's 0.2 m/s, the EKF's LIPM velocity (``velocity="ekf"``) off
    by more than 0.15 (measured on seeds 3-5: 0.007-0.032 and 0.22-0.23). Unpushed, the EKF is smoother than
    the kinematic velocity (0.004-0.006 against 0.026-0.035 m/s). The fused
    one is the best in both (seeds 0-5: 0.0013-0.0033 and 0.0009-0.0022 m/s). A bad choice names the option."""
    noise = {"joint_pos": 0.001, "imu_gyro": 0.01, "ft_force": 2.0}
    push = {"impulse_range": (20.0, 20.0), "direction_deg": 90.0, "duration": 0.1, "first_time": 1.0,
            "max_pushes": 1}
    env = gym.make("HumanoidPush/Stand-v0", model="thesis72", sensor_noise=noise, push=push)
    actor = StandingBalancePolicy(env)
    readers = {v: StandingBalancePolicy(env, StandingConfig(state="feet_ekf", state_options={"velocity": v}))
               for v in ("kinematic", "fused", "ekf")}
    obs, info = env.reset(seed=3)
    for r in readers.values():
        r.source.reset(obs)
    err: dict[str, dict[str, float]] = {v: {} for v in readers}
    for k in range(int(1.1 / env.unwrapped.control_dt)):
        obs, _, terminated, _, info = env.step(actor.predict(obs)[0])
        assert not terminated
        for v, r in readers.items():
            st = r.source.read(obs, r.dyn)
            e = float(np.linalg.norm(st.com_vel - info["com_vel"][:2]))
            if v != "ekf":
                np.testing.assert_array_equal(st.com_vel, r.dyn.com_vel[:2])
            key = "push" if info["time"] >= 1.1 - 1e-9 else ("rest" if 0.8 <= info["time"] < 1.0 else None)
            if key is not None:
                err[v][key] = max(err[v].get(key, 0.0), e)
    assert np.linalg.norm(info["com_vel"][:2]) > 0.2
    assert err["kinematic"]["push"] < 0.06 and err["ekf"]["push"] > 0.15, err
    assert err["kinematic"]["rest"] < 0.05 and err["ekf"]["rest"] < 0.02, err
    assert err["fused"]["push"] < 0.01 and err["fused"]["rest"] < 0.01, err
    with pytest.raises(ConfigError, match="velocity='lipm'"):
        StandingBalancePolicy(env, StandingConfig(state="feet_ekf", state_options={"velocity": "lipm"}))


def test_no_slip_velocity_about_the_contact_point_is_exact_for_a_rolling_foot():
    """A left foot turning about a point on its outer edge (r = (0.02, 0.05, 0) m from the sole's centre, world
    axes) while the joints move: the base velocity that keeps that point still is recovered exactly from it
    (``contacts``), and missed by the sole-centre assumption by |ω × r|."""
    from hpe_baselines.wbc.state import FeetEKFState

    env = gym.make("HumanoidPush/Stand-v0", model="thesis72")
    policy = StandingBalancePolicy(env)
    obs, _ = env.reset(seed=0)
    dyn = policy.dyn
    rng = np.random.default_rng(0)
    q = policy.source.read(obs, dyn).q
    v = rng.normal(0.0, 0.3, dyn.nv)
    r = np.array([[0.02, 0.05, 0.0], [0.0, 0.0, 0.0]])
    J = dyn.foot_jacobians(q)[0]
    Jp = J[:3] - skew(r[0]) @ J[3:]
    v[:3] = 0.0
    v[:3] = np.linalg.solve(Jp[:, :3], -Jp @ v)  # the point's velocity is zero
    np.testing.assert_allclose(Jp @ v, 0.0, atol=1e-12)
    v0 = v.copy()
    v0[:3] = 0.0  # the sensors' velocity: the base's linear part unknown
    got = FeetEKFState._no_slip_velocity(dyn, q, v0, (1.0, 0.0), r)
    np.testing.assert_allclose(got, v[:3], atol=1e-12)
    sole = FeetEKFState._no_slip_velocity(dyn, q, v0, (1.0, 0.0))
    omega = J[3:] @ v
    assert np.linalg.norm(J[:3, :3] @ (sole - v[:3])) == pytest.approx(np.linalg.norm(np.cross(omega, r[0])), rel=1e-9)
    with pytest.raises(ConfigError, match="contact_point='toe'"):
        StandingBalancePolicy(env, StandingConfig(state="feet_ekf", state_options={"contact_point": "toe"}))
