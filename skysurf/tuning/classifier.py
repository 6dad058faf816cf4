"""DLnT's dominance classifier: a feed-forward network on a concatenated pair of actions.

Input [x_i, x_j] (two unit-cube gain vectors, mapped to [-1, 1]); output the three
dominance labels of their score vectors (-1: i dominates j, 0: neither, +1: j dominates i),
trained with cross-entropy (class-balanced) by full-batch Adam. The relation is
antisymmetric, so predictions average the pair and its swap (with -1 and +1 exchanged).
torch is imported here only, when a classifier is built; its weights are initialised from a
`torch.Generator` seeded by the caller, never from torch's global generator.
"""

from __future__ import annotations

import math
from contextlib import contextmanager
from dataclasses import dataclass

import numpy as np

from skysurf.tuning.dominance import LABELS


@contextmanager
def one_thread(torch):
    """Run torch on one intra-op thread (restored after): for networks this small, threads
    only add overhead, and on a shared machine they cost several times the work itself."""
    before = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        yield
    finally:
        torch.set_num_threads(before)


@dataclass(frozen=True)
class ClassifierConfig:
    """Network and training settings (two hidden layers of 64)."""

    hidden: int = 64
    epochs: int = 300
    lr: float = 0.01
    weight_decay: float = 1e-4
    balanced: bool = True  # weight classes by inverse frequency in the loss


class DominanceClassifier:
    """Predicts the dominance label of a pair of actions."""

    def __init__(self, dim: int, seed: int, config: ClassifierConfig | None = None):
        import torch
        from torch import nn

        self._torch = torch
        self.dim = dim
        self.config = cfg = config or ClassifierConfig()
        gen = torch.Generator().manual_seed(int(seed) % 2**63)
        layers = [nn.Linear(2 * dim, cfg.hidden), nn.Linear(cfg.hidden, cfg.hidden)]
        layers.append(nn.Linear(cfg.hidden, len(LABELS)))
        with torch.no_grad():
            for layer in layers:  # PyTorch's default init, drawn from our generator
                nn.init.kaiming_uniform_(layer.weight, a=math.sqrt(5), generator=gen)
                bound = 1.0 / math.sqrt(layer.in_features)
                nn.init.uniform_(layer.bias, -bound, bound, generator=gen)
        self.net = nn.Sequential(layers[0], nn.ReLU(), layers[1], nn.ReLU(), layers[2])
        self.train_accuracy = math.nan

    def _tensor(self, pairs: np.ndarray):
        return self._torch.as_tensor(2.0 * np.asarray(pairs, dtype=np.float32) - 1.0)

    def fit(self, pairs: np.ndarray, labels: np.ndarray) -> DominanceClassifier:
        """Train on pairs (n, 2 dim) with labels in {-1, 0, +1}."""
        torch = self._torch
        cfg = self.config
        x = self._tensor(pairs)
        y = torch.as_tensor(np.searchsorted(LABELS, np.asarray(labels)), dtype=torch.long)
        counts = torch.bincount(y, minlength=len(LABELS)).to(torch.float32)
        if cfg.balanced:
            weight = torch.where(counts > 0, counts.sum() / (len(LABELS) * counts), 0.0)
        else:
            weight = torch.ones(len(LABELS))
        loss_fn = torch.nn.CrossEntropyLoss(weight=weight)
        opt = torch.optim.Adam(self.net.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)
        self.net.train()
        with one_thread(torch):
            for _ in range(cfg.epochs):
                opt.zero_grad()
                loss = loss_fn(self.net(x), y)
                loss.backward()
                opt.step()
        self.train_accuracy = self.accuracy(pairs, labels)
        return self

    def predict_proba(self, pairs: np.ndarray) -> np.ndarray:
        """Probabilities (n, 3) of the labels (-1, 0, +1), symmetrised over the swap."""
        torch = self._torch
        pairs = np.atleast_2d(pairs)
        d = self.dim
        swapped = np.hstack([pairs[:, d:], pairs[:, :d]])
        self.net.eval()
        with torch.no_grad(), one_thread(torch):
            p = torch.softmax(self.net(self._tensor(pairs)), dim=1).numpy()
            q = torch.softmax(self.net(self._tensor(swapped)), dim=1).numpy()
        return 0.5 * (p + q[:, ::-1])

    def predict(self, pairs: np.ndarray) -> np.ndarray:
        return np.asarray(LABELS)[np.argmax(self.predict_proba(pairs), axis=1)]

    def accuracy(self, pairs: np.ndarray, labels: np.ndarray) -> float:
        return float(np.mean(self.predict(pairs) == np.asarray(labels)))
