"""COM state estimation with modeling error (thesis ch. 6): Kalman filters F_{i|j}, observability, the LQR
comparisons, and the feet-extension EKF."""

from hpe_baselines.estimation.kalman import ExtendedKalmanFilter, KalmanFilter
from hpe_baselines.estimation.models import PROCESS_MODELS, EstimatorModel, build_model, observability_rank

__all__ = ["PROCESS_MODELS", "EstimatorModel", "ExtendedKalmanFilter", "KalmanFilter", "build_model",
           "observability_rank"]
