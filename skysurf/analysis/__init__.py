"""skysurf.analysis."""
