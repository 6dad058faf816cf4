"""skysurf: cooperative soaring gliders over a region of interest, each a JSBSim FDM."""

__version__ = "0.1.0"
