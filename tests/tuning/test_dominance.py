"""Dominance labels on hand cases, and the helpers built on them."""

from __future__ import annotations

import numpy as np
import pytest

from skysurf.tuning.dominance import (
    constrained_label_matrix,
    dominance_label,
    front_ranks,
    label_matrix,
    non_dominated,
    pair_dataset,
)


@pytest.mark.parametrize(
    ("ci", "cj", "label"),
    [
        ([1, 2], [2, 3], -1),  # ci better everywhere
        ([1, 3], [1, 4], -1),  # all <=, some <
        ([2, 3], [1, 2], 1),  # cj dominates
        ([1, 4], [1, 3], 1),
        ([1, 4], [2, 3], 0),  # trade-off: mutually non-dominated
        ([2, 2], [2, 2], 0),  # equal
        ([0.5, 0.5, 0.5], [0.5, 0.5, 0.6], -1),
        ([0.5, 0.7, 0.5], [0.5, 0.5, 0.6], 0),
    ],
)
def test_dominance_label_hand_cases(ci, cj, label):
    assert dominance_label(ci, cj) == label
    assert dominance_label(cj, ci) == -label  # antisymmetric
    assert label_matrix(np.array([ci]), np.array([cj]))[0, 0] == label


def test_label_matrix_matches_the_pairwise_rule():
    rng = np.random.default_rng(0)
    c = rng.integers(0, 3, size=(12, 3)).astype(float)  # ties on purpose
    m = label_matrix(c, c)
    for i in range(len(c)):
        for j in range(len(c)):
            assert m[i, j] == dominance_label(c[i], c[j])


def test_fronts():
    c = np.array([[1, 5], [2, 2], [5, 1], [3, 3], [4, 4], [2, 2]])
    np.testing.assert_array_equal(non_dominated(c), [True, True, True, False, False, True])
    np.testing.assert_array_equal(front_ranks(c), [0, 0, 0, 1, 2, 0])


def test_constrained_labels():
    c = np.array([[1.0, 1.0], [5.0, 5.0], [2.0, 0.5]])
    v = np.array([0.3, 0.0, 0.0])  # the first is infeasible, however good its scores
    m = constrained_label_matrix(c, v, c, v)
    assert m[0, 1] == 1 and m[1, 0] == -1  # feasible beats infeasible
    assert m[1, 2] == 1  # Pareto among feasible
    worse = constrained_label_matrix(c[:1], [0.5], c[:1], [0.3])
    assert worse[0, 0] == 1  # the larger violation is dominated


def test_pair_dataset_orders_every_pair():
    x = np.arange(6.0).reshape(3, 2)
    c = np.array([[1.0, 1.0], [2.0, 2.0], [0.0, 3.0]])
    pairs, labels = pair_dataset(x, c)
    assert pairs.shape == (6, 4)
    for row, lab in zip(pairs, labels, strict=True):
        i, j = int(row[0] // 2), int(row[2] // 2)
        assert lab == dominance_label(c[i], c[j])
