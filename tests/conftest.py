"""Shared test configuration.

``LEGVAL_SLOW_SCALE`` sizes the experiment-scale tests marked ``slow``: ``reduced`` (CI's
default, a few cases per check) or ``full``.
"""

import os

import pytest


@pytest.fixture(scope="session")
def slow_scale() -> str:
    """``"reduced"`` or ``"full"`` (from LEGVAL_SLOW_SCALE; default reduced)."""
    scale = os.environ.get("LEGVAL_SLOW_SCALE", "reduced")
    if scale not in ("reduced", "full"):
        raise ValueError(f"LEGVAL_SLOW_SCALE must be 'reduced' or 'full'; got {scale!r}")
    return scale
