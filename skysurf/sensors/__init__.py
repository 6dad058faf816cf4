"""skysurf.sensors."""
