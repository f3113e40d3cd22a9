"""Applications (the top layer): the command lines, the demo and the hydraulic rig.

They may import every layer below (core, environments, controllers, agents); nothing imports them.

| command | module |
|---|---|
| ``hpe-demo`` | :mod:`humanoid_push_envs.apps.demo` |
| ``hpe-eval`` | :mod:`humanoid_push_envs.apps.evaluate` |
| ``hpe-wbc`` | :mod:`humanoid_push_envs.apps.wbc` |
| ``hpe-mpc`` | :mod:`humanoid_push_envs.apps.mpc_figures` |
| ``hpe-simple-models`` | :mod:`humanoid_push_envs.apps.simple_models` |
| ``hpe-agents`` | :mod:`humanoid_push_envs.apps.agents` |
| ``hpe-hydraulic-rig`` | :mod:`humanoid_push_envs.apps.hydraulic_rig` |
"""
