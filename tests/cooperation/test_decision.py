"""Decision-making policy (Sec. 4.2): hand-checked matrices, numbers worked out in comments."""

from __future__ import annotations

import ast
import math
from pathlib import Path

import numpy as np
import pytest

from skysurf.cooperation import decision
from skysurf.cooperation.decision import (
    Criterion,
    DecisionMatrix,
    accept_joint,
    choose,
    critical,
    dominated_rows,
    normalise_columns,
    reference_costs,
    strict_majority,
    to_costs,
    xi1_loss,
    xi2_pure_loss,
    xi3_regret,
    xi4_polyline,
    xi5_polygon_area,
    xi_matrix,
)

S2, S5, S10 = math.sqrt(2), math.sqrt(5), math.sqrt(10)

# The 3x3 cost matrix used for the Xi tests (all columns costs, lower is better).
#        c1 c2 c3
# A     [ 2, 3, 1]   <- reference N = row A
# B     [ 1, 4, 2]
# C     [ 3, 3, 3]
COSTS = np.array([[2.0, 3.0, 1.0], [1.0, 4.0, 2.0], [3.0, 3.0, 3.0]])
REF = COSTS[0]


def costs_only(n: int) -> tuple[Criterion, ...]:
    return tuple(Criterion(f"c{j + 1}", benefit=False) for j in range(n))


def matrix(scores, reference, actions=None) -> DecisionMatrix:
    scores = np.asarray(scores, dtype=float)
    actions = actions or tuple(f"a{i}" for i in range(scores.shape[0]))
    return DecisionMatrix(tuple(actions), costs_only(scores.shape[1]), scores, reference)


# --- the five Xi on the 3x3 matrix -------------------------------------------------------


def test_xi1_loss_by_hand():
    # A: no loss against itself                          -> 0
    # B: max(0,1-2) + max(0,4-3) + max(0,2-1) = 0+1+1     -> 2
    # C: max(0,3-2) + max(0,3-3) + max(0,3-1) = 1+0+2     -> 3
    np.testing.assert_allclose(xi1_loss(COSTS, REF), [0, 2, 3])


def test_xi2_pure_loss_by_hand():
    # A: worse nowhere                                   -> 0
    # B: better in c1 (1 < 2), so not a pure loss         -> 0
    # C: better nowhere, worse in c1 and c3 (c2 equal)    -> 2
    np.testing.assert_allclose(xi2_pure_loss(COSTS, REF), [0, 0, 2])


def test_xi3_regret_by_hand():
    # ideal (column minima) = [1, 3, 1]
    # A: |2-1| + |3-3| + |1-1| = 1
    # B: |1-1| + |4-3| + |2-1| = 2
    # C: |3-1| + |3-3| + |3-1| = 4
    np.testing.assert_allclose(xi3_regret(COSTS, REF), [1, 2, 4])


def test_xi4_closed_polyline_by_hand():
    # points (1,a), (2,b), (3,c), closed back to (1,a):
    #   sqrt(1+(b-a)^2) + sqrt(1+(c-b)^2) + sqrt(4+(a-c)^2)
    # A (2,3,1): sqrt(2) + sqrt(5) + sqrt(5)  = 5.88635
    # B (1,4,2): sqrt(10) + sqrt(5) + sqrt(5) = 7.63441
    # C (3,3,3): 1 + 1 + 2                    = 4
    got = xi4_polyline(COSTS, REF)
    np.testing.assert_allclose(got, [S2 + 2 * S5, S10 + 2 * S5, 4.0])
    np.testing.assert_allclose(got, [5.88635, 7.63441, 4.0], atol=1e-5)


def test_xi5_shoelace_by_hand():
    # shoelace over (1,a), (2,b), (3,c):
    #   (1*b - 2*a) + (2*c - 3*b) + (3*a - 1*c) = a - 2b + c;  area = |a - 2b + c| / 2
    # A: |2 - 6 + 1| / 2 = 1.5
    # B: |1 - 8 + 2| / 2 = 2.5
    # C: |3 - 6 + 3| / 2 = 0
    np.testing.assert_allclose(xi5_polygon_area(COSTS, REF), [1.5, 2.5, 0.0])


def test_xi_matrix_stacks_the_five_columns():
    np.testing.assert_allclose(
        xi_matrix(COSTS, REF),
        [[0, 0, 1, S2 + 2 * S5, 1.5], [2, 0, 2, S10 + 2 * S5, 2.5], [3, 2, 4, 4, 0]],
    )


def test_shape_metrics_degenerate_widths():
    one = np.array([[5.0], [7.0]])
    np.testing.assert_allclose(xi4_polyline(one, one[0]), [0, 0])
    np.testing.assert_allclose(xi5_polygon_area(one, one[0]), [0, 0])
    two = np.array([[0.0, 1.0]])
    # there and back: 2 * sqrt(1 + 1); a two-point "polygon" has no area
    np.testing.assert_allclose(xi4_polyline(two, two[0]), [2 * S2])
    np.testing.assert_allclose(xi5_polygon_area(two, two[0]), [0])


def test_xi5_four_criteria_square_profile():
    # (1,0), (2,1), (3,1), (4,0): trapezoid over the chord y=0, area = (3 + 1)/2 * 1 = 2
    row = np.array([[0.0, 1.0, 1.0, 0.0]])
    np.testing.assert_allclose(xi5_polygon_area(row, row[0]), [2.0])


# --- costs, normalisation, dominance -----------------------------------------------------


def test_benefit_columns_are_negated():
    crit = (Criterion("gain_m", True), Criterion("battery", False), Criterion("targets", True))
    m = DecisionMatrix(
        ("continue", "thermal"), crit, np.array([[0.0, 0.02, 1.0], [300.0, 0.0, 2.0]]), 0
    )
    np.testing.assert_allclose(m.signs, [-1, 1, -1])
    np.testing.assert_allclose(to_costs(m), [[0, 0.02, -1], [-300, 0, -2]])
    np.testing.assert_allclose(reference_costs(m), [0, 0.02, -1])
    explicit = DecisionMatrix(m.actions, crit, m.scores, np.array([10.0, 0.5, 3.0]))
    np.testing.assert_allclose(reference_costs(explicit), [-10, 0.5, -3])


def test_benefit_matrix_chooses_as_its_cost_mirror():
    scores = np.array([[2.0, 5.0, 1.0], [1.0, 7.0, 2.0], [3.0, 4.0, 3.0]])
    crit = (Criterion("a", False), Criterion("b", True), Criterion("c", False))
    mirror = scores * [1, -1, 1]
    a = choose(DecisionMatrix(("x", "y", "z"), crit, scores, 0))
    b = choose(matrix(mirror, 0, ("x", "y", "z")))
    assert a.index == b.index
    np.testing.assert_allclose(a.xi, b.xi)


def test_normalise_columns_and_constant_column():
    # col 1: min 1, max 3 -> (v - 1) / 2; col 2 constant -> 0
    got = normalise_columns([[1.0, 5.0], [3.0, 5.0], [2.0, 5.0]])
    np.testing.assert_allclose(got, [[0, 0], [1, 0], [0.5, 0]])
    np.testing.assert_allclose(normalise_columns([[4.0, -1.0]]), [[0, 0]])


def test_dominated_rows():
    c = np.array(
        [
            [1.0, 1.0],  # dominates rows 1 and 3
            [1.0, 2.0],  # dominated by 0 (equal in c1, worse in c2)
            [0.0, 3.0],  # trade-off with 0: not dominated
            [2.0, 2.0],  # dominated by 0 and 1
            [1.0, 1.0],  # equal to row 0: equal rows do not dominate each other
        ]
    )
    np.testing.assert_array_equal(dominated_rows(c), [False, True, False, True, False])


# --- choose --------------------------------------------------------------------------------


def test_dominated_row_never_chosen_even_with_the_best_aggregate():
    # Columns already span [0, 1], so the default scaling leaves them as they are.
    #        c1   c2   c3
    # E   [0.1, 0.6, 0.1]   dominates D
    # D   [0.6, 0.6, 0.6]   status quo, flat profile: Xi4 = 4 (the minimum), Xi5 = 0
    # G   [0.0, 1.0, 1.0]
    # H   [1.0, 0.0, 0.0]
    # Weights only on the shape metrics (0, 0, 0, 1, 1):
    # Xi4: E 2*sqrt(1.25)+2 = 4.23607, D 4, G = H = sqrt(2)+1+sqrt(5) = 4.65028
    # Xi5: E |0.1-1.2+0.1|/2 = 0.5, D 0, G |0-2+1|/2 = 0.5, H |1-0+0|/2 = 0.5
    # normalised: Xi4 E 0.23607/0.65028 = 0.36302, D 0, G = H = 1; Xi5 E = G = H = 1, D 0
    # aggregate: E 1.36302, D 0, G 2, H 2 -> D is the best but dominated -> E
    scores = [[0.1, 0.6, 0.1], [0.6, 0.6, 0.6], [0.0, 1.0, 1.0], [1.0, 0.0, 0.0]]
    ch = choose(matrix(scores, 1, ("E", "D", "G", "H")), weights=[0, 0, 0, 1, 1])
    np.testing.assert_array_equal(ch.dominated, [False, True, False, False])
    np.testing.assert_allclose(ch.aggregate, [1 + 0.23607 / 0.65028, 0, 2, 2], atol=1e-4)
    assert ch.aggregate[1] == ch.aggregate.min()
    assert (ch.index, ch.action) == (0, "E")
    assert "status quo dominated" in ch.reason


def test_status_quo_kept_against_a_symmetric_trade_off():
    # SQ [2,2,2], alt [1,2,3]; scaled per column: c1 [2,1]->[1,0], c2 constant->0,
    # c3 [2,3]->[0,1]  =>  SQ [1,0,0], alt [0,0,1], reference = SQ.
    # Xi1: SQ 0, alt max(0,-1)+0+max(0,1) = 1     -> normalised 0, 1
    # Xi2: alt is better in c1 -> 0; SQ 0          -> constant -> 0
    # Xi3: ideal [0,0,0]: SQ 1, alt 1              -> constant -> 0
    # Xi4: SQ sqrt2+1+sqrt5, alt 1+sqrt2+sqrt5     -> constant -> 0
    # Xi5: SQ |1-0+0|/2 = .5, alt |0-0+1|/2 = .5   -> constant -> 0
    # aggregate SQ 0, alt 1: loss aversion keeps the status quo.
    ch = choose(matrix([[2.0, 2.0, 2.0], [1.0, 2.0, 3.0]], 0, ("continue", "alt")))
    np.testing.assert_allclose(ch.aggregate, [0, 1])
    np.testing.assert_allclose(ch.xi[:, 0], [0, 1])
    assert ch.action == "continue"
    assert ch.reason.startswith("status quo 'continue' kept")
    # the same two rows with the other as status quo: that one is kept instead
    assert choose(matrix([[2.0, 2.0, 2.0], [1.0, 2.0, 3.0]], 1)).index == 1


def test_status_quo_kept_when_it_is_best():
    # SQ dominates both others
    ch = choose(matrix([[3.0, 3.0], [1.0, 1.0], [2.0, 1.0]], 1))
    assert ch.index == 1
    np.testing.assert_array_equal(ch.dominated, [True, False, True])


def test_clear_better_action_chosen_with_benefit_columns():
    crit = (
        Criterion("altitude_gain_m", True),
        Criterion("battery_cost", False),
        Criterion("targets", True),
    )
    scores = np.array([[0.0, 0.02, 1.0], [300.0, 0.0, 1.0], [300.0, 0.10, 0.0]])
    # costs: continue [0, .02, -1], thermal [-300, 0, -1], motor [-300, .1, 0]
    # scaled: continue [1, .2, 0], thermal [0, 0, 0], motor [0, 1, 1]
    # thermal: no loss, no regret, flat profile (Xi4 = 4 = the minimum, Xi5 = 0) -> aggregate 0
    ch = choose(DecisionMatrix(("continue", "thermal", "motor"), crit, scores, 0))
    assert ch.action == "thermal"
    assert ch.aggregate[1] == 0.0
    np.testing.assert_array_equal(ch.dominated, [True, False, True])
    np.testing.assert_allclose(ch.xi[1], [0, 0, 0, 4, 0])


def test_explicit_reference_row_raw_and_scaled():
    # reference row given explicitly = row A of COSTS; raw Xi equal the hand values above
    m = matrix(COSTS, REF.copy(), ("A", "B", "C"))
    assert m.status_quo is None
    raw = choose(m, scale_scores=False)
    np.testing.assert_allclose(raw.xi, xi_matrix(COSTS, REF))
    # C is dominated by A ([2,3,1] <= [3,3,3]); normalised Xi over A, B, C:
    # A [0, 0, 0, (5.88635-4)/3.63441, 1.5/2.5] = [0, 0, 0, .51903, .6] -> 1.11903
    # B [2/3, 0, 1/3, 1, 1]                                             -> 3.0
    np.testing.assert_allclose(raw.aggregate[:2], [1.11903, 3.0], atol=1e-5)
    assert raw.action == "A"
    # scaled with a reference row outside the actions' range: it joins the min-max bounds
    ref = np.array([0.0, 3.0, 1.0])  # c1 range becomes [0, 3]
    scaled = choose(matrix(COSTS, ref), scale_scores=True)
    # scaled costs: c1 /3 -> [2/3, 1/3, 1], ref 0; c2 (v-3) -> [0, 1, 0]; c3 (v-1)/2 -> [0, .5, 1]
    # Xi1 = loss against ref [0, 0, 0]: A 2/3, B 1/3+1+.5 = 1.83333, C 1+0+1 = 2
    np.testing.assert_allclose(scaled.xi[:, 0], [2 / 3, 11 / 6, 2])
    assert "reference row" in scaled.reason


def test_ties_are_deterministic():
    # three identical actions, explicit reference: lowest index
    same = [[1.0, 2.0], [1.0, 2.0], [1.0, 2.0]]
    assert choose(matrix(same, np.array([1.0, 2.0]))).index == 0
    # ... the status quo when it is among the tied
    assert choose(matrix(same, 2)).index == 2
    # a worse row 0 and two identical best rows 1, 2, status quo row 0: lowest tied index
    rows = [[5.0, 5.0], [1.0, 1.0], [1.0, 1.0]]
    ch = choose(matrix(rows, 0))
    assert ch.index == 1
    assert "broken by lowest index" in ch.reason
    assert all(choose(matrix(rows, 0)).index == 1 for _ in range(5))


def test_choose_validates_weights():
    m = matrix(COSTS, 0)
    with pytest.raises(ValueError):
        choose(m, weights=[1, 1, 1])
    with pytest.raises(ValueError):
        choose(m, weights=[0, 0, 0, 0, 0])
    with pytest.raises(ValueError):
        choose(m, weights=[1, -1, 1, 1, 1])


def test_weights_change_the_choice():
    # raw 3x3 (scale_scores=False), status quo B; only Xi5 counts:
    #   Xi5 A 1.5, B 2.5, C 0 -> normalised A .6, B 1, C 0
    # C (0) would win but is dominated by A; A .6 < B 1 -> A
    ch = choose(matrix(COSTS, 1), weights=[0, 0, 0, 0, 1], scale_scores=False)
    assert ch.index == 0
    np.testing.assert_allclose(ch.aggregate, [0.6, 1.0, 0.0])


def test_matrix_validation():
    with pytest.raises(ValueError):
        matrix([[1.0, 2.0]], 0, ("a", "b"))  # 1 row of scores, 2 actions
    with pytest.raises(ValueError):
        matrix([[1.0, np.nan]], 0)
    with pytest.raises(ValueError):
        matrix([[1.0, 2.0]], 1)
    with pytest.raises(TypeError):
        matrix([[1.0, 2.0]], True)
    with pytest.raises(ValueError):
        matrix([[1.0, 2.0]], np.array([1.0, 2.0, 3.0]))
    with pytest.raises(ValueError):
        matrix([[1.0], [2.0]], 0, ("a", "a"))
    m = matrix([[1.0, 2.0]], np.int64(0))
    assert m.status_quo == 0
    with pytest.raises(ValueError):
        m.scores[0, 0] = 3.0  # read-only


# --- global manager ------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("after", "global_reward", "risk", "varsigma", "delta_chi", "expected"),
    [
        ([1, 2, 0], 2.0, 1.0, 2, 1.0, True),  # 2 do not lose, 2 > 1
        ([1, 1, 1], 2.0, 1.0, 3, 1.0, True),  # equal counts as not losing
        ([0, 2, 0], 2.0, 1.0, 2, 1.0, False),  # only 1 does not lose
        ([1, 2, 0], 1.0, 1.0, 2, 1.0, False),  # 1 > 1 is false: strict
        ([1, 2, 0], 0.5, 1.0, 2, 1.0, False),  # global below the risk
        ([1, 2, 0], 1.0, 1.0, 2, 0.5, True),  # 1 > 0.5 * 1
        ([1, 2, 0], 2.0, 1.0, 4, 1.0, False),  # varsigma above the number of gliders
        ([0, 0, 0], 2.0, 1.0, 0, 1.0, True),  # varsigma 0: only the reward test
        ([0, 0, 0], 2.0, 1.0, 1, 1.0, False),
    ],
)
def test_accept_joint_truth_table(after, global_reward, risk, varsigma, delta_chi, expected):
    before = np.array([1.0, 1.0, 1.0])
    got = accept_joint(
        before, np.array(after, float), global_reward, risk, varsigma=varsigma, delta_chi=delta_chi
    )
    assert got is expected


def test_accept_joint_validation():
    with pytest.raises(ValueError):
        accept_joint([1.0, 2.0], [1.0], 1.0, 0.0, varsigma=1, delta_chi=1.0)
    with pytest.raises(ValueError):
        accept_joint([1.0], [1.0], 1.0, 0.0, varsigma=-1, delta_chi=1.0)
    with pytest.raises(ValueError):
        accept_joint([1.0], [np.nan], 1.0, 0.0, varsigma=1, delta_chi=1.0)
    with pytest.raises(ValueError):
        accept_joint([1.0], [1.0], math.inf, 0.0, varsigma=1, delta_chi=1.0)


def test_strict_majority():
    assert [strict_majority(n) for n in range(1, 7)] == [1, 2, 2, 3, 3, 4]
    with pytest.raises(ValueError):
        strict_majority(0)


@pytest.mark.parametrize(
    ("alt", "battery", "conflict", "margin", "expected"),
    [
        (600.0, 0.9, False, 0.05, False),  # healthy
        (400.0, 0.9, False, 0.05, False),  # at Z is not below Z
        (399.9, 0.9, False, 0.05, True),  # below Z
        (600.0, 0.25, False, 0.05, True),  # exactly reserve + margin
        (600.0, 0.26, False, 0.05, False),
        (600.0, 0.10, False, 0.05, True),  # below the reserve
        (600.0, 0.20, False, 0.0, True),  # at the reserve, no margin
        (600.0, 0.21, False, 0.0, False),
        (600.0, 0.9, True, 0.05, True),  # predicted conflict
    ],
)
def test_critical(alt, battery, conflict, margin, expected):
    assert critical(alt, 400.0, battery, 0.20, conflict, margin=margin) is expected


def test_critical_validation():
    with pytest.raises(ValueError):
        critical(math.nan, 400.0, 0.5, 0.2, False)
    with pytest.raises(ValueError):
        critical(500.0, 400.0, 0.5, 0.2, False, margin=-0.1)


def test_decision_imports_only_numpy_and_stdlib():
    tree = ast.parse(Path(decision.__file__).read_text(encoding="utf-8"))
    roots = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            roots |= {a.name.split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module:
            roots.add(node.module.split(".")[0])
    assert roots <= {"__future__", "math", "operator", "dataclasses", "numpy"}
