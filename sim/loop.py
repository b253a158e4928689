"""The one stepping loop of legval's controlled runs (the standing biped, the planar and the
spatial walk): ``mj_step1``, the run's ``before`` recorder, the controller
(:class:`legval.controllers.base.Controller`), ``mj_step2``, the divergence check, the run's
``after`` recorder and stop rule — in this order, every step. Each run keeps only what it
records and when it stops; the MuJoCo calls, the divergence rule and the handling of a
controller that loses its law (``SimulationDivergedError`` from ``control``) are here once.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable

import mujoco
import numpy as np

from legval.controllers.base import Controller
from legval.sim import MUJOCO_STATE
from legval.theory import validate
from legval.theory.errors import SimulationDivergedError


@validate.record
@dataclasses.dataclass(frozen=True)
class LoopEnd:
    """How :func:`step_loop` ended.

    Attributes:
        last: the index k of the last step begun (its ``after`` ran unless the controller raised).
        controller_error: the controller's SimulationDivergedError at step ``last`` (that step
            was not completed), or None.
    """

    last: int
    controller_error: SimulationDivergedError | None


@validate.internal(MUJOCO_STATE)
def check_finite(model: mujoco.MjModel, data: mujoco.MjData) -> None:
    """Raise SimulationDivergedError on NaN/Inf in qpos/qvel or any MuJoCo warning counted so far."""
    DivergenceCheck(model, data)()


@validate.internal(MUJOCO_STATE)
class DivergenceCheck:
    """:func:`check_finite` for one MjData, with its views made once (a run calls it every step).

    The common case (no warning counted, the sum of qpos and qvel finite, which every NaN or Inf
    makes non-finite) costs two float sums; anything else is examined entry by entry and warning
    by warning, and raises only on a NaN, an Inf or a warning (huge finite values whose sum
    overflows pass).
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        self.model, self.data = model, data
        self._warnings, self._qpos, self._qvel = data.warning.number, data.qpos, data.qvel

    def __call__(self) -> None:
        """Raise SimulationDivergedError on NaN/Inf in qpos/qvel or any MuJoCo warning so far."""
        qpos, qvel = self._qpos, self._qvel
        if not any(self._warnings.tolist()) and math.isfinite(sum(qpos.tolist()) + sum(qvel.tolist())):
            return
        if not self._warnings.any() and np.isfinite(qpos).all() and np.isfinite(qvel).all():
            return
        data = self.data
        bad = [name for name, w in mujoco.mjtWarning.__members__.items()
               if name != "mjNWARNING" and data.warning[w].number > 0]
        raise SimulationDivergedError(
            f"MuJoCo diverged at t={data.time:.6f} s (warnings {bad}, "
            f"qpos finite={bool(np.all(np.isfinite(qpos)))}): check the timestep and contact settings")


@validate.internal(MUJOCO_STATE)
def step_loop(model: mujoco.MjModel, data: mujoco.MjData, controller: Controller, n: int, *,
              after: Callable[[int], bool], before: Callable[[int], None] | None = None,
              controller_errors_end: bool = False) -> LoopEnd:
    """Run steps k = 0 … n (at most n + 1 steps) of ``controller`` on (model, data).

    Args:
        model, data: the MuJoCo model and its state, ready for the first step.
        controller: called after ``mj_step1`` of each step.
        n: the last step's index (count, ≥ 0).
        after: ``after(k)`` after ``mj_step2`` and the divergence check of step k records what the
            run keeps; True stops the loop after this step.
        before: ``before(k)`` after ``mj_step1``, before the control (the state the control sees).
        controller_errors_end: a SimulationDivergedError from the controller ends the loop
            (returned in :class:`LoopEnd`) instead of propagating.

    Raises:
        SimulationDivergedError: NaN/Inf or a MuJoCo warning (:class:`DivergenceCheck`), or the
            controller's, unless ``controller_errors_end``.
    """
    diverged = DivergenceCheck(model, data)
    step1, step2, control = mujoco.mj_step1, mujoco.mj_step2, controller.control
    k = 0
    for k in range(n + 1):
        step1(model, data)
        if before is not None:
            before(k)
        try:
            control(model, data)
        except SimulationDivergedError as exc:
            if not controller_errors_end:
                raise
            return LoopEnd(k, exc)
        step2(model, data)
        diverged()
        if after(k):
            break
    return LoopEnd(k, None)


__all__ = ["DivergenceCheck", "LoopEnd", "check_finite", "step_loop"]
