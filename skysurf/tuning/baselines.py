"""Baselines at DLnT's evaluation budget: NSGA-III (pymoo), REMO (ddmtolab), default gains.

Both optimisers search the same unit cube and fly through the same `TuningProblem`, which
stops counting at the budget, and both get its step-bound violation as an inequality
constraint (violation <= 0). NSGA-III runs with pymoo's defaults (random sampling, SBX,
polynomial mutation, constrained domination, population = number of reference directions);
the one setting pymoo requires is the reference directions: Das-Dennis with 2 partitions
over the 7 objectives (28 directions, so 200 evaluations are about 7 generations). pymoo
seeds its own Generator. REMO runs with ddmtolab's defaults; it draws from numpy's and
torch's global generators, so both are seeded from our seed right before the run and
restored afterwards.
"""

from __future__ import annotations

import numpy as np

from skysurf.seeds import stream
from skysurf.tuning.problem import TuningProblem
from skysurf.tuning.reference import OBJECTIVES

NSGA3_PARTITIONS = 2


def _seed_int(seed: int, name: str) -> int:
    return int(stream(seed, name).integers(0, 2**31 - 1))


def run_nsga3(problem: TuningProblem, seed: int, *, warm: bool = False) -> dict:
    """NSGA-III with pymoo's defaults until the problem's budget is spent.

    `warm` (a benchmark variant, not pymoo's default): the first individual of the initial
    population is the start gains, the rest uniform random, as DLnT starts from them.
    """
    from pymoo.algorithms.moo.nsga3 import NSGA3
    from pymoo.core.problem import Problem
    from pymoo.optimize import minimize
    from pymoo.util.ref_dirs import get_reference_directions

    d = problem.space.dim

    n_constr = 1 if problem.constrained else 0

    class _Gains(Problem):
        def __init__(self):
            super().__init__(n_var=d, n_obj=len(OBJECTIVES), n_ieq_constr=n_constr, xl=0.0, xu=1.0)

        def _evaluate(self, x, out, *args, **kwargs):
            out["F"] = problem.evaluate_many(x, "nsga3")
            if n_constr:
                out["G"] = problem.last_violation.reshape(-1, 1)

    ref_dirs = get_reference_directions(
        "das-dennis", len(OBJECTIVES), n_partitions=NSGA3_PARTITIONS
    )
    if warm:
        init = stream(seed, "tuning/nsga3/warm").random((len(ref_dirs), d))
        init[0] = problem.space.start_unit
        algorithm = NSGA3(ref_dirs=ref_dirs, sampling=init)
    else:
        algorithm = NSGA3(ref_dirs=ref_dirs)
    minimize(
        _Gains(),
        algorithm,
        ("n_evals", problem.budget),
        seed=_seed_int(seed, "tuning/nsga3"),
        verbose=False,
    )
    return {"pop_size": len(ref_dirs), "requests": problem.requests}


def remo_available() -> bool:
    try:
        import ddmtolab.Algorithms.STMO.REMO  # noqa: F401
    except ImportError:
        return False
    return True


def run_remo(problem: TuningProblem, seed: int) -> dict:
    """REMO (Hao et al. 2022) from ddmtolab with its defaults, seeded from outside."""
    import torch
    from ddmtolab.Algorithms.STMO.REMO import REMO
    from ddmtolab.Methods.mtop import MTOP

    from skysurf.tuning.classifier import one_thread

    d = problem.space.dim
    mtop = MTOP()
    last: dict = {}

    def objectives(x):
        f = problem.evaluate_many(x, "remo")
        last["x"], last["v"] = np.array(x, copy=True), problem.last_violation.copy()
        return f

    def constraint(x):  # MTOP asks right after the objectives of the same batch
        if "x" not in last or last["x"].shape != np.shape(x) or not np.array_equal(last["x"], x):
            raise RuntimeError("REMO asked for constraints of points it did not evaluate")
        return last["v"]

    mtop.add_task(
        objectives,
        dim=d,
        constraint_func=constraint if problem.constrained else None,
        lower_bound=np.zeros(d),
        upper_bound=np.ones(d),
    )
    algo = REMO(mtop, max_nfes=problem.budget, save_data=False, disable_tqdm=True)
    np_state = np.random.get_state()
    torch_state = torch.random.get_rng_state()
    s = _seed_int(seed, "tuning/remo")
    try:
        np.random.seed(s)  # REMO draws from the global generators only
        torch.manual_seed(s)
        with one_thread(torch):
            algo.optimize()
    finally:
        np.random.set_state(np_state)
        torch.random.set_rng_state(torch_state)
    return {"requests": problem.requests}


def run_default(problem: TuningProblem, seed: int) -> dict:
    """The start gains, flown once (no search)."""
    problem.evaluate(problem.space.start_unit, "default")
    return {}
