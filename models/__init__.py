"""Canonical MJCF models (``two_link_leg.xml``, ``biped.xml``, ``biped_3d.xml``) and MjSpec builders."""

import threading
from functools import cache
from importlib import resources

import mujoco


def model_path(name: str) -> str:
    """Absolute path of a canonical MJCF file shipped in this package, e.g. ``"two_link_leg.xml"``."""
    return str(resources.files(__package__).joinpath(name))


#: held while the parse is read by a copy: worker threads (the friction section's) build models at once
_COPYING = threading.Lock()


@cache
def _parsed(name: str) -> mujoco.MjSpec:
    return mujoco.MjSpec.from_file(model_path(name))


def load_spec(name: str) -> mujoco.MjSpec:
    """A fresh :class:`mujoco.MjSpec` of the canonical MJCF file ``name``, the caller's to edit.

    The file is parsed once per process and each call returns a copy of that parse
    (``MjSpec.copy``), which compiles to the same model as a fresh ``MjSpec.from_file``
    (``tests/models/test_load_spec.py``) at a twentieth of the cost: measured 0.03 ms against
    0.55 ms for the leg's file, which the friction section builds about 1 700 times. Copies are
    made one at a time, so threads never read the shared parse together.
    """
    with _COPYING:
        return _parsed(name).copy()
