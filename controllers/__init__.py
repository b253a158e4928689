"""Controllers computed from the analytic laws of :mod:`theory`."""
