"""skysurf.autopilot."""
