"""The pelvis's linear velocity from the loaded feet's kinematics and the pelvis IMU's accelerometer.

Leg kinematics give the base velocity only while the loaded feet stay put (``SensorState``'s no-slip solve):
when a stance foot slides or spins — as it does under the swing of a large recovery step (README: stepping,
estimated state) — the no-slip velocity takes the foot's slip for the body's motion, up to 0.25 m/s off.
The accelerometer measures the body's motion whatever the feet do. This filter fuses the two, the standard
fusion of legged-robot state estimation (e.g. Bloesch et al., "State estimation for legged robots", RSS 2012),
here in its steady-state form, a complementary filter over the world-frame velocity (m/s):

    v⁻ = v̂ₖ₋₁ + (R a_imu + g) T           (predict: the accelerometer's specific force, gravity added back)
    v̂ₖ = v⁻ + k (v_kin − v⁻),  k = T / (τ + T)

``τ`` (s) is the time constant over which the kinematic velocity corrects the inertial one: the
measurement-to-process noise ratio of the Kalman filter whose steady-state gain k is (a random walk driven by
the accelerometer's error, measured by the kinematics). A slip that lasts t reaches the estimate by
1 − e^(−t/τ) of itself (63 % for t = τ); an accelerometer bias b costs b·τ of velocity in the steady state.

A slip or an impact makes the kinematic velocity jump by up to 1-2 m/s for a few ticks (traced: a pushed walker's
stance foot), and a linear correction would carry a share of that into v̂ for about τ. So the correction is robust
(Huber): an innovation ‖v_kin − v⁻‖ beyond ``slip_speed`` (m/s) counts as a slip and is scaled down to that length.
Below it the filter is the linear one above; the kinematics then correct at most slip_speed / (τ + T) m/s² of
accelerometer error (0.5 m/s² for the defaults), the largest bias the estimate does not drift away from.

Not in the thesis (the Primus's 6.6 estimator fuses no IMU acceleration).
"""

from __future__ import annotations

import numpy as np

from humanoid_push_envs.core.constants import GRAVITY
from humanoid_push_envs.core.errors import check_range

_G = np.array([0.0, 0.0, -GRAVITY])


class InertialVelocityFilter:
    """World-frame base velocity v̂ from the kinematic velocity and the accelerometer (the module's filter).

    ``tau`` (s, in (0, 10]): the correction's time constant; ``dt`` (s, > 0): the update interval; ``slip_speed``
    (m/s, in (0, 10], or None: a linear correction): the innovation length beyond which it is scaled down.
    """

    def __init__(self, tau: float, dt: float, slip_speed: float | None = 0.1):
        check_range("fusion_time", tau, 0.0, 10.0, lo_open=True)
        check_range("dt", dt, 0.0, 1.0, lo_open=True)
        if slip_speed is not None:
            check_range("slip_speed", slip_speed, 0.0, 10.0, lo_open=True)
        self.slip_speed = None if slip_speed is None else float(slip_speed)
        self.tau, self.dt = float(tau), float(dt)
        self.gain = self.dt / (self.tau + self.dt)
        self.v: np.ndarray | None = None

    def reset(self) -> None:
        self.v = None

    def update(self, v_kin: np.ndarray, R: np.ndarray, accel: np.ndarray) -> np.ndarray:
        """One step: ``v_kin`` (3,) the kinematic velocity (world, m/s), ``R`` (3, 3) the IMU's orientation
        (IMU to world), ``accel`` (3,) the accelerometer's specific force in the IMU frame (m/s²). Returns v̂
        (world, m/s); the first call after a reset returns ``v_kin``."""
        if self.v is None:
            self.v = np.array(v_kin, dtype=float)
        else:
            pred = self.v + (R @ accel + _G) * self.dt
            innovation = v_kin - pred
            size = float(np.linalg.norm(innovation))
            if self.slip_speed is not None and size > self.slip_speed:  # a slip: its direction, not its size
                innovation *= self.slip_speed / size
            self.v = pred + self.gain * innovation
        return self.v.copy()
