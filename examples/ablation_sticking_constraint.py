"""Ablation: pushing to a goal with and without the sticking-contact constraint.

Run: python examples/ablation_sticking_constraint.py

A pure-pursuit controller steers the robot towards a goal for the box, at 20 Hz (its
command held between calls), with a bumper as wide as the box and the robot's body
behind it. Without the constraint it commands whatever curvature it likes: the box
slides along the bumper (about 20 cm, part-way off its end) for the goals that need sharp
turns; with the constraint the curvature is clipped to [k_min, k_max] and the box stays
put on the bumper, and the goals that need a sharper turn are missed (the paper's Fig.
"without the sticking contact constraint").
"""

from __future__ import annotations

import numpy as np

from motioncone import PushConfiguration, compute_curvature_bounds
from motioncone.cases import HUSKY_BODY, PAPER_MU
from motioncone.sim import MODES, pursuit_controller, simulate_push

MU = PAPER_MU
PUSH = PushConfiguration.from_bumper(MU, 0.66, depth=0.32, width=0.48, bumper_width=0.48)
BODY = HUSKY_BODY  # the Husky behind its bumper line
GOALS = np.array([[3.5, 1.0], [2.0, 1.5], [1.5, -2.0]])  # box goals in the world, metres


def controller(goals: np.ndarray, constrained: bool):
    """Pure pursuit of the goals, with or without the curvature bounds."""
    if not constrained:
        return pursuit_controller(goals, d_ro=float(PUSH.d_ro))
    b = compute_curvature_bounds(PUSH)
    return pursuit_controller(goals, d_ro=float(PUSH.d_ro), k_min=b.k_min, k_max=b.k_max)


def main() -> None:
    n = len(GOALS)
    results = {}
    for constrained in (False, True):
        tr = simulate_push(PUSH, v=np.zeros(n), duration=40.0, dt=0.01, body=BODY,
                           controller=controller(GOALS, constrained), control_period=0.05)
        results[constrained] = tr
        label = "with" if constrained else "without"
        for i, g in enumerate(GOALS):
            modes = set(np.array(MODES)[tr.mode[i]].tolist())
            miss = np.hypot(*(tr.object_W[i, -1, :2] - g))
            lost = int(np.sum((tr.contact[i, :-1] > 0) & (tr.contact[i, 1:] == 0)))
            print(f"{label:7s} constraint, goal {g}: slid {tr.slid_distance[i] * 100:6.2f} cm, "
                  f"box {miss:.2f} m from goal, contact lost {lost}x, modes {sorted(modes)}")
    assert np.all(results[True].slid_distance < 1e-9)
    assert np.all(results[True].contact > 0)
    assert np.any(results[False].slid_distance > 0.05)


if __name__ == "__main__":
    main()
