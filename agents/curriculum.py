"""The push-impulse curriculum of a training run (``curriculum:`` in a training config, :class:`CurriculumSpec`).

Every ``every`` env steps the callback sets each training env's push impulse range to the linear
interpolation between ``impulse_start`` and ``impulse_end`` at ``num_timesteps / (fraction ·
total_timesteps)`` (clipped to 1), through the envs' ``set_push_impulse_range`` (the next push draws from the
new range). The evaluation env keeps the config's own push settings. The current range is logged to
TensorBoard as ``curriculum/impulse_low`` and ``curriculum/impulse_high``.
"""

from __future__ import annotations

from stable_baselines3.common.callbacks import BaseCallback

from hpe_agents.config import CurriculumSpec


def impulse_range_at(spec: CurriculumSpec, timesteps: int, total_timesteps: int) -> tuple[float, float]:
    """The impulse range (N·s) after ``timesteps`` env steps of a ``total_timesteps`` run."""
    frac = min(1.0, timesteps / (spec.fraction * total_timesteps))
    (a0, b0), (a1, b1) = spec.impulse_start, spec.impulse_end
    return a0 + frac * (a1 - a0), b0 + frac * (b1 - b0)


class ImpulseCurriculum(BaseCallback):
    def __init__(self, spec: CurriculumSpec, total_timesteps: int):
        super().__init__()
        self.spec, self.total = spec, total_timesteps
        self._last = -spec.every
        self.current: tuple[float, float] | None = None

    def _apply(self) -> None:
        self.current = impulse_range_at(self.spec, self.num_timesteps, self.total)
        self.training_env.env_method("set_push_impulse_range", self.current)
        self.logger.record("curriculum/impulse_low", self.current[0])
        self.logger.record("curriculum/impulse_high", self.current[1])
        self._last = self.num_timesteps

    def _on_training_start(self) -> None:
        self._apply()

    def _on_step(self) -> bool:
        if self.num_timesteps - self._last >= self.spec.every:
            self._apply()
        return True
