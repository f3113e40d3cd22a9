"""The rectangle's contact wrench cone (ContactForceConfig.torsion="cwc"; Caron, Pham, Nakamura, ICRA 2015) against
its definition: the wrenches that four corner forces within the friction pyramid give."""

import numpy as np
import pytest
from scipy.optimize import linprog

from hpe_baselines.wbc.contact_forces import ContactForceConfig, ContactForceSolver
from humanoid_push_envs.core.errors import ConfigError

LX, LY, MU = 0.11, 0.06, 0.8
CORNERS = np.array([[sx * LX, sy * LY] for sx in (1, -1) for sy in (1, -1)])


def _rows(torsion="cwc"):
    solver = ContactForceSolver(ContactForceConfig(foot_half_length=LX, foot_half_width=LY, friction=MU,
                                                   min_normal_force=0.0, torsion=torsion))
    return solver.inequalities(np.eye(3)[None])


def _wrench(corner_forces):
    """(f, m about the sole centre) of forces (4, 3) at the corners."""
    f = corner_forces.sum(axis=0)
    fz = corner_forces[:, 2]
    m = np.array([CORNERS[:, 1] @ fz, -CORNERS[:, 0] @ fz,
                  CORNERS[:, 0] @ corner_forces[:, 1] - CORNERS[:, 1] @ corner_forces[:, 0]])
    return np.r_[f, m]


def _extreme_yaw(w, sign):
    """max (sign=1) or min (sign=-1) of m_z over corner forces in the pyramid μ/√2 with the wrench's f, m_x, m_y."""
    mu = MU / np.sqrt(2)
    n = 12  # (f_x, f_y, f_z) per corner
    A_eq, b_eq = np.zeros((5, n)), np.r_[w[:3], w[3:5]]
    for i, (x, y) in enumerate(CORNERS):
        A_eq[0:3, 3 * i:3 * i + 3] = np.eye(3)
        A_eq[3, 3 * i + 2], A_eq[4, 3 * i + 2] = y, -x
    A_ub, b_ub = [], []
    for i in range(4):
        for axis in (0, 1):
            for s in (1, -1):
                row = np.zeros(n)
                row[3 * i + axis], row[3 * i + 2] = s, -mu
                A_ub.append(row)
                b_ub.append(0.0)
    c = np.zeros(n)
    for i, (x, y) in enumerate(CORNERS):
        c[3 * i], c[3 * i + 1] = -y, x  # m_z = Σ x f_y − y f_x
    res = linprog(-sign * c, A_ub=np.array(A_ub), b_ub=b_ub, A_eq=A_eq, b_eq=b_eq,
                  bounds=[(None, None), (None, None), (0, None)] * 4, method="highs")
    assert res.status == 0
    return float(c @ res.x)


def _yaw_interval(B, c, w):
    """The m_z interval the rows B w ≤ c leave for the wrench's other five components."""
    yaw, slack = B[:, 5], c - B[:, :5] @ w[:5]
    up, down = yaw > 0, yaw < 0
    return float(np.max(slack[down] / yaw[down])), float(np.min(slack[up] / yaw[up]))


def test_every_wrench_of_the_corner_forces_is_inside():
    B, c = _rows()
    rng = np.random.default_rng(0)
    mu = MU / np.sqrt(2)
    for _ in range(2000):
        fz = rng.uniform(0, 300, 4) * (rng.uniform(size=4) < 0.8)  # some corners unloaded
        ft = rng.uniform(-1, 1, (4, 2)) * mu * fz[:, None]
        w = _wrench(np.column_stack([ft, fz]))
        assert np.all(B @ w <= c + 1e-9 * (1 + np.abs(w).max()))


def test_the_yaw_bounds_are_tight():
    # for (f, m_x, m_y) that corner forces can give, the rows' m_z interval is the LP's exactly
    B, c = _rows()
    rng = np.random.default_rng(1)
    mu = MU / np.sqrt(2)
    for _ in range(60):
        fz = rng.uniform(10, 300, 4)
        ft = rng.uniform(-1, 1, (4, 2)) * mu * fz[:, None]
        w = _wrench(np.column_stack([ft, fz]))
        lo, hi = _yaw_interval(B, c, w)
        assert hi == pytest.approx(_extreme_yaw(w, 1), abs=1e-6)
        assert lo == pytest.approx(_extreme_yaw(w, -1), abs=1e-6)


def test_no_yaw_moment_at_a_corner_and_the_most_at_the_centre():
    B, c = _rows()
    fz = 500.0
    mu = MU / np.sqrt(2)

    def interval(cop):
        return _yaw_interval(B, c, np.array([0, 0, fz, fz * cop[1], -fz * cop[0], 0.0]))

    lo, hi = interval((LX, LY))  # loaded on one corner: one contact point, no torsional friction
    assert lo == pytest.approx(0.0, abs=1e-9) and hi == pytest.approx(0.0, abs=1e-9)
    lo, hi = interval((0.0, 0.0))
    assert hi == pytest.approx(mu * (LX + LY) * fz) and lo == pytest.approx(-hi)
    lo, hi = interval((LX, 0.0))  # on the front edge: a line contact of length 2 d_y
    assert hi == pytest.approx(mu * LY * fz)
    # the default bound ignores the COP: the same at the corner as at the centre
    Bd, cd = _rows("half_size")
    w = np.array([0, 0, fz, fz * LY, -fz * LX, mu * min(LX, LY) * fz])
    assert np.all(Bd @ w <= cd + 1e-9)


def test_torsion_must_be_a_known_bound():
    with pytest.raises(ConfigError, match="torsion"):
        ContactForceConfig(torsion="box")

