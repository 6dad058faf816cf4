"""Packaging glue that pyproject.toml cannot express: ship the top-level data folders.

The bundled airframes (aircraft/, one folder per airframe, as users copy them) and
scenarios (scenarios/*.toml) live at the repository's top level; installed, they become
the data packages skysurf.aircraft and skysurf.scenarios.
"""

from setuptools import find_packages, setup

AIRFRAME_FILES = ["*/*.xml", "*/*.toml", "*/Engines/*.xml", "*/Systems/*.xml"]

setup(
    packages=[
        *find_packages(include=["skysurf", "skysurf.*"]),
        "skysurf.aircraft",
        "skysurf.scenarios",
    ],
    package_dir={"skysurf.aircraft": "aircraft", "skysurf.scenarios": "scenarios"},
    package_data={"skysurf.aircraft": AIRFRAME_FILES, "skysurf.scenarios": ["*.toml"]},
)
