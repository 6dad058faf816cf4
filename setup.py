"""Packaging glue that pyproject.toml cannot express: ship the top-level aircraft/ folder.

The bundled airframes live in aircraft/ at the repository's top level (one folder per
airframe, as users copy them); installed, they become the data package skysurf.aircraft.
"""

from setuptools import find_packages, setup

AIRFRAME_FILES = ["*/*.xml", "*/*.toml", "*/Engines/*.xml", "*/Systems/*.xml"]

setup(
    packages=[*find_packages(include=["skysurf", "skysurf.*"]), "skysurf.aircraft"],
    package_dir={"skysurf.aircraft": "aircraft"},
    package_data={"skysurf.aircraft": AIRFRAME_FILES},
)
