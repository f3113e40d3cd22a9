"""The CMP-balancing capture margin of the LIPM + flywheel model (thesis 3.3.2, Eqs. 3.19-3.26).

**Correction to Eq. (3.26).** With a = τ_max/(m g) and z = e^{ωT}, Eq. (3.24) reads
(ξ0 − δ⁺ − a) z² + 2 a z − a < 0, i.e. ξ0 − δ⁺ < a (z − 1)² / z² = a (1 − e^{−ωT})². The printed Eq. (3.26)
has a (e^{ωT} − 1)², which drops the 1/z² when solving (3.24) for ξ0 and overstates the margin about
four-fold for thesis72 (0.058 m against 0.0144 m). The closed-loop simulation of the bang-bang controller
(tests/test_simple_models_sim.py) falls for capture points between the two bounds, so the corrected
margin is the default; ``form="thesis"`` gives the printed one. A coast phase between the two torque
pulses does not help: with u·w = T_max² the product (1 − e^{−ωu})(1 − e^{−ωw}) peaks at u = w.
"""

from __future__ import annotations

import math

from humanoid_push_envs.core.errors import check_choice
from humanoid_push_envs.models.simple import SimpleModelParams


def t_max(p: SimpleModelParams) -> float:
    """Longest bang-bang half period that keeps |θ| ≤ θ_max, Eq. (3.23): √(I θ_max / τ_max) (s)."""
    if p.tau_max == 0:
        return 0.0
    return math.sqrt(p.flywheel_inertia * p.theta_max / p.tau_max)


MARGIN_FORMS = ("corrected", "thesis")


def cmp_margin(p: SimpleModelParams, form: str = "corrected") -> float:
    """How far CMP balancing moves the capture-point bound past each foot edge (m).

    ``"corrected"``: a (1 − e^{−ω T_max})², solved from Eq. (3.24); ``"thesis"``: a (e^{ω T_max} − 1)² as
    printed in Eq. (3.26). See the module docstring.
    """
    check_choice("form", form, MARGIN_FORMS)
    a = p.tau_max / (p.mass * p.gravity)
    z = math.exp(p.omega * t_max(p))
    return a * (1.0 - 1.0 / z) ** 2 if form == "corrected" else a * (z - 1.0) ** 2
