"""sim.spatial_walking: typed errors, determinism, and a short walk at speed against theory."""

from __future__ import annotations

import math

import numpy as np
import pytest

from legval.models.biped_3d import SPATIAL_CONTACT
from legval.sim.spatial_walking import simulate_spatial_walking
from legval.theory.errors import InvalidParameterError, ModelError, UnreachableFootError
from legval.theory.standing import BipedParams

#: a small body (ρ = 0.1 m: T_s = 0.1 s) so a walk takes seconds; δ = 0.5, h = 1 as legval spatial's
#: type-1° body
SMALL = BipedParams(10.0, 0.1, 0.0, 0.05, 0.1)
W0 = 0.2 / SMALL.time_scale
#: dt and foot radius scaled with ρ from legval spatial's (0.1 ms, 0.5 mm at ρ = 0.4 m): the same step
#: error per unit τ and the same foot rolling r/H
CI_KW = {"contact": SPATIAL_CONTACT.replace(timestep=5e-5, solref=(2.5e-4, 1.0), foot_radius=1.25e-4)}


def test_short_walk_at_speed_follows_theory() -> None:
    speed = 0.25                        # Froude-similar to 0.5 m/s at ρ = 0.4 m
    r = simulate_spatial_walking(SMALL, W0, speed, 3, **CI_KW)   # 3: one full cycle after the start
    assert not r.fell and r.n_switches == 3
    # the targets of legval spatial: period within 0.5 % of theory.walking.period (j = 1), mean
    # forward speed within 1 % of the asked one; measured there (ρ = 0.4 m, 22 switches, type 1°)
    # −0.02 … −0.14 % and −0.64 … +0.02 %: MuJoCo's first-order step (both about halve at half the
    # step) and the rolling foot (docs/contact-model.md, "Spatial biped")
    assert r.period == pytest.approx(r.period_theory, rel=5e-3)
    assert r.forward_speed == pytest.approx(speed, rel=1e-2)
    # servo: O held on Y = 0, Z = H to far below the foot size (1 µm)
    assert r.hip_drift < 1e-6
    # the unilateral contact holds with margin: theory's min R_z = 1 − θ'² ≈ 0.96 Mg at the switches
    assert r.min_normal > 0.9 * SMALL.M * SMALL.g
    # friction used vs the geometric law |R_XY|/R_Z = |C − S|_XY/Z_C: 3 % (soft-contact hand-over
    # transients, measured +0.3 … +1.8 % at ρ = 0.4 m up to 2.5 m/s)
    assert r.friction_used == pytest.approx(r.gait.friction_at_speed, rel=3e-2)


def test_hand_over_near_the_legs_reach_keeps_the_support_loaded() -> None:
    """At 0.94 of the legs' reach (1.14 of this body's 1.21 m/s, as 2.5 of the ρ = 0.4 m body's
    2.65 m/s) the swing foot must be set down at rest before the switch within the leg's length
    limit (docs/contact-model.md, "The hand-over near the legs' reach"). Measured here with the
    earlier minimum-jerk swing path and the full 0.1 s lead: min R_Z = 0 in single support (16
    samples of zero support force), period +0.24 %; with the ramped, reach-timed path: min R_Z
    0.952 Mg, period −0.25 %."""
    r = simulate_spatial_walking(SMALL, W0, 1.14, 3, **CI_KW)
    assert not r.fell and r.n_switches == 3
    # the theory's min R_Z = 1 − θ'² = 0.96 Mg at the switches; the hand-over takes 1 % off it
    # (0.950–0.951 Mg at every speed of legval spatial --full, 0.952 Mg here): 0.9 Mg leaves 5 %
    assert r.min_normal > 0.9 * SMALL.M * SMALL.g
    assert r.period == pytest.approx(r.period_theory, rel=5e-3)


def test_two_runs_are_bit_identical() -> None:
    a = simulate_spatial_walking(SMALL, W0, 0.25, 1)
    b = simulate_spatial_walking(SMALL, W0, 0.25, 1)
    for name in ("t", "theta", "theta_dot", "hip", "force", "qpos", "switch_times"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name


@pytest.mark.parametrize("kwargs, error, match", [
    ({"params": SMALL.replace(J_C=0.01)}, InvalidParameterError, "J_C = 0"),
    ({"speed": 50.0}, UnreachableFootError, "length limit"),
    ({"omega0": 0.9 / SMALL.time_scale}, InvalidParameterError, "oscillation region"),
    ({"omega0": math.nan}, InvalidParameterError, "omega0"),
    ({"omega0": True}, InvalidParameterError, "omega0"),
    ({"speed": math.inf}, InvalidParameterError, "speed"),
    ({"speed": -1.0}, InvalidParameterError, "speed"),
    ({"n_steps": 0}, InvalidParameterError, "n_steps"),
    ({"n_steps": 10**6}, InvalidParameterError, "n_steps"),
    ({"n_steps": 2.0}, InvalidParameterError, "n_steps"),
    ({"n_steps": True}, InvalidParameterError, "n_steps"),
    ({"params": "biped"}, InvalidParameterError, "BipedParams"),
])
def test_typed_errors(kwargs: dict, error: type, match: str) -> None:
    args = {"params": SMALL, "omega0": W0, "speed": 0.25, "n_steps": 2} | kwargs
    with pytest.raises(error, match=match):
        simulate_spatial_walking(args["params"], args["omega0"], args["speed"], args["n_steps"])
    assert issubclass(error, ValueError)


def test_the_planar_contact_cannot_hold_the_foot_at_speed():
    """MuJoCo's constraint dynamics leave out J̇q̇: the support foot's centripetal acceleration
    about the moving hip (≈ 2.5 m/s² upwards at 1 m/s for the ρ = 0.4 m body) exceeds the leak
    (1 − dmax)·N/m_foot = 1.9 m/s² of the planar biped's solimp 0.9999, so no pre-load holds the
    foot; SPATIAL_CONTACT's 0.999 (leak 19 m/s²) does. A typed error before the walk."""
    from legval.models.biped_3d import SPATIAL_DMAX

    body = BipedParams(10.0, 0.4, 0.0, 0.2, 0.4)
    planar = SPATIAL_CONTACT.replace(solimp=(0.9999, 0.9999, 5e-4, 0.5, 2.0))
    with pytest.raises(ModelError, match="centripetal"):
        simulate_spatial_walking(body, 0.2 / body.time_scale, 1.0, 1, contact=planar)
    assert SPATIAL_CONTACT.solimp[:2] == (SPATIAL_DMAX, SPATIAL_DMAX)


def test_the_facade_exports_it():
    import legval

    assert legval.simulate_spatial_walking is simulate_spatial_walking
    assert "simulate_spatial_walking" in legval.__all__


def test_clearance_beyond_the_legs_retraction_is_refused_before_the_walk():
    """At 0.25 m/s the SMALL body's legs reach 0.1141 m and retract to 0.0557 m: a swing foot lifted
    6 cm cannot be (0.0584 m of retraction); the check must use the clearance asked, not a fixed 3 cm."""
    with pytest.raises(UnreachableFootError, match="clearance=0.06"):
        simulate_spatial_walking(SMALL, W0, 0.25, 2, clearance=0.06)
