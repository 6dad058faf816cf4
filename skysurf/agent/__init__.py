"""skysurf.agent."""
