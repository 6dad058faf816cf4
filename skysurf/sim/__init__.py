"""skysurf.sim."""
