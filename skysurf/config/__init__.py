"""skysurf.config."""
