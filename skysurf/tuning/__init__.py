"""Tuning the autopilot gains: DLnT (paper Sec. 4.4) and its baselines.

space       the gains of a channel (or all) and their bounds around the actual gains
reference   the training and held-out references (steps on five signals and a path)
episode     one candidate flown on a reference in JSBSim, scored (normalised IAE, effort)
problem     gains -> seven objectives + the step-bound constraint, with an exact budget
dominance   dominance labels (plain and constrained) and fronts
classifier  the 2x64 dominance network (torch, imported lazily)
dlnt        the DLnT algorithm
baselines   NSGA-III (pymoo), REMO (ddmtolab), default gains
results     the one selection rule and the `TuningResult`
methods     the tuning-method protocol and registry (DLnT, NSGA-III, REMO, baselines)
runner      `tune(channel, method, budget, seed)`
periodic    `PeriodicTuner`, retuning within time horizons during a mission
gains_io    the gains TOML file; plots: command against response before and after
"""
