"""Pure analytic laws of both papers (numpy/scipy only; never imports MuJoCo).

* :mod:`theory.static_force` — Bolotnik & Kumakshev (1997), the maximal static friction force
  of a two-link leg (seed ``000_2bd186259faa4106``).
* :mod:`theory.standing` — Beletsky & Golubitskaya, standing on one unfixed leg (seed
  ``001_e61d58d1d54209be``).
* :mod:`theory.errors` — the one exception family of legval.
"""
