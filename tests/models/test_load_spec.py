"""models.load_spec: a copy of one parse per process compiles to the model a fresh parse gives."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from legval.models import load_spec, model_path

FILES = ["two_link_leg.xml", "biped.xml", "biped_3d.xml"]


def _arrays(model: mujoco.MjModel) -> dict[str, np.ndarray]:
    """Every numpy array field of a compiled model (sizes, physics, names, drawing settings)."""
    out = {}
    for name in dir(model):
        if name.startswith("_"):
            continue
        value = getattr(model, name)
        if isinstance(value, np.ndarray):
            out[name] = value
    return out


@pytest.mark.parametrize("name", FILES)
def test_copy_compiles_to_the_fresh_parse(name: str) -> None:
    fresh = _arrays(mujoco.MjSpec.from_file(model_path(name)).compile())
    copied = _arrays(load_spec(name).compile())
    assert fresh.keys() == copied.keys()
    for field, value in fresh.items():
        # exact: the same XML must give the same model to the bit, or results would depend on caching
        assert np.array_equal(value, copied[field], equal_nan=True), f"{name}: {field} differs"
    assert len(fresh) > 100, "the comparison covers the model's arrays"
    a, b = mujoco.MjSpec.from_file(model_path(name)).compile(), load_spec(name).compile()
    drawing = [(m.vis.quality.shadowsize, m.vis.map.shadowclip, m.stat.extent, m.opt.timestep)
               for m in (a, b)]
    assert drawing[0] == drawing[1], f"{name}: drawing settings and options differ"


@pytest.mark.parametrize("name", FILES)
def test_edits_of_one_spec_do_not_reach_the_next(name: str) -> None:
    first = load_spec(name)
    first.option.timestep = 0.123
    first.geoms[0].size = [9.0, 9.0, 9.0]
    second = load_spec(name).compile()
    fresh = mujoco.MjSpec.from_file(model_path(name)).compile()
    assert second.opt.timestep == fresh.opt.timestep != 0.123
    assert np.array_equal(second.geom_size, fresh.geom_size)
