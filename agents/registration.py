"""The agents package's Gymnasium ids, registered through the ``humanoid_push_envs.envs`` entry-point group
(the env package calls every registered function at import and never imports this package itself)."""

from __future__ import annotations

import gymnasium as gym

#: Wrapper ids (not tested as plain envs: they take another id, see :mod:`hpe_agents.residual`).
WRAPPER_IDS: dict[str, str] = {
    "HumanoidPush/Residual-v0": "hpe_agents.residual:make_residual_env",
}


def register() -> None:
    """Register :data:`WRAPPER_IDS` with Gymnasium (idempotent)."""
    for env_id, entry_point in WRAPPER_IDS.items():
        if env_id not in gym.registry:
            gym.register(id=env_id, entry_point=entry_point, disable_env_checker=False)
