"""Seeded random symbolic states with table-like fact densities, for tests and benchmarks.

The facts come from a crude 2D picture of a cluttered table, not from independent coin
flips, so their densities and correlations resemble what the state generator produces
(Sec. 4.4): objects are discs at random places (the table region shrinks with
``clutter``), each with its principal directions (dir2 = -dir1, dir4 = -dir3);

- ``(block_grasp a b)``: a is closer than ``grasp_reach`` to b and lies near b's closing axis
  (dir3/dir4: the fingers open across the first principal axis);
- ``(block_push a b d)``: a is in b's push corridor along d (it would be hit) or right behind b
  (it takes the gripper's pushing pose);
- ``(on a b)``: some objects stand on a near neighbour (no cycles, one support each);
- ``ik_unfeasible_*``: a few objects have unreachable grasp or push poses;
- push costs follow Sec. 3.4.3: ceil(exp(k (n - d_min))) with k = 100, n = 0.05 m and a
  random clearance d_min of the pushing pose.
"""

from __future__ import annotations

import math
import random

from tcf.planning.state import DIRECTIONS, validate_state
from tcf.symbolic import SymbolicState


def push_cost_of_clearance(d_min: float, k: float = 100.0, n: float = 0.05) -> int:
    """The thesis's push cost ceil(exp(k (n - d_min))), 1 when d_min >= n."""
    return max(1, math.ceil(math.exp(k * (n - d_min))))


def random_state(
    n_objects: int,
    seed: int,
    *,
    clutter: float = 1.0,
    p_on: float = 0.1,
    p_ik: float = 0.1,
    goal_fraction: float = 1.0,
) -> SymbolicState:
    """A random state of ``n_objects`` objects ``o0..``; the same seed gives the same state.

    ``clutter`` scales the density (1: about one neighbour in reach per object), ``p_on``
    and ``p_ik`` are per-object probabilities of standing on a neighbour and of unreachable
    poses, ``goal_fraction`` < 1 keeps only that share of the objects in the goal.
    """
    rng = random.Random(seed)
    objects = [f"o{i}" for i in range(n_objects)]
    side = 0.14 * math.sqrt(n_objects) / max(clutter, 1e-3)  # m; ~0.1 m^2 per object at clutter 1
    pos = {o: (rng.uniform(0.0, side), rng.uniform(0.0, side)) for o in objects}
    theta = {o: rng.uniform(0.0, math.pi) for o in objects}
    radius = {o: rng.uniform(0.02, 0.04) for o in objects}
    facts: set[tuple[str, ...]] = set()

    def axes(o: str) -> dict[str, tuple[float, float]]:
        c, s = math.cos(theta[o]), math.sin(theta[o])
        return {"dir1": (c, s), "dir2": (-c, -s), "dir3": (-s, c), "dir4": (s, -c)}

    grasp_reach, push_length, pose_depth = 0.10, 0.15, 0.08  # m
    for b in objects:
        ax = axes(b)
        for a in objects:
            if a == b:
                continue
            dx, dy = pos[a][0] - pos[b][0], pos[a][1] - pos[b][1]
            dist = math.hypot(dx, dy)
            gap = dist - radius[a] - radius[b]
            # Grasp: the fingers close along dir1, so neighbours near that axis block them.
            along_closing = abs(dx * ax["dir1"][0] + dy * ax["dir1"][1])
            if gap < 0.015 or (dist < grasp_reach and along_closing > 0.8 * dist):
                facts.add(("block_grasp", a, b))
            for d in DIRECTIONS:
                ux, uy = ax[d]
                ahead = dx * ux + dy * uy  # > 0: a is in front of b along d
                lateral = abs(-dx * uy + dy * ux)
                width = 0.8 * (radius[a] + radius[b])
                hit = 0.0 < ahead < push_length and lateral < width
                behind = -pose_depth < ahead < 0.0 and lateral < 0.5 * width
                if hit or behind:
                    facts.add(("block_push", a, b, d))

    # Stacks: each object may stand on one earlier-ordered near neighbour (no cycles).
    order = objects[:]
    rng.shuffle(order)
    for i, a in enumerate(order):
        if i and rng.random() < p_on:
            below = min(order[:i], key=lambda b: math.dist(pos[a], pos[b]))
            facts.add(("on", a, below))

    for o in objects:
        if rng.random() < p_ik:
            facts.add(("ik_unfeasible_grasp", o))
        for d in DIRECTIONS:
            if rng.random() < p_ik:
                facts.add(("ik_unfeasible_dir", o, d))

    push_costs = {}
    for o in objects:
        for d in DIRECTIONS:
            c = push_cost_of_clearance(rng.uniform(0.0, 0.09))
            if c != 1:
                push_costs[(o, d)] = c
    goal = None
    if goal_fraction < 1.0:
        k = max(1, round(goal_fraction * n_objects))
        goal = sorted(rng.sample(objects, k), key=objects.index)
    return validate_state(SymbolicState(objects, facts, push_costs, goal))
