"""Simulation loops, contact read-out in the papers' frames, slip/lift-off detectors, rendering."""
