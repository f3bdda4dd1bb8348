"""A closed-loop push in two phases: the simulator as a planner's plant.

Run: python examples/closed_loop_push.py

Phase 1: a 20 Hz controller, given the simulation state, steers the box towards a
waypoint and projects its commands into the stable cone of the curvature bounds with a
margin (``CurvatureBounds.project``); it stops the simulation when the box is there.
Phase 2: the robot is repositioned behind another face of the box where it lies
(``SimState.against``) and pushes it on. A finite bumper (as wide as the face) and the
robot's body are part of the plant throughout.
"""

from __future__ import annotations

import numpy as np

from motioncone import PushConfiguration, compute_curvature_bounds
from motioncone.cases import HUSKY_BODY, PAPER_MU
from motioncone.sim import Command, SimState, simulate_push

MU = PAPER_MU
BODY = HUSKY_BODY  # the Husky behind its bumper line
MARGIN = 0.1  # give up a tenth of the bounds' half-width on each side


def steer(push: PushConfiguration, goal: np.ndarray, tolerance: float = 0.02):
    """Head the box for ``goal`` at 0.1 m/s within the stable cone; stop when there."""
    bounds = compute_curvature_bounds(push)

    def controller(state: SimState) -> Command:
        dx, dy = goal - state.object_W[:2]
        heading = np.arctan2(dy, dx) - state.robot_W[2]
        v, w = bounds.project(0.1, 0.3 * np.sin(heading), margin=MARGIN)
        arrived = np.hypot(dx, dy) < tolerance
        return Command(v, w, arrived or bool(state.contact_lost))

    return controller


def main() -> None:
    face0 = PushConfiguration.from_bumper(MU, 0.66, depth=0.32, width=0.48, bumper_width=0.48)
    waypoint = np.array([2.5, 1.0])
    one = simulate_push(face0, duration=60.0, controller=steer(face0, waypoint),
                        control_period=0.05, body=BODY)
    end = one.final_state
    print(f"phase 1: stopped={one.stopped} at t = {end.t:.2f} s, box at "
          f"{end.object_W.round(3).tolist()}, modes {sorted(set(one.mode_names.tolist()))}")
    # phase 2: the bumper on the box's -y face (face 1), which is 0.32 m wide
    face1 = PushConfiguration.from_bumper(MU, 0.5, depth=0.48, width=0.32, bumper_width=0.32)
    start = SimState.against(face1, end.object_W, face=1, gap=0.05, t=end.t)
    goal = end.object_W[:2] + 1.0 * np.array([-np.sin(end.object_W[2]),
                                              np.cos(end.object_W[2])])
    two = simulate_push(face1, duration=60.0, start=start, controller=steer(face1, goal),
                        control_period=0.05, body=BODY)
    fin = two.final_state
    made = int(np.argmax(two.contact > 0))
    print(f"phase 2: contact made at t = {two.t[made]:.2f} s, stopped={two.stopped} at "
          f"t = {fin.t:.2f} s, box at {fin.object_W.round(3).tolist()}, "
          f"{np.hypot(*(fin.object_W[:2] - goal)) * 100:.1f} cm from its goal")
    assert one.stopped and two.stopped
    assert np.hypot(*(end.object_W[:2] - waypoint)) < 0.02
    assert np.hypot(*(fin.object_W[:2] - goal)) < 0.02
    # no slide on the bumper once in contact: the projected commands stick
    assert one.slid_distance < 1e-9 and np.ptp(two.object_R[made:, :2], axis=0).max() < 1e-9
    assert not one.blocked.any() and not two.blocked.any()


if __name__ == "__main__":
    main()
