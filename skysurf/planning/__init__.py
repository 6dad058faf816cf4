"""skysurf.planning."""
