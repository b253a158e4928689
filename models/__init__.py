"""Canonical MJCF models (``two_link_leg.xml``, ``biped.xml``, ``biped_3d.xml``) and MjSpec builders."""

from importlib import resources


def model_path(name: str) -> str:
    """Absolute path of a canonical MJCF file shipped in this package, e.g. ``"two_link_leg.xml"``."""
    return str(resources.files(__package__).joinpath(name))
