"""Pure analytic laws of both papers (numpy/scipy only; never imports MuJoCo).

* :mod:`legval.theory.static_force`, :mod:`~legval.theory.static_asymptotics`,
  :mod:`~legval.theory.static_atlas` — Bolotnik & Kumakshev (1997), the maximal static friction
  force of a two-link leg.
* :mod:`legval.theory.standing` (law, portraits, liftoff), :mod:`~legval.theory.standing_atlas`,
  :mod:`~legval.theory.walking` — Beletsky & Golubitskaya, standing and walking in place on
  unfixed legs.
* :mod:`legval.theory.errors` — the one exception family of legval.
"""
