"""skysurf.world."""
