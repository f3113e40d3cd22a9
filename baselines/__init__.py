"""Model-based controllers and reference policies, independent of Gymnasium where possible."""
