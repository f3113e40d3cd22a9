"""The robot's left-right (sagittal-plane) mirror symmetry as signed permutations of its vectors.

The mirror is the reflection S = diag(1, -1, 1) of the world about its x-z plane (the robot's sagittal plane
at the home pose: x forward, y left, z up), applied to the robot too: the left leg becomes the right one. A
vector quantity v (a position, a linear velocity or acceleration, a force) mirrors to S v; a pseudovector w (an
angular velocity, a torque, an angular momentum) to det(S) S w = -S w, i.e. (-w_x, w_y, -w_z). A hinge joint's
rotation by q about axis a mirrors to a rotation by q about -S a, so joint j's angle mirrors onto its partner
j' (``l_`` <-> ``r_``, itself for the torso) as q_j' = s q_j, with s = a_j' · (-S a_j) = ±1 read from the model's
world-frame axes at the home pose; joint velocities and joint torques mirror with the same signs.

Every map here is a :class:`SignedPermutation` M (x -> sign * x[index]); each is an involution (M M = I),
checked at construction. A symmetric policy, symmetric data augmentation or a symmetry test uses them:
``observation_mirror(env)`` for any MuJoCo env of the suite, ``env_joint_mirror(env)`` for its per-joint actions
(every action mode is per joint, in ``env.joint_names`` order) and :func:`state_mirror` for ``qpos``/``qvel``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from humanoid_push_envs.core.errors import ConfigError

#: S of a vector and -S of a pseudovector, componentwise (x, y, z).
VECTOR_SIGNS = (1.0, -1.0, 1.0)
PSEUDOVECTOR_SIGNS = (-1.0, 1.0, -1.0)
#: A rotation quaternion (w, x, y, z) mirrors with its axis, a pseudovector: (w, -x, y, -z).
QUATERNION_SIGNS = (1.0, -1.0, 1.0, -1.0)


@dataclass(frozen=True)
class SignedPermutation:
    """x -> sign * x[..., index]: a mirror map of a flat vector (NumPy arrays or torch tensors, batched on the
    leading axes). Must be an involution: index[index] = identity and sign * sign[index] = 1."""

    index: tuple[int, ...]
    sign: tuple[float, ...]

    def __post_init__(self) -> None:
        idx, sgn = np.asarray(self.index), np.asarray(self.sign, dtype=float)
        n = idx.shape[0]
        if sgn.shape != (n,) or sorted(idx.tolist()) != list(range(n)):
            raise ConfigError(f"a mirror map needs a permutation of 0..{n - 1} and {n} signs; got index "
                              f"{self.index!r}, sign {self.sign!r}")
        if not np.all(np.isin(sgn, (-1.0, 1.0))):
            raise ConfigError(f"mirror signs must be +1 or -1, got {self.sign!r}")
        if not (np.array_equal(idx[idx], np.arange(n)) and np.all(sgn * sgn[idx] == 1.0)):
            raise ConfigError("a mirror map must be its own inverse (mirroring twice is the identity)")

    @property
    def size(self) -> int:
        return len(self.index)

    def __call__(self, x: Any) -> Any:
        if hasattr(x, "new_tensor"):  # torch, without importing it
            return x[..., list(self.index)] * x.new_tensor(self.sign)
        x = np.asarray(x)
        return x[..., list(self.index)] * np.asarray(self.sign, dtype=x.dtype if x.dtype.kind == "f" else float)

    @classmethod
    def concat(cls, parts: list[SignedPermutation]) -> SignedPermutation:
        """The block-diagonal map of ``parts`` (for consecutive groups of a vector)."""
        index: list[int] = []
        sign: list[float] = []
        for p in parts:
            start = len(index)
            index += [start + i for i in p.index]
            sign += list(p.sign)
        return cls(tuple(index), tuple(sign))

    @classmethod
    def signs(cls, signs: tuple[float, ...]) -> SignedPermutation:
        """No permutation, only signs."""
        return cls(tuple(range(len(signs))), tuple(signs))

    @classmethod
    def swapped(cls, signs: tuple[float, ...]) -> SignedPermutation:
        """Two consecutive groups of ``len(signs)`` entries that mirror onto each other, entry i of one onto entry
        i of the other with sign ``signs[i]`` (e.g. the left and right foot F/T sensors)."""
        n = len(signs)
        return cls(tuple(range(n, 2 * n)) + tuple(range(n)), tuple(signs) * 2)


def _partner(name: str) -> str:
    for a, b in (("l_", "r_"), ("r_", "l_")):
        if name.startswith(a):
            return b + name[len(a):]
    return name


def joint_mirror(model: mujoco.MjModel, joint_names: tuple[str, ...], home_qpos: np.ndarray,
                 tol: float = 1e-6) -> SignedPermutation:
    """The mirror of per-joint vectors (angles, velocities, torques, per-joint actions) in ``joint_names`` order,
    from the joints' world-frame axes at ``home_qpos``; a ConfigError names a joint without a mirror partner
    or whose partner's axis is not the mirror image of its own (a model that is not left-right symmetric)."""
    data = mujoco.MjData(model)
    data.qpos[:] = home_qpos
    mujoco.mj_kinematics(model, data)
    pos = {n: i for i, n in enumerate(joint_names)}
    index, sign = [], []
    for name in joint_names:
        other = _partner(name)
        if other not in pos:
            raise ConfigError(f"joint {name!r} has no mirror partner {other!r} among the model's joints")
        a = data.xaxis[model.joint(name).id]
        b = data.xaxis[model.joint(other).id]
        s = float(b @ (np.asarray(PSEUDOVECTOR_SIGNS) * a))  # a_j' · (-S a_j)
        if abs(abs(s) - 1.0) > tol:
            raise ConfigError(f"joint {other!r}'s axis {np.round(b, 6).tolist()} is not the mirror image of "
                              f"{name!r}'s {np.round(a, 6).tolist()} (up to sign): the model is not left-right "
                              f"symmetric")
        index.append(pos[other])
        sign.append(float(np.sign(s)))
    return SignedPermutation(tuple(index), tuple(sign))


def env_joint_mirror(env: Any) -> SignedPermutation:
    """:func:`joint_mirror` of a MuJoCo env of the suite (its generated model, joint order and home pose)."""
    u = env.unwrapped
    if not all(hasattr(u, a) for a in ("model", "joint_names", "desc")):
        raise ConfigError(f"mirror maps need a MuJoCo humanoid env of the suite; {type(u).__name__} has no generated "
                          f"humanoid")
    return joint_mirror(u.model, u.joint_names, u.desc.home_qpos)


def _group_mirrors(joints: SignedPermutation) -> dict[str, SignedPermutation]:
    return {"joint_pos": joints, "joint_vel": joints, "joint_torque": joints,
            "imu_quat": SignedPermutation.signs(QUATERNION_SIGNS),
            "imu_gyro": SignedPermutation.signs(PSEUDOVECTOR_SIGNS),
            "imu_accel": SignedPermutation.signs(VECTOR_SIGNS),
            "command": SignedPermutation.signs((1.0,)),  # Walk-v0's forward speed
            "base_action": joints}  # the residual wrapper's observed base action (per joint)


#: An F/T sensor's (force, torque) in its foot frame; the left and right ones mirror onto each other.
_WRENCH_SIGNS = VECTOR_SIGNS + PSEUDOVECTOR_SIGNS


def layout_mirror(names_sizes: list[tuple[str, int]], joints: SignedPermutation,
                  extra: dict[str, SignedPermutation] | None = None) -> SignedPermutation:
    """The mirror of a flat observation with groups ``names_sizes`` (in order). Known groups: the sensor
    groups of :mod:`humanoid_push_envs.sensors`, ``command``, ``base_action``; ``extra`` adds or replaces
    rules. A group without a rule is a ConfigError naming it."""
    rules = {**_group_mirrors(joints), **(extra or {})}
    names = [n for n, _ in names_sizes]
    sizes = dict(names_sizes)
    parts: list[SignedPermutation] = []
    i = 0
    while i < len(names):
        name = names[i]
        if name == "ft_l" and i + 1 < len(names) and names[i + 1] == "ft_r":
            parts.append(SignedPermutation.swapped(_WRENCH_SIGNS))
            i += 2
            continue
        if name not in rules:
            raise ConfigError(f"no mirror rule for observation group {name!r} (known: {sorted(rules)}, and "
                              f"'ft_l' directly followed by 'ft_r')")
        if rules[name].size != sizes[name]:
            raise ConfigError(f"observation group {name!r} has {sizes[name]} entries; its mirror rule has "
                              f"{rules[name].size}")
        parts.append(rules[name])
        i += 1
    return SignedPermutation.concat(parts)


def observation_mirror(env: Any, extra: dict[str, SignedPermutation] | None = None) -> SignedPermutation:
    """The mirror of ``env``'s observation (a MuJoCo env of the suite, wrapped or not: its ``obs_layout``)."""
    layout = env.get_wrapper_attr("obs_layout")
    groups = [(n, layout[n].stop - layout[n].start) for n in layout.names]
    return layout_mirror(groups, env_joint_mirror(env), extra)


def state_mirror(joints: SignedPermutation, qpos: np.ndarray, qvel: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The mirrored ``(qpos, qvel)`` of a floating-base robot: free joint (position, quaternion w x y z; linear
    velocity in the world frame, angular velocity in the body frame, MuJoCo's convention), then the joints."""
    qp, qv = np.array(qpos, dtype=float), np.array(qvel, dtype=float)
    qp[:3] *= VECTOR_SIGNS
    qp[3:7] *= QUATERNION_SIGNS
    qp[7:] = joints(qp[7:])
    qv[:3] *= VECTOR_SIGNS
    qv[3:6] *= PSEUDOVECTOR_SIGNS
    qv[6:] = joints(qv[6:])
    return qp, qv
