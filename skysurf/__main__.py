"""`python -m skysurf` is the `skysurf` command."""

import sys

from skysurf.cli import main

sys.exit(main())
