#!/usr/bin/env python3
"""Runs PyVRP on one TSPTW instance (LKH-3 `.tsptw` format) and prints its tour.

Usage: pyvrp-tsptw.py [--cpu] INSTANCE.tsptw SECONDS [SEED]

The instance is one vehicle that starts and ends at the depot (node 1) within the
depot's window, every customer a required client with its window, distance =
duration = the matrix entry. PyVRP stops after SECONDS of wall time
(`MaxRuntime`), or with --cpu after SECONDS of this thread's CPU time (PyVRP
solves in the calling thread). Output, one item a line:

    solver pyvrp <version>
    feasible yes|no
    cost <PyVRP's objective>
    tour <node ids of the customers in visit order, 1-based as in the file>

`evplan bench --tsptw` reads these lines and checks the tour itself (the cost
printed here is PyVRP's own number, only for the record).
"""

import sys
import time
from importlib.metadata import version

import numpy as np
from pyvrp import Client, Depot, Location, ProblemData, VehicleType, solve
from pyvrp.stop import MaxRuntime


def read_tsptw(path):
    """The matrix (N x N ints) and the windows (N pairs) of a `.tsptw` file."""
    with open(path) as f:
        lines = f.read().splitlines()
    dim = None
    k = 0
    while k < len(lines):
        line = lines[k].strip()
        k += 1
        if line.startswith("EDGE_WEIGHT_SECTION"):
            break
        if ":" in line:
            key, value = line.split(":", 1)
            if key.strip() == "DIMENSION":
                dim = int(value)
    if dim is None:
        raise SystemExit(f"{path}: no DIMENSION before EDGE_WEIGHT_SECTION")
    tokens = []
    while k < len(lines) and not lines[k].strip().startswith("TIME_WINDOW_SECTION"):
        tokens.extend(lines[k].split())
        k += 1
    if len(tokens) != dim * dim:
        raise SystemExit(f"{path}: {len(tokens)} matrix entries, want {dim * dim}")
    matrix = np.array([int(float(t)) for t in tokens], dtype=np.int64).reshape(dim, dim)
    k += 1
    windows = [None] * dim
    while k < len(lines):
        line = lines[k].strip()
        k += 1
        if line.startswith("DEPOT_SECTION") or line.startswith("EOF"):
            break
        if not line:
            continue
        node, early, late = (int(float(x)) for x in line.split())
        windows[node - 1] = (early, late)
    if any(w is None for w in windows):
        raise SystemExit(f"{path}: TIME_WINDOW_SECTION misses nodes")
    return matrix, windows


class MaxThreadCpu:
    """Stops after SECONDS of the calling thread's CPU time."""

    def __init__(self, seconds):
        self.end = time.thread_time() + seconds

    def __call__(self, best_cost):
        return time.thread_time() >= self.end


def main():
    args = sys.argv[1:]
    cpu = bool(args) and args[0] == "--cpu"
    if cpu:
        args = args[1:]
    if len(args) not in (2, 3):
        raise SystemExit(__doc__)
    path, seconds = args[0], float(args[1])
    seed = int(args[2]) if len(args) == 3 else 1
    matrix, windows = read_tsptw(path)
    n = len(windows)
    (d_early, d_late) = windows[0]
    data = ProblemData(
        locations=[Location(x=0, y=0) for _ in range(n)],
        clients=[
            Client(location=i, tw_early=a, tw_late=b)
            for i, (a, b) in enumerate(windows[1:], start=1)
        ],
        depots=[Depot(location=0, tw_early=d_early, tw_late=d_late)],
        vehicle_types=[
            VehicleType(num_available=1, tw_early=d_early, tw_late=d_late)
        ],
        distance_matrices=[matrix],
        duration_matrices=[matrix],
    )
    assert data.num_locations == n
    stop = MaxThreadCpu(seconds) if cpu else MaxRuntime(seconds)
    result = solve(data, stop=stop, seed=seed, display=False)
    best = result.best
    routes = best.routes()
    clients = data.clients()
    tour = [
        clients[act.idx].location + 1
        for route in routes
        for act in route
        if act.is_client()
    ]
    print(f"solver pyvrp {version('pyvrp')}")
    print(f"feasible {'yes' if best.is_feasible() else 'no'}")
    print(f"cost {result.cost()}")
    print("tour " + " ".join(str(c) for c in tour))


if __name__ == "__main__":
    main()
