"""skysurf.guidance."""
