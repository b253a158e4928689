"""Bindings: a compiled model's ids (bodies, joints, geoms, sites, actuators) looked up by name
once, here in ``models/``, and cached with the model. Controllers, runs and experiments take their
ids from a binding (``legval.models.leg.bind``, ``legval.models.biped.bind``,
``legval.models.biped_3d.bind``), never from MJCF names — so a model whose names differ needs a
binding of its own and nothing else (as :mod:`legval.models.robot_leg` binds a robot's file).
"""

from __future__ import annotations

import weakref
from collections.abc import Callable
from typing import TypeVar

import mujoco

T = TypeVar("T")

#: model → {binding factory: its binding}; an entry goes with its model
_CACHE: weakref.WeakKeyDictionary[mujoco.MjModel, dict[Callable, object]] = weakref.WeakKeyDictionary()


def cached(model: mujoco.MjModel, make: Callable[[mujoco.MjModel], T]) -> T:
    """``make(model)``, computed once per model (the names of a compiled model do not change)."""
    per_model = _CACHE.setdefault(model, {})
    if make not in per_model:
        per_model[make] = make(model)
    return per_model[make]  # type: ignore[return-value]


def qpos_address(model: mujoco.MjModel, joint: str) -> int:
    """qpos address of a named joint."""
    return int(model.jnt_qposadr[model.joint(joint).id])


def dof_address(model: mujoco.MjModel, joint: str) -> int:
    """qvel/dof address of a named joint (the first dof of a free joint)."""
    return int(model.jnt_dofadr[model.joint(joint).id])


__all__ = ["cached", "dof_address", "qpos_address"]
