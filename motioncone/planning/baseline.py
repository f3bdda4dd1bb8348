"""The reactive pushing baseline the paper compares against (Krivic and Piater, 2019).

Keep robot, object and goal in a line: while pushing, a PID on the angle between the
robot-to-object and the object-to-goal directions steers the robot at a constant speed;
when the contact is lost (the box's centre beyond the bumper's end, or ahead of it by
more than a clearance) or the angle grows beyond a threshold, the robot repositions:
it backs off, drives to a point behind the object on the goal line, turns to face along
it, and pushes again. It knows nothing of the sticking constraint, so it slides the box.

Five hyper-parameters (the paper's count): ``speed``, ``kp``, ``ki``, ``kd`` and the
re-alignment threshold ``realign``. NumPy only (no CasADi).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .._checks import FloatArray, as_float_array
from .closed_loop import PlanRecord, to_task_frame

__all__ = ["ReactivePushController"]

#: Phases of the reactive controller.
PUSH, BACK, APPROACH, ALIGN = range(4)
#: Reversing time before a reposition, seconds; the approach point's clearance behind the
#: bumper's touching position, metres; heading tolerance of the approach and alignment,
#: radians; arrival tolerance, metres (fixed, not tuned: the paper counts five).
BACK_TIME, CLEARANCE, HEADING_TOL, ARRIVE_TOL = 1.5, 0.3, 0.05, 0.05


def _wrap(a: FloatArray) -> FloatArray:
    return (a + np.pi) % (2 * np.pi) - np.pi


@dataclass
class _State:
    phase: int = PUSH
    since: float = 0.0
    integral: float = 0.0
    last_error: float | None = None
    contacts_lost: int = 0


class ReactivePushController:
    """The reactive pushing baseline as a controller for :func:`~motioncone.sim.simulate_push`.

    Parameters
    ----------
    goals : array_like, shape (B, 2) or (2,)
        The object's goals in the task frame.
    d_ro : float
        Where the object's centre sits ahead of the robot while it touches, metres.
    bumper_half_width : float
        Half the bumper's width, metres: the box is lost when its centre is beyond it.
    start : array_like, shape (B, 3) or (3,), optional
        The simulator's start in the task frame (default the origin).
    period : float, optional
        Control period, seconds (default 0.05).
    tolerance : float, optional
        Delivery distance, metres (default 0.1).
    speed : float, optional
        Pushing and repositioning speed, m/s (default 0.2).
    kp, ki, kd : float, optional
        PID gains on the alignment angle (defaults 1.0, 0.05, 0.1).
    realign : float, optional
        Alignment angle beyond which the robot repositions, radians (default 0.6).
    omega_max : float, optional
        Largest yaw rate, rad/s (default 1.0).

    Examples
    --------
    >>> ctrl = ReactivePushController([2.0, 0.0], d_ro=0.66, bumper_half_width=0.335)
    >>> v, w = ctrl(0.0, np.zeros((1, 3)), np.array([[0.66, 0.0, 0.0]]))
    >>> float(v[0]), float(w[0])
    (0.2, 0.0)
    """

    def __init__(self, goals: ArrayLike, *, d_ro: float, bumper_half_width: float,
                 start: ArrayLike = (0, 0, 0), period: float = 0.05, tolerance: float = 0.1,
                 speed: float = 0.2, kp: float = 1.0, ki: float = 0.05, kd: float = 0.1,
                 realign: float = 0.6, omega_max: float = 1.0) -> None:
        g = as_float_array("goals", goals, meaning="object goals, metres")
        if g.shape[-1:] != (2,):
            raise ValueError(f"goals must have shape (B, 2) or (2,), got shape {g.shape}")
        self.goals = g.reshape(-1, 2)
        s = as_float_array("start", start)
        if s.shape[-1:] != (3,):
            raise ValueError(f"start must have shape (B, 3) or (3,), got shape {s.shape}")
        self.start = np.broadcast_to(s.reshape(-1, 3), (len(self.goals), 3)).copy()
        def number(name: str, value: float, strict: bool = True) -> float:
            return float(as_float_array(name, value, lower=0.0, strict=strict))

        self.d_ro, self.period = number("d_ro", d_ro), number("period", period)
        self.bumper_half_width = number("bumper_half_width", bumper_half_width)
        self.speed, self.realign = number("speed", speed), number("realign", realign)
        self.omega_max = number("omega_max", omega_max)
        self.tolerance = number("tolerance", tolerance, False)
        self.kp, self.ki, self.kd = (number(n, x, False) for n, x in
                                     (("kp", kp), ("ki", ki), ("kd", kd)))
        self.records = [PlanRecord() for _ in self.goals]
        self._states = [_State() for _ in self.goals]

    def __call__(self, t: float, robot_W: FloatArray,
                 object_W: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Commands ``(v, omega)``, shape (B,), for the batch's current poses."""
        robot = to_task_frame(self.start, robot_W)
        obj = to_task_frame(self.start, object_W)
        out = np.zeros((len(self.goals), 2))
        for i, goal in enumerate(self.goals):
            rec = self.records[i]
            if rec.reached is None and np.hypot(*(obj[i, :2] - goal)) < self.tolerance:
                rec.reached = t
            if rec.reached is None:
                out[i] = self._command(t, self._states[i], robot[i], obj[i, :2], goal)
            rec.commands.append((t, *out[i]))
        return out[:, 0].copy(), out[:, 1].copy()

    @property
    def contacts_lost(self) -> list[int]:
        """How often each configuration lost the box (or re-aligned) and repositioned."""
        return [s.contacts_lost for s in self._states]

    def _command(self, t: float, st: _State, robot: FloatArray, obj: FloatArray,
                 goal: FloatArray) -> tuple[float, float]:
        """One configuration's command, by phase."""
        to_goal = goal - obj
        line = float(np.arctan2(to_goal[1], to_goal[0]))
        if st.phase == PUSH:
            return self._push(t, st, robot, obj, line)
        if st.phase == BACK:
            if t - st.since >= BACK_TIME:
                st.phase, st.since = APPROACH, t
            return -self.speed, 0.0
        if st.phase == APPROACH:
            target = obj - (self.d_ro + CLEARANCE) * np.array([np.cos(line), np.sin(line)])
            gap = target - robot[:2]
            if np.hypot(*gap) < ARRIVE_TOL:
                st.phase, st.since = ALIGN, t
                return 0.0, 0.0
            return self._drive_to(robot, float(np.arctan2(gap[1], gap[0])))
        err = float(_wrap(line - robot[2]))  # ALIGN: turn in place along the goal line
        if abs(err) < HEADING_TOL:
            st.phase, st.since, st.integral, st.last_error = PUSH, t, 0.0, None
        return 0.0, float(np.clip(2.0 * err, -self.omega_max, self.omega_max))

    def _drive_to(self, robot: FloatArray, heading: float) -> tuple[float, float]:
        err = float(_wrap(heading - robot[2]))
        w = float(np.clip(2.0 * err, -self.omega_max, self.omega_max))
        return (self.speed if abs(err) < 0.3 else 0.0), w

    def _push(self, t: float, st: _State, robot: FloatArray, obj: FloatArray,
              line: float) -> tuple[float, float]:
        c, s = np.cos(robot[2]), np.sin(robot[2])
        rel = obj - robot[:2]
        x_r, y_r = c * rel[0] + s * rel[1], -s * rel[0] + c * rel[1]
        err = float(_wrap(line - np.arctan2(rel[1], rel[0])))
        lost = abs(y_r) > self.bumper_half_width or x_r > self.d_ro + CLEARANCE
        if lost or abs(err) > self.realign:
            st.phase, st.since = BACK, t
            st.contacts_lost += 1
            return 0.0, 0.0
        st.integral += err * self.period
        deriv = 0.0 if st.last_error is None else (err - st.last_error) / self.period
        st.last_error = err
        w = self.kp * err + self.ki * st.integral + self.kd * deriv
        return self.speed, float(np.clip(w, -self.omega_max, self.omega_max))
