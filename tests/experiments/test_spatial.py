"""``legval spatial`` (legval.experiments.biped.spatial): the bodies, the legs' speed limit, the rows
of refused walks and the command line. The walks themselves are measured by the command (its
targets are in its summary), the short walk against theory by tests/sim/test_spatial_walking.py."""

from __future__ import annotations

import math

import pytest

from legval.experiments.biped import spatial
from legval.experiments.biped.cases import SPATIAL_BODIES, spatial_body
from legval.experiments.commands import build_parser
from legval.experiments.common.rows import Status
from legval.models.biped_3d import leg_length_limits
from legval.theory import spatial_walking, walking
from legval.theory.errors import UnreachableFootError


@pytest.mark.parametrize("body", list(SPATIAL_BODIES))
def test_bodies_are_the_stated_types_inside_the_region(body):
    params, omega0 = spatial_body(body)
    j, delta, h = params.nondimensional()
    want_j, want_delta, want_h, frac = SPATIAL_BODIES[body]
    # J_C = (j − 1)Mρ², d = δρ, H = hρ: rounding only
    assert (j, delta, h) == pytest.approx((want_j, want_delta, want_h), rel=1e-12)
    assert params.H == pytest.approx(params.rho, rel=1e-12), "H = ρ for every body"
    law = params.replace(J_C=0.0)
    w = omega0 * law.time_scale
    assert w == pytest.approx(frac * walking.boundary(1.0, delta, h).omega_switch, rel=1e-12)
    expected = {"1": walking.ControlType.ONE, "4": walking.ControlType.FOUR}
    assert spatial_walking.control_type(delta, h) is expected.get(body, walking.ControlType.ONE)


@pytest.mark.parametrize("body", ["1", "4"])
def test_speed_limit_is_where_the_support_leg_reaches_its_length_limit(body):
    params, omega0 = spatial_body(body)
    v = spatial.speed_limit(body)
    longest = leg_length_limits(params)[1] - 0.01
    # the gait at the limit puts the support leg at exactly that length (rounding: 1e-12)
    g = spatial_walking.gait(params, omega0, v * (1 - 1e-9), leg_length_max=longest)
    assert g.leg_length_max == pytest.approx(longest, rel=1e-8)
    with pytest.raises(UnreachableFootError, match="length limit"):
        spatial_walking.gait(params, omega0, v * (1 + 1e-6), leg_length_max=longest)
    # the full sweep stays below it, and goes past the 1 m/s of the targets
    assert max(spatial.SPEEDS["full"][body]) < v and v > 1.0


def test_a_walk_the_legs_cannot_reach_is_an_error_row():
    row = spatial.evaluate(spatial.Case("1", 1.05 * spatial.speed_limit("1"), 2))
    assert row.status is Status.ERROR and "UnreachableFootError" in row.error
    assert math.isnan(row.period_sim_s) and row.n_switches == 0
    # the theory columns are filled all the same (a = speed·T/4)
    assert row.foot_offset_m == pytest.approx(row.speed_asked_m_s * row.period_theory_s / 4, rel=1e-12)


def test_command_is_registered_with_its_options():
    argv = ["spatial", "--full", "--jobs", "1", "--out", "x"]
    args = build_parser(argv).parse_args(argv)
    assert args._module == "legval.experiments.biped.spatial"
    assert args.full and args.jobs == 1 and args.out == "x"
