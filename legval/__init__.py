"""legval: two classic analytic results of walking-robot mechanics checked in MuJoCo.

The public face. Everything a user needs is importable from here, and these names stay stable
across internal moves::

    from legval import LegParams, max_friction, friction_bound        # Bolotnik & Kumakshev (1997)
    from legval import BipedParams                                    # Beletsky & Golubitskaya
    from legval import simulate_static, simulate_standing, simulate_walking, envs
    from legval import simulate_spatial_walking                       # the spatial walk (§5, end)
    from legval import RobotLeg                                       # a robot's own MJCF leg
    from legval import design_leg, DesignSpec, plot_friction          # a designer's workflow
    from legval import friction_bound_heavy, StaticCase               # the bound with weight; batch runs

A designer's workflow (docs/design.md, run by the tests): describe the leg family and the stance
in a :class:`DesignSpec` (SI units), let :func:`design_leg` choose the knee bend γ, the shank l2,
the knee limit M2⁰ and the stance [x0, x0 + s] that maximize the guaranteed traction min F*, and
draw the chosen leg with :func:`plot_friction`.

The analytic names come from :mod:`legval.theory` (numpy/scipy only), the simulation names
(``simulate_*``, ``envs``) import MuJoCo; every name is loaded on first use (``from legval import X``
and ``legval.X`` alike), so ``import legval`` imports none of numpy, scipy or MuJoCo and
``legval --help`` stays light. Every error raised on bad input or a failed run is a subclass of
:class:`LegvalError` (a :class:`ValueError`).

Layers, each importing only those before it: ``legval.theory`` -> ``legval.models`` ->
``legval.controllers`` -> ``legval.sim`` -> ``legval.experiments`` -> ``legval`` (this face,
``legval.cli``).
"""

from __future__ import annotations

import importlib
from importlib.machinery import PathFinder as _PathFinder
from pathlib import Path as _Path
from typing import Any

# From a source checkout put first on sys.path (``python -m pytest`` or ``python -m legval`` in the
# repository root), this folder shadows the installed package; the layers are then the sibling
# folders of the checkout (theory/, models/, ...), found by the finder below for exactly the
# subpackages pyproject.toml's package-dir names — so ``legval.tests`` or ``legval.legval`` do not
# import, and ``legval.__path__`` stays this folder alone (``pkgutil.walk_packages`` ends).
# Installed (wheel or editable), the layers come from the install and nothing is added.
_CHECKOUT = _Path(__file__).resolve().parent.parent
#: legval's subpackages and their folders in a checkout (pyproject.toml's package-dir)
_LAYERS = ("theory", "models", "controllers", "sim", "experiments", "docs")


class _CheckoutLayers:
    """A meta-path finder: ``legval.<layer>`` from the checkout's ``<layer>/`` folder (docs/, which has
    no ``__init__.py``, as a namespace package), nothing else."""

    @staticmethod
    def find_spec(fullname: str, path: object = None, target: object = None) -> Any:
        # asked for every import: nothing may be imported here (importlib.machinery imported inside
        # would come back to this finder before it is in sys.modules, without end)
        head, _, layer = fullname.partition(".")
        if head != "legval" or layer not in _LAYERS:
            return None
        return _PathFinder.find_spec(fullname, [str(_CHECKOUT)])


if (_CHECKOUT / "pyproject.toml").is_file() and (_CHECKOUT / "theory" / "__init__.py").is_file():
    import sys as _sys

    if not any(isinstance(f, type) and f.__name__ == "_CheckoutLayers" for f in _sys.meta_path):
        _sys.meta_path.insert(0, _CheckoutLayers)

from legval.sim import use_headless_gl  # noqa: E402  (sets MUJOCO_GL=egl, when unset, before MuJoCo is imported)

use_headless_gl()

#: name -> (module, attribute or None for the module itself), imported on first access: every public
#: name, so ``import legval`` imports no numpy, scipy or MuJoCo (the command line installs its signal
#: handling before the heavy imports, ``legval.cli``)
_LAZY: dict[str, tuple[str, str | None]] = {
    **{error: ("legval.theory.errors", error) for error in (
        "InfeasibleTorqueLimitsError", "InvalidParameterError", "LegvalError", "LiftOffAtStartError",
        "ModelError", "SimulationDivergedError", "SingularConfigurationError", "UnreachableFootError")},
    "BipedParams": ("legval.theory.standing", "BipedParams"),
    "LegParams": ("legval.theory.static_force", "LegParams"),
    "friction_bound": ("legval.theory.static_force", "friction_bound"),
    "friction_bound_heavy": ("legval.theory.static_force", "friction_bound_heavy"),
    "max_friction": ("legval.theory.static_force", "max_friction"),
    "simulate_static": ("legval.sim.static", "simulate_static"),
    "simulate_standing": ("legval.sim.biped", "simulate_standing"),
    "simulate_walking": ("legval.sim.walking", "simulate_walking"),
    "simulate_spatial_walking": ("legval.sim.spatial_walking", "simulate_spatial_walking"),
    "envs": ("legval.sim.envs", None),
    "RobotLeg": ("legval.sim.robot_leg", "RobotLeg"),
    "StaticCase": ("legval.sim.batch", "StaticCase"),
    "design_leg": ("legval.experiments.leg.design", "design_leg"),
    "DesignSpec": ("legval.experiments.leg.design", "DesignSpec"),
    "plot_friction": ("legval.experiments.leg.plot", "plot_friction"),
}


def _version() -> str:
    from importlib import metadata

    try:
        return metadata.version("legval")
    except metadata.PackageNotFoundError:  # pragma: no cover - running from a source tree
        return "0+unknown"


#: the public names: every lazily loaded one, and the version
__all__ = sorted([*_LAZY, "__version__"])


def __getattr__(name: str) -> Any:
    if name == "__version__":
        globals()[name] = value = _version()
        return value
    if name in _LAZY:
        module, attr = _LAZY[name]
        value = importlib.import_module(module)
        if attr is not None:
            value = getattr(value, attr)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'legval' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY) | {"__version__"})
