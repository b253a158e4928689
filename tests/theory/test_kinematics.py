"""Inverse kinematics (1.22)-(1.24) of the two-link leg against forward kinematics (1.13)."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from legval.theory.errors import SingularConfigurationError, UnreachableFootError
from legval.theory.static_force import LegParams, forward_kinematics, inverse_kinematics

P = LegParams.uniform_rods(l1=0.15, l2=0.17, mu=0.2, h=0.24, M1max=43.0, M2max=8.6)


@pytest.mark.parametrize("gamma", [1, -1], ids=["gamma+1", "gamma-1"])
def test_ik_places_the_foot_on_the_plane(gamma):
    # round-off only: (1.22) is closed form, 1e-12 m is ~1e4 ulp of the 0.3 m lengths
    x = np.linspace(-0.999, 0.999, 41) * P.x_star
    c = inverse_kinematics(P, x, gamma)
    fx, fy = forward_kinematics(P, c.q1, c.q2)
    assert_allclose(fx, x, atol=1e-12, err_msg="foot x from FK(IK(x))")
    assert_allclose(fy, -P.h, atol=1e-12, err_msg="foot y from FK(IK(x))")


@pytest.mark.parametrize("gamma", [1, -1], ids=["gamma+1", "gamma-1"])
def test_gamma_fixes_sign_of_q2(gamma):
    # erratum: the printed text says q1; (1.22) gives sin q2 = -gamma A/(2 l1 l2)
    c = inverse_kinematics(P, np.linspace(-0.2, 0.2, 21), gamma)
    assert np.all(np.sign(c.q2) == -gamma), "sign of q2 must be -gamma"


def test_unreachable_and_singular_raise():
    with pytest.raises(UnreachableFootError, match=r"\(1.24\)"):
        inverse_kinematics(P, 0.5, 1)
    with pytest.raises(SingularConfigurationError, match="sin q2"):
        inverse_kinematics(P, P.x_star, 1)
