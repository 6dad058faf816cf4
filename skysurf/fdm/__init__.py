"""skysurf.fdm."""
