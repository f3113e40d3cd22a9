"""Whole-body models and control (thesis ch. 5, 7.2-7.3): the Pinocchio robot model so far."""
