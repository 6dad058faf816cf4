"""The path-planning benchmark of the paper's Sec. 5.5 (Table tab_path): HwH against OMPL's
RRT family and pymoo's multi-objective heuristics on seeded multi-glider instances.

Modules: ``config`` (the scenario section), ``instances`` (seeded instances), ``ompl_planners``,
``heuristics`` (pymoo), ``metrics``, ``runner``, ``table`` and ``figure``. The package sits with
the planners but is the experimenter's: it never imports ``skysurf.world`` (the brain-import
rule covers ``skysurf.planning``), so the caller hands it the zone generator.
"""
