"""Simulation loops, contact read-out in the papers' frames, slip/lift-off detectors, rendering.

Importing this package selects headless OpenGL for MuJoCo's offscreen renderer: MuJoCo reads
``MUJOCO_GL`` once, when ``mujoco`` itself is first imported, so the variable has to be set
before that import. :func:`use_headless_gl` runs here, at ``sim`` import, because this file
imports nothing of MuJoCo; ``legval.sim.render`` also repairs the choice if ``mujoco`` was imported
before ``sim`` (see :func:`legval.sim.render.ensure_egl`).
"""

import os as _os


def use_headless_gl() -> str:
    """Set ``MUJOCO_GL=egl`` when it is unset (an explicit user choice is kept); return its value.

    EGL renders offscreen without a display (Mesa llvmpipe on a CPU-only machine, the GPU's
    driver elsewhere). The interactive viewer (``legval view``) uses GLFW directly and is not
    affected.
    """
    return _os.environ.setdefault("MUJOCO_GL", "egl")


use_headless_gl()


#: why the step-loop building blocks (functions of a MuJoCo model and data) are not checked at entry
#: (``legval.theory.validate.internal``): legval builds their arguments, and a check per call would
#: cost more than the step
MUJOCO_STATE = "a MuJoCo model/data/scene that legval built (a step-loop building block; its callers check)"
