"""RL agents (stable-baselines3 + torch): training, evaluation and residual wrappers.

Install with the ``rl`` extra (``pip install -e ".[rl]"``, torch 2.13.0 exactly).
"""
