"""skysurf.tuning."""
