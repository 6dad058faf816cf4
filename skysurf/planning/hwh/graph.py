"""The visibility graph over the perceived zones' corners (Eq. path2's remaining length)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from skysurf.planning.hwh.config import ZoneMap


@dataclass
class Graph:
    """Visibility graph of the perceived zones' corners towards one destination."""

    zones: ZoneMap | None
    corners: NDArray[np.float64]  # (n, 2)
    h_m: NDArray[np.float64]  # (n,) shortest remaining length to the destination
    nxt: NDArray[np.int64]  # (n,) next node on that path; n = the destination
    dest_xy: NDArray[np.float64]
    buffer: Any = None  # the perceived zones grown by the margin (prepared)
    margin_m: float = 0.0
    chains: dict[int, NDArray[np.float64]] = field(default_factory=dict)

    def chain(self, node: int) -> NDArray[np.float64]:
        """The polyline (m, 2) from corner ``node`` (or the destination) to the destination."""
        n = len(self.corners)
        got = self.chains.get(node)
        if got is None:
            pts = []
            k = node
            while k != n and len(pts) <= n:
                pts.append(self.corners[k])
                k = int(self.nxt[k])
            pts.append(self.dest_xy)
            got = np.array(pts)
            self.chains[node] = got
        return got

    def first_legs(
        self, xy: NDArray[np.float64], k: int = 1
    ) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
        """The ``k`` best nodes visible from ``xy`` (n = the destination), by total length.

        The total |xy - c| + h[c] of a node is exact when the node is visible, so testing the
        nodes in the order of their totals and stopping after ``k`` visible ones finds the
        best first legs without testing every corner (batches of 8 segments).
        """
        n = len(self.corners)
        if n == 0:
            return np.array([0], dtype=np.int64), np.array([np.hypot(*(self.dest_xy - xy))])
        ends = self._nodes
        total = np.hypot(ends[:, 0] - xy[0], ends[:, 1] - xy[1]) + self._h_all
        order = np.argsort(total, kind="stable")
        order = order[np.isfinite(total[order])]
        found: list[int] = []
        for lo in range(0, len(order), 8):
            chunk = order[lo : lo + 8]
            assert self.zones is not None
            clear = self.zones.segments_clear(xy, ends[chunk], self.margin_m)
            found.extend(int(c) for c in chunk[clear])
            if len(found) >= k:
                break
        nodes = np.array(found[:k], dtype=np.int64)
        return nodes, total[nodes]

    @property
    def _nodes(self) -> NDArray[np.float64]:
        got = self.__dict__.get("_nodes_cache")
        if got is None:
            got = np.vstack([self.corners, self.dest_xy[None]])
            self.__dict__["_nodes_cache"] = got
            self.__dict__["_h_cache"] = np.concatenate([self.h_m, [0.0]])
        return got

    @property
    def _h_all(self) -> NDArray[np.float64]:
        _ = self._nodes
        return self.__dict__["_h_cache"]


def build_graph(zones: ZoneMap | None, margin_m: float, dest_xy: NDArray[np.float64]) -> Graph:
    if zones is None or len(zones) == 0:
        empty = np.zeros(0, dtype=np.int64)
        return Graph(None, np.zeros((0, 2)), np.zeros(0), empty, dest_xy, margin_m=margin_m)
    c = np.asarray(zones.corners(margin_m), dtype=float)
    n = len(c)
    nodes = np.vstack([c, dest_xy[None]])
    iu, ju = np.triu_indices(n + 1, k=1)
    clear = zones.segments_clear(nodes[iu], nodes[ju], margin_m)
    w = np.full((n + 1, n + 1), np.inf)
    d = np.linalg.norm(nodes[iu] - nodes[ju], axis=1)
    w[iu[clear], ju[clear]] = d[clear]
    w[ju[clear], iu[clear]] = d[clear]
    # Dijkstra from the destination (node n) over the dense graph.
    dist = np.full(n + 1, np.inf)
    prev = np.full(n + 1, -1, dtype=np.int64)
    dist[n] = 0.0
    done = np.zeros(n + 1, dtype=bool)
    for _ in range(n + 1):
        cand = np.where(done, np.inf, dist)
        u = int(np.argmin(cand))
        if not np.isfinite(cand[u]):
            break
        done[u] = True
        alt = dist[u] + w[u]
        better = alt < dist
        dist[better] = alt[better]
        prev[better] = u
    return Graph(zones, c, dist[:n], prev[:n], dest_xy, zones.buffer(margin_m), margin_m)


def wrap(a: NDArray[np.float64] | float) -> Any:
    return (np.asarray(a) + math.pi) % (2.0 * math.pi) - math.pi


def bearing(dx: Any, dy: Any) -> Any:
    """True heading of a displacement (0 = north, clockwise)."""
    return np.arctan2(dx, dy)
