"""Test-only dynamics checks shared by the force-controller tests."""

from __future__ import annotations

import numpy as np


def constrained_forward(dyn, tau, contacts):
    """The model's own forward dynamics with the feet ``contacts`` fixed: (q̈ (nv,), their wrenches (n × 6))."""
    J = np.vstack([dyn.J_feet[i] for i in contacts])
    Jd = np.concatenate([dyn.Jdv_feet[i] for i in contacts])
    k = J.shape[0]
    K = np.block([[dyn.M, -J.T], [J, np.zeros((k, k))]])
    sol = np.linalg.solve(K, np.r_[dyn.S @ tau - dyn.N, -Jd])
    return sol[:dyn.nv], sol[dyn.nv:].reshape(len(contacts), 6)
