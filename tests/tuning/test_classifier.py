"""The dominance classifier learns the relation from action pairs: >= 90 % on held-out pairs."""

from __future__ import annotations

import numpy as np

from skysurf.tuning.classifier import DominanceClassifier
from skysurf.tuning.dominance import pair_dataset

A = np.array([0.2, 0.3, 0.7])
B = np.array([0.8, 0.6, 0.3])


def synthetic_rewards(x: np.ndarray) -> np.ndarray:
    """Two conflicting costs of a 3-D action: squared distances to two optima."""
    return np.column_stack([((x - A) ** 2).sum(1), ((x - B) ** 2).sum(1)])


def test_accuracy_on_held_out_synthetic_pairs():
    rng = np.random.default_rng(0)
    train_x, test_x = rng.random((60, 3)), rng.random((40, 3))  # disjoint actions
    pairs, labels = pair_dataset(train_x, synthetic_rewards(train_x))
    test_pairs, test_labels = pair_dataset(test_x, synthetic_rewards(test_x))
    clf = DominanceClassifier(3, seed=7).fit(pairs, labels)
    acc = clf.accuracy(test_pairs, test_labels)
    assert acc >= 0.90, acc
    pred = clf.predict(test_pairs)
    for lab in (-1, 1):  # it learned dominance, not just the majority label 0
        recall = np.mean(pred[test_labels == lab] == lab)
        assert recall >= 0.8, (lab, recall)
    # the pair and its swap get opposite labels
    swapped = np.hstack([test_pairs[:, 3:], test_pairs[:, :3]])
    np.testing.assert_array_equal(clf.predict(swapped), -pred)


def test_same_seed_same_network():
    rng = np.random.default_rng(1)
    x = rng.random((15, 3))
    pairs, labels = pair_dataset(x, synthetic_rewards(x))
    p1 = DominanceClassifier(3, seed=3).fit(pairs, labels).predict_proba(pairs)
    p2 = DominanceClassifier(3, seed=3).fit(pairs, labels).predict_proba(pairs)
    np.testing.assert_array_equal(p1, p2)
