"""A campaign beside the paper, printed as Markdown: see skysurf.experiments.vs_paper.

python tools/campaign_vs_paper.py CAMPAIGN_DIR
"""

import sys

from skysurf.experiments.vs_paper import main

if __name__ == "__main__":
    sys.exit(main())
