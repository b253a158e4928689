"""Equations of Beletsky & Golubitskaya that no other test checks in full, derived afresh.

(2.7) gives the squared speed at a critical angle θ*ᵢ on the phase curve that passes it with a
zero numerator of (1.7). tests/theory/test_standing.py checks its value at θ*₂ (via (2.9));
here both critical angles are found as numerical roots of Φ (brentq, not the closed form (2.1))
and the sign claims of the text after (2.7) are checked: the right side is negative at θ*₁ for
every (j, δ, h) with r > j (no real speed: the servo constraint cannot be kept there), and at
θ*₂ it is positive exactly where the passage is continuous, (2.8) as corrected in
docs/errata.md. Its value at θ*₂ is compared with the first integral in test_standing.py.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

from legval.theory.standing import Phi, dPhi


def _roots_of_phi(j: float, delta: float, h: float) -> list[float]:
    """All sign changes of Φ on [−2π, 0], refined by brentq (rad)."""
    x = np.linspace(-2 * np.pi, 0.0, 4001)
    y = np.asarray(Phi(x, j, delta, h))
    idx = np.nonzero(np.sign(y[:-1]) * np.sign(y[1:]) < 0)[0]
    return [brentq(lambda t: float(Phi(t, j, delta, h)), x[i], x[i + 1], xtol=1e-14) for i in idx]


def test_2_7_right_side_is_negative_at_theta1_star_and_signs_theta2_star():
    rng = np.random.default_rng(27)
    checked = 0
    for _ in range(400):
        j, delta, h = rng.uniform(1.0, 3.0), rng.uniform(0.0, 2.5), rng.uniform(0.1, 4.0)
        r = np.hypot(delta, h)
        if r < 1.01 * j:
            continue                       # no (or a double) critical point: (2.7) is void
        roots = _roots_of_phi(j, delta, h)
        assert len(roots) == 2, (j, delta, h, roots)
        slopes = [float(dPhi(t, j, delta, h)) for t in roots]
        # the two roots are where Φ changes sign: one falling (θ*₁), one rising (θ*₂)
        th1 = roots[int(np.argmin(slopes))]
        th2 = roots[int(np.argmax(slopes))]
        rhs = {name: j * (delta + np.sin(t)) / float(dPhi(t, j, delta, h))      # printed (2.7)
               for name, t in (("1", th1), ("2", th2))}
        # |Φ'(θ*)| = √(r² − j²) ≥ 0.14 j here and |δ + sin θ*| is O(1): signs are robust to
        # the 1e-14 root error, except where δ + sin θ*₂ itself is within 1e-9 of zero
        assert rhs["1"] < 0, f"(2.7) at θ*₁ must be negative; j={j}, δ={delta}, h={h}"
        s2 = delta + np.sin(th2)
        if abs(s2) < 1e-9:
            continue
        continuous = h**2 * (1 - delta**2) < (j - delta**2) ** 2      # (2.8) as corrected (errata)
        assert (rhs["2"] > 0) == continuous, f"sign of (2.7) at θ*₂; j={j}, δ={delta}, h={h}"
        checked += 1
    assert checked >= 150, checked
