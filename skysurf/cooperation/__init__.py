"""skysurf.cooperation."""
