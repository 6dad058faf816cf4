"""skysurf.experiments."""
