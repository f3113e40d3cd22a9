"""SAC for residual agents: warm-up on the policy's own rollouts and a critic burn-in (SB3's SAC otherwise).

A residual agent that starts at its base (``zero_init``) loses that start twice in stock SAC: the first
``learning_starts`` steps act uniformly at random over the action space (for a task-space residual: full-scale
offsets of 2 m/s² and 40 N·m, which fell the robot), and from the first gradient step the actor climbs the
gradient of a critic that has not yet learnt anything. Residual policy learning (Silver et al. 2018, "Residual
Policy Learning") and residual RL for robot control (Johannink et al. 2019) train the critic first on the base's
own behaviour. Here, ``warmup="policy"``: the warm-up steps sample the current (zero-initialized) policy, the
base plus the actor's exploration noise; ``critic_burn_in`` = N: the actor and the entropy coefficient keep
learning rate 0 for the first N gradient steps, the critic alone learns the base's values.
"""

from __future__ import annotations

from stable_baselines3 import SAC

WARMUPS = ("uniform", "policy")


class ResidualSAC(SAC):
    """:class:`stable_baselines3.SAC` with ``warmup`` ("uniform": SB3's, or "policy") and ``critic_burn_in``
    (gradient steps with the actor and entropy coefficient frozen); with the defaults it is SB3's SAC."""

    def __init__(self, *args, warmup: str = "uniform", critic_burn_in: int = 0, **kwargs):
        if warmup not in WARMUPS:
            raise ValueError(f"warmup={warmup!r}; choose one of {WARMUPS}")
        if isinstance(critic_burn_in, bool) or not isinstance(critic_burn_in, int) or critic_burn_in < 0:
            raise ValueError(f"critic_burn_in={critic_burn_in!r} must be an integer >= 0 (gradient steps)")
        self.warmup, self.critic_burn_in = warmup, critic_burn_in
        super().__init__(*args, **kwargs)

    def _sample_action(self, learning_starts, action_noise=None, n_envs=1):
        # SB3 acts uniformly at random while num_timesteps < learning_starts; "policy": never
        return super()._sample_action(0 if self.warmup == "policy" else learning_starts, action_noise, n_envs)

    def _update_learning_rate(self, optimizers) -> None:
        super()._update_learning_rate(optimizers)
        if self._n_updates < self.critic_burn_in:  # Adam with lr 0 leaves the parameters where they are
            frozen = [self.actor.optimizer] + ([self.ent_coef_optimizer] if self.ent_coef_optimizer is not None
                                               else [])
            for opt in frozen:
                for group in opt.param_groups:
                    group["lr"] = 0.0
