"""The path-planning benchmark of the paper's Sec. 5.5 (Table tab_path): HwH against OMPL's
RRT family and pymoo's multi-objective heuristics on seeded multi-glider instances.

Modules: ``config`` (the scenario section), ``instances`` (seeded instances), ``ompl_planners``,
``heuristics`` (pymoo), ``metrics``, ``runner``, ``table`` and ``figure``. It is the
experimenter's, not the brain's: it uses the planners of ``skysurf.planning`` and the
scenario schema imports its section, so it never imports ``skysurf.config`` itself, nor
``skysurf.world`` (the caller hands it the zone generator).
"""
