"""The interface every legval controller offers (a :class:`typing.Protocol`), so that one stepping
loop (:func:`legval.sim.loop.step_loop`) runs them all and a user's own controller plugs in.

A controller is called once per step, after ``mj_step1`` and before ``mj_step2``: it reads the
state in ``data`` and writes ``data.ctrl``. It records what it commanded, so a run can report how
much of the command was feedback; :meth:`Controller.reset` forgets those records (after the trial
controls of a pre-load, before the run).
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import mujoco


@runtime_checkable
class Controller(Protocol):
    """What :func:`legval.sim.loop.step_loop` and the pre-load searches call."""

    def control(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Write this step's ``data.ctrl`` from the state in ``data`` (called after ``mj_step1``).

        Raises:
            SimulationDivergedError: the control law has no answer at this state (e.g. a servo
                whose support lost contact); a walking run reports that as a fall.
        """
        ...

    def reset(self) -> None:
        """Forget the records of the controls so far (their torques, switches), not the law's state."""
        ...

    def feedback_share(self) -> float:
        """rms(feedback) / rms(total command) over the recorded controls (dimensionless; NaN
        before any; 0 for a law without feedback)."""
        ...


__all__ = ["Controller"]
