"""The leg in Drake (sim/drake.py): its statics against legval's, the stick/slip threshold, bad input.

Measured with Drake 1.51.1 (the TAMSI preset: stiction tolerance 1e-8 m/s, dt 1 ms, point contact):
at λ = 0.9 the foot creeps at ≈ 6.7e-9 m/s and slips ≈ 1e-8 m over the 1.5 s run; F then differs
from the rigid F at the start position by 2–3e-7 (F/(μN) at fixed torques rises by 20–40 per metre
of slip) and from the rigid F at the displaced foot by < 1e-9. A run takes 0.1–0.5 s on the
shared 2-core machine. The Drake tests skip, with the reason, where pydrake is not installed.
"""

from __future__ import annotations

import dataclasses
import math
import subprocess
import sys

import numpy as np
import pytest

from legval.sim import drake
from legval.sim.static import STICK_DISPLACEMENT, STICK_SPEED, torques_on_path
from legval.theory.errors import InvalidParameterError, ModelError, UnreachableFootError
from legval.theory.static_force import LegParams, contact_force, gravity_torques, inverse_kinematics

FIG2 = LegParams.uniform_rods(0.15, 0.17, mu=0.2, h=0.24, M1max=43.0, M2max=8.6)
RODS = LegParams.uniform_rods(0.15, 0.17, 0.6, 0.4, mu=0.2, h=0.24, M1max=43.0, M2max=8.6)


@pytest.fixture
def pydrake() -> None:
    pytest.importorskip("pydrake", reason=f"Drake is the optional extra legval[drake]: {drake.INSTALL_HINT}")


@pytest.mark.parametrize("params", [
    RODS.replace(delta=0.3),
    LegParams(l1=0.15, l2=0.19, a1=0.06, b1=0.01, a2=0.11, b2=-0.02, m1=2.0, m2=1.5, delta=-0.25, mu=0.8,
              h=0.24, M1max=43.0, M2max=10.0),
    RODS.replace(m1=0.0, delta=0.2),  # link 1 massless in a heavy leg: its weight compensated
    FIG2,  # massless leg: gravity off
], ids=["rods-delta+0.3", "offset-coms-delta-0.25", "m1=0-delta+0.2", "massless"])
@pytest.mark.parametrize("x, gamma", [(0.05, 1), (-0.1, -1)])
def test_gravity_torques_are_legvals(pydrake: None, params: LegParams, x: float, gamma: int) -> None:
    """Drake's joint torques holding the leg at rest against gravity (and the compensation force of a
    massless link) equal G1, G2 of (1.16) at the static pose: the frames, the tilted gravity and the
    centres of mass are the paper's. 1e-12 N·m: round-off of torques of ~1 N·m."""
    c = inverse_kinematics(params, x, gamma)
    expected = np.array(gravity_torques(params, c.q1, c.q2), dtype=float)
    np.testing.assert_allclose(drake.gravity_torques(params, x, gamma), expected, rtol=0, atol=1e-12)


def _tamsi_run(params: LegParams, x: float, gamma: int, lam: float) -> drake.DrakeStaticResult:
    return drake.simulate_static(params, x, gamma, *torques_on_path(params, x, gamma, lam), "tamsi")


@pytest.mark.parametrize("params, x, gamma", [(FIG2, 0.1, 1), (RODS, -0.05, -1)], ids=["massless", "rods"])
def test_held_equilibrium_is_the_rigid_statics(pydrake: None, params: LegParams, x: float,
                                               gamma: int) -> None:
    """At λ = 0.9 the pre-load gives the rigid N at the first step with the contact point at P, the
    foot holds, and the contact force at the end is the rigid (1.20) of the torques at the foot's
    end position.

    Tolerances: pre-load 1e-12 (Brent to 1e-13); the end force 1e-8 relative to the rigid force at
    x + slip (measured ≤ 7e-10; the rolling of the 3 mm foot by Δq12 ≈ 5e-8 rad moves the contact
    point by 1.5e-10 m), while against the start position it differs by ~3e-7 (the creep of
    ~1e-8 m times dλ/dx ≈ 30 /m): the test resolves the creep. The creep speed is TAMSI's regularized
    friction μ·s(2 − s), s = v/v_s, solved for the measured F/(μN), seen at the sphere centre, which
    moves slower than the contact point by the rolling r·q̇12 = r·(dq12/dx)·v; 1e-3 relative (measured
    ≤ 2e-4)."""
    r = _tamsi_run(params, x, gamma, 0.9)
    assert abs(r.N_start / r.N_rigid - 1) < 1e-12 and r.contact_offset < 1e-12
    assert r.sticks and r.in_contact and r.creep_m_s <= STICK_SPEED and abs(r.slip_m) <= STICK_DISPLACEMENT
    F_end, N_end = (float(v) for v in contact_force(params, x + r.slip_m, gamma, r.M1, r.M2))
    assert abs(r.F / F_end - 1) < 1e-8 and abs(r.N / N_end - 1) < 1e-8
    assert abs(r.rel_error_F) > 1e-8, "the creep's displacement is resolved (else the test above is empty)"
    s = 1 - math.sqrt(1 - r.F / (params.mu * r.N))
    q12 = [float(c.q1 + c.q2) for c in (inverse_kinematics(params, x + d, gamma) for d in (-1e-6, 1e-6))]
    rolling = r.settings.foot_radius * (q12[1] - q12[0]) / 2e-6
    expected = r.settings.stiction_tolerance * s * (1 - rolling)
    assert abs(r.creep_m_s / expected - 1) < 1e-3


def test_threshold_is_just_below_coulombs(pydrake: None) -> None:
    """A regularized friction cannot hold at exactly μN: the TAMSI threshold lies below λ = 1 (the
    foot creeps at v_s there and F/(μN) rises with the slip, so it runs away), and within 1e-4 of it
    (measured λ ∈ [0.9999973, 0.9999974]); the largest sustained F is F* within the same 1e-4."""
    th = drake.find_threshold(FIG2, 0.1, 1, "tamsi", rel_tol=1e-6, span=1e-4)
    assert 1 - 1e-4 < th.lam_stick < th.lam_slip <= 1.0
    assert th.lam_slip - th.lam_stick <= 1e-6
    # so neither the optimum run EDGE_MARGIN = 1e-10 inside the cone (the MuJoCo checks' held point)
    # nor the limiting λ = 1 holds in Drake
    assert not th.held_sticks and not th.optimum_sticks
    assert abs(th.ratio - 1) < 1e-4


@pytest.mark.slow
def test_threshold_bracket_on_more_cases(pydrake: None, slow_scale: str) -> None:
    """The same bracket on the rods and both knee bends (reduced: two cases; full: four)."""
    cases = [(RODS, -0.05, -1), (FIG2, -0.1, -1), (RODS, 0.1, 1), (FIG2, 0.15, 1)]
    for params, x, gamma in cases[: 2 if slow_scale == "reduced" else 4]:
        th = drake.find_threshold(params, x, gamma, "tamsi", rel_tol=1e-6, span=1e-4)
        assert 1 - 1e-4 < th.lam_stick < th.lam_slip <= 1.0, (x, gamma)
        assert abs(th.ratio - 1) < 1e-4


def test_a_foot_that_slides_off_is_stopped(pydrake: None) -> None:
    """Past the threshold (λ = 1.01) the foot slides away and leaves the plane: the run stops there
    (the monitor), returns a slipping verdict and does not raise SceneGraph's non-finite pose."""
    r = _tamsi_run(FIG2, 0.1, 1, 1.01)
    assert not r.sticks and not r.in_contact
    assert 0 < r.lost_contact_at < r.settle_time + r.hold_time
    assert abs(r.slip_m) > 1e-3


def test_drake_defaults_creep(pydrake: None) -> None:
    """Drake's default settings (stiction tolerance 1e-4 m/s) creep faster than the 1 µm/s verdict
    even at λ = 0.9: creep ≥ 1e-5 m/s (TAMSI-like regularization at v_s = 1e-4 would give 7e-5)."""
    r = drake.simulate_static(FIG2, 0.1, 1, *torques_on_path(FIG2, 0.1, 1, 0.9), "default",
                              with_provenance=False)
    assert not r.sticks and r.creep_m_s > 1e-5


def test_result_records_settings_and_provenance(pydrake: None) -> None:
    r = _tamsi_run(FIG2, 0.1, 1, 0.5)
    assert r.settings is drake.CONTACTS["tamsi"]
    assert r.provenance["drake"] == drake.drake_version() and "git_revision" in r.provenance
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.F = 0.0  # type: ignore[misc]


@pytest.mark.parametrize("kwargs, error, words", [
    ({"contact": "bogus"}, InvalidParameterError, "contact must be"),
    ({"contact": lambda: dataclasses.replace(drake.CONTACTS["tamsi"], approximation="implicit")},
     InvalidParameterError, "approximation"),
    ({"contact": lambda: dataclasses.replace(drake.CONTACTS["tamsi"], time_step=-1e-3)},
     InvalidParameterError, "time_step"),
    ({"contact": lambda: dataclasses.replace(drake.CONTACTS["hydroelastic"], hydroelastic_modulus=None)},
     InvalidParameterError, "hydroelastic_modulus"),
    ({"hold_time": 1e-4}, InvalidParameterError, "hold_time"),
    ({"M1": float("nan")}, InvalidParameterError, "M1"),
    ({"x": 0.5}, UnreachableFootError, "1.24"),
    ({"M1": 0.0, "M2": 0.0}, ModelError, "does not press"),  # N = 0 for the massless leg
])
def test_bad_input(kwargs: dict, error: type, words: str) -> None:
    """Typed errors naming the parameter, before Drake is imported or any run (no pydrake needed); a
    bad hand-made DrakeSettings is refused when it is made."""
    args = {"x": 0.1, "gamma": 1, "M1": 1.0, "M2": -2.0} | kwargs
    contact = args.pop("contact", "tamsi")
    with pytest.raises(error, match=words):
        contact = contact() if callable(contact) else contact
        drake.simulate_static(FIG2, args.pop("x"), args.pop("gamma"), args.pop("M1"), args.pop("M2"), contact,
                              **args)


def test_missing_drake_names_the_extra(monkeypatch: pytest.MonkeyPatch) -> None:
    """Without pydrake the engine raises DrakeNotInstalledError naming pip install 'legval[drake]'."""
    monkeypatch.setitem(sys.modules, "pydrake", None)  # import pydrake now raises ImportError
    with pytest.raises(drake.DrakeNotInstalledError, match=r"legval\[drake\]"):
        drake.simulate_static(FIG2, 0.1, 1, *torques_on_path(FIG2, 0.1, 1, 0.9))


def test_import_legval_does_not_import_drake() -> None:
    """`import legval` (and the Drake module and the friction experiment) never import pydrake."""
    code = ("import sys, legval, legval.sim.drake, legval.experiments.leg.friction, "
            "legval.experiments.leg.engines; print(any(m.split('.')[0] == 'pydrake' for m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=60)
    assert out.stdout.strip() == "False"
