"""Walking with PR-MPC on the humanoid (thesis 4.3.7, 4.6.2-4.6.3, 5.6.5): the reference walker."""
