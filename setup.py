"""Packaging glue that pyproject.toml cannot express: ship the top-level data folders.

The bundled airframes (aircraft/, one folder per airframe, as users copy them) and
scenarios (scenarios/*.toml) live at the repository's top level; installed, they become
the data packages skysurf.aircraft and skysurf.scenarios.
"""

from setuptools import find_namespace_packages, find_packages, setup

# Every folder under aircraft/ (an airframe and its Engines/ and Systems/) is a data package
# of its own, so that setuptools ships it without warning about undeclared packages.
AIRFRAME_PACKAGES = [f"skysurf.aircraft.{p}" for p in find_namespace_packages(where="aircraft")]
AIRFRAME_FILES = ["*.xml", "*.toml"]

setup(
    packages=[
        *find_packages(include=["skysurf", "skysurf.*"]),
        "skysurf.aircraft",
        *AIRFRAME_PACKAGES,
        "skysurf.scenarios",
    ],
    package_dir={"skysurf.aircraft": "aircraft", "skysurf.scenarios": "scenarios"},
    package_data={
        **{p: AIRFRAME_FILES for p in AIRFRAME_PACKAGES},
        "skysurf.scenarios": ["*.toml"],
    },
)
