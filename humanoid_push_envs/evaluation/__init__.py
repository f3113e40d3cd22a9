"""Push-recovery evaluation protocol (thesis Tables 4.1 and 8.1): success-rate-vs-impulse curves and the
maximum recoverable impulse, with fixed seeds, from Python and the command line (``hpe-eval``)."""

from humanoid_push_envs.evaluation.protocol import PushScenario, SuccessRule, TrialRecord, run_trial
from humanoid_push_envs.evaluation.results import EvaluationResult
from humanoid_push_envs.evaluation.sweep import evaluate

__all__ = ["EvaluationResult", "PushScenario", "SuccessRule", "TrialRecord", "evaluate", "run_trial"]
