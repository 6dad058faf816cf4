"""skysurf.maps."""
