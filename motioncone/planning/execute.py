"""A push plan run on a plant, step by step, in closed loop on the measured world.

The world carries over from step to step: each step starts in the true state the previous
one left (:attr:`~motioncone.sim.PushTrajectory.final_state`: the robot's pose, the box's
pose, the face), never re-seated. By default the plant is the quasi-static simulator
(:func:`~motioncone.sim.simulate_push` with the robot's body); any object with the
``run(push, start, controller, *, duration, control_period) -> PushTrajectory`` of a
plant runs the steps instead.

* A :class:`~motioncone.planning.reposition.PushPhase` runs its face's push under a
  controller: by default :func:`path_tracking_controller`, which follows the phase's
  robot path (its curvature fed forward, lateral and heading errors fed back) with every
  command projected into the face's bounds; ``run_push`` gives the NMPC tracking the
  phase's box path, modelling the box where it is measured on the bumper
  (:class:`~motioncone.planning.closed_loop.MPCController`).
* A :class:`~motioncone.planning.reposition.Repositioning` is driven by the robot: its
  way is planned again round the box where it really lies
  (:func:`~motioncone.planning.reposition.repositioning_path`) and followed by
  :func:`repositioning_controller` (within the robot's speed and acceleration limits,
  :class:`~motioncone.planning.limits.RobotLimits`) on the plant, the robot's body
  against the box at rest where it lies. It is checked: the robot's footprint (a
  rectangle behind the bumper line) must not touch the box's rectangle between leaving
  one face and reaching the next, and must stay in the workspace and out of the
  obstacles.

**Replanning** (``replan=True``, the default). During a push phase the measured box is
compared with the phase's box path every control period: farther than
:data:`REPLAN_DISTANCE` (0.10 m) from it, turned more than :data:`REPLAN_HEADING`
(10 deg) from its heading there, or moved on the bumper by more than
:data:`SLIDE_THRESHOLD` (2 cm, a slide) since the phase began, the phase stops and the
rest of the plan is planned again globally
(:func:`~motioncone.planning.reposition.plan_repositioning_push`) from the measured
world: the box where it is, the face on the bumper. At most :data:`MAX_REPLANS` times;
:attr:`PlanExecution.replans` counts them and each :class:`StepResult` says which plan
it came from (:attr:`StepResult.plan_index`) and why it left its plan
(:attr:`StepResult.left_plan`). When no plan is found from the measured world, the
push is not dropped: it carries on from where it stopped, its controller tracking the
rest of its path, and is not cut again (:attr:`StepResult.resumed`); the plan's later
steps follow. Once the replans are used up no push is cut. A repositioning's way is
planned again round the box where it really lies; when there is none (the box is not
where the plan left it, or an obstacle the plan did not know is in the way), the rest of
the plan is planned again from the measured world before the robot moves (a replan; the
plan's own way is driven only when that fails too).

**Disturbances** (``disturbances=[(t, dx, dy, dtheta), ...]``): at ``t`` seconds of the
execution's clock the box is moved by ``(dx, dy, dtheta)`` in W between two pieces of the
plant's run (a knock); the step's controller carries on from the moved world.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._checks import FloatArray, as_float_array, as_scalar
from ..bounds import CurvatureBounds, compute_curvature_bounds
from ..cases import HUSKY_BODY
from ..outcome import Status
from ..poses import QUARTER_TURN, wrap_angle
from ..push import PushConfiguration
from ..sim import Command, PushTrajectory, RobotBody, SimState, simulate_push
from ..sim.controller import Controller
from . import world
from .closed_loop import bumper_slide, contact_bounds, push_metrics, seated
from .limits import RobotLimits
from .paths import PushPath
from .reposition import (
    PushPhase,
    PushPlan,
    Repositioning,
    box_from_robot,
    face_pushes,
    plan_repositioning_push,
    repositioning_path,
    robot_from_box,
)
from .world import EllipticalObstacle, Obstacle, as_obstacles, as_workspace, heading_error

__all__ = ["PlanExecution", "StepResult", "execute_plan", "path_tracking_controller",
           "repositioning_controller"]

#: Lateral (1/m^2) and heading (1/m) gains of :func:`path_tracking_controller`.
TRACKING_GAINS = (4.0, 2.0)
#: Extra simulated seconds a phase may take beyond its length at the speed.
SLACK = 5.0


def path_tracking_controller(path: PushPath, bounds: tuple[float, float], *,
                             speed: float = 0.5, period: float = 0.05,
                             gains: tuple[float, float] = TRACKING_GAINS,
                             step: float = 0.005,
                             push: PushConfiguration | None = None) -> Controller:
    r"""A controller that drives the robot along ``path``, never outside ``bounds``.

    At each call the nearest point of the path ahead of the last one (within a window of
    half a metre, so loops are followed in order) gives the path's curvature
    :math:`k_p`, the lateral error :math:`e_y` and the heading error :math:`e_\theta` of
    the robot; the command is :math:`v` = ``speed`` (slowed to arrive at the path's end
    within one period) and :math:`\omega = k v`, with
    :math:`k = \mathrm{clip}(k_p - g_y e_y - g_\theta e_\theta, k_{min}, k_{max})`.
    With the face's ``push`` the bounds are those of the contact measured that period
    (the box's offset on the bumper, :func:`~motioncone.planning.closed_loop.contact_bounds`,
    kept within ``bounds``) while the box touches. It asks to stop at the end of the
    path.

    Parameters
    ----------
    path : PushPath
        The robot's path.
    bounds : CurvatureBounds or tuple of float
        ``(k_min, k_max)``, 1/m, ``k_min <= k_max`` (an infinite side: no limit there).
    speed : float, optional
        Forward speed, m/s (default 0.5).
    period : float, optional
        The control period, seconds (default 0.05).
    gains : tuple of float, optional
        ``(g_y, g_theta)``, default :data:`TRACKING_GAINS`.
    step : float, optional
        Spacing of the path's samples, metres (default 0.005).
    push : PushConfiguration, optional
        The pushed face's push: hold the measured contact's bounds (default None: hold
        ``bounds`` only).

    Returns
    -------
    callable
        ``controller(state) -> Command(v, omega, stop)`` for
        :func:`~motioncone.sim.simulate_push` (batch of one).

    Raises
    ------
    ValueError
        For bounds with a NaN or ``k_min > k_max`` (an infeasible push's), a path that
        is not a :class:`PushPath`, a ``speed``, ``period`` or ``step`` that is not one
        finite number > 0 (or samples the path in more than
        :data:`MAX_TRACKING_SAMPLES` points), negative ``gains``; the message names it.

    Examples
    --------
    >>> from motioncone.planning.paths import PathSegment
    >>> p = PushPath((0.0, 0.0, 0.0), (PathSegment("L", 0.3, 1.0),))
    >>> c = path_tracking_controller(p, (-0.3, 0.3))
    >>> from motioncone.sim import SimState
    >>> from motioncone.cases import PAPER_PUSH
    >>> v, w, stop = c(SimState.flush(PAPER_PUSH))
    >>> float(v), round(float(w / v), 6), bool(stop)
    (0.5, 0.3, False)
    """
    lo, hi = _tracking_bounds(bounds)
    if not isinstance(path, PushPath):
        raise ValueError(f"path must be a PushPath, got {type(path).__name__}")
    if push is not None and not isinstance(push, PushConfiguration):
        raise ValueError(f"push must be a PushConfiguration or None, got {push!r}")
    speed, period, step = (_one_number(n, x, m) for n, x, m in (
        ("speed", speed, "forward speed, m/s"), ("period", period, "seconds"),
        ("step", step, "metres")))
    gain = as_float_array("gains", gains, lower=0.0, meaning="(g_y, g_theta)")
    if gain.shape != (2,):
        raise ValueError(f"gains must be (g_y, g_theta), got shape {gain.shape}")
    g_y, g_theta = (float(g) for g in gain)
    if path.length / step > MAX_TRACKING_SAMPLES:
        raise ValueError(f"step must sample the path's {path.length:g} m in at most "
                         f"{MAX_TRACKING_SAMPLES} points, got step={step!r}")
    poses = path.sample(step)
    ds = np.hypot(*np.diff(poses[:, :2], axis=0).T)
    arc = np.concatenate([[0.0], np.cumsum(ds)])
    lengths = np.cumsum([g.length for g in path.segments])
    kinds = np.array([g.curvature for g in path.segments] or [0.0])
    curv = kinds[np.minimum(np.searchsorted(lengths, arc + 1e-12), len(kinds) - 1)]
    window = int(np.ceil(0.5 / step))
    track: dict[str, Any] = {"i": 0, "seat": None, "k": (lo, hi)}

    def held(state: SimState) -> tuple[float, float]:
        """The bounds of the contact measured now (cached to 1 mm)."""
        if push is None or not np.all(np.asarray(state.contact) != 0):
            return track["k"]
        seat = np.asarray(state.object_R, float).reshape(-1, 3)[0, :2]
        if track["seat"] is None or np.max(np.abs(seat - track["seat"])) > 1e-3:
            track["seat"] = seat
            try:
                b = contact_bounds(push, seat)
                track["k"] = (max(lo, float(b.k_min)), min(hi, float(b.k_max)))
            except ValueError:  # the face barely on the bumper: keep the last
                pass
        return track["k"]

    def controller(state: SimState) -> Command:
        r = np.asarray(state.robot_W, float).reshape(-1, 3)[0]
        i0 = track["i"]
        near = poses[i0:i0 + window]
        i = i0 + int(np.argmin(np.hypot(near[:, 0] - r[0], near[:, 1] - r[1])))
        track["i"] = i
        p = poses[i]
        c, s = np.cos(p[2]), np.sin(p[2])
        ex, ey = c * (r[0] - p[0]) + s * (r[1] - p[1]), -s * (r[0] - p[0]) + c * (r[1] - p[1])
        eth = float(wrap_angle(r[2] - p[2]))
        remaining = arc[-1] - arc[i] - ex
        k_lo, k_hi = held(state)
        k = float(np.clip(curv[i] - g_y * ey - g_theta * eth, k_lo, k_hi))
        v = float(np.clip(remaining / period, 0.0, speed))
        stop = remaining <= 1e-4
        shape = np.shape(state.robot_W)[:-1]
        return Command(np.full(shape, 0.0 if stop else v),
                       np.full(shape, 0.0 if stop else k * v), np.full(shape, stop))

    return controller


#: The most samples :func:`path_tracking_controller` takes of a path (its length over
#: ``step``).
MAX_TRACKING_SAMPLES = 10**7


def _one_number(name: str, value: Any, meaning: str) -> float:
    """One finite number > 0, or a ValueError naming it."""
    arr = as_float_array(name, value, lower=0.0, strict=True, meaning=meaning)
    if arr.ndim:
        raise ValueError(f"{name} must be one number ({meaning}), got shape {arr.shape}")
    return float(arr)


def _tracking_bounds(bounds: Any) -> tuple[float, float]:
    """``(k_min, k_max)`` of scalar CurvatureBounds or a pair: no NaN, ``k_min <= k_max``."""
    if isinstance(bounds, CurvatureBounds):
        if bounds.shape != ():
            raise ValueError(f"bounds must be scalar CurvatureBounds, got shape "
                             f"{bounds.shape}")
        pair = np.array([float(bounds.k_min), float(bounds.k_max)])
    else:
        pair = as_float_array("bounds", bounds, finite=False, meaning="(k_min, k_max), 1/m")
    if pair.shape != (2,):
        raise ValueError(f"bounds must be (k_min, k_max), 1/m, got shape {pair.shape}")
    lo, hi = (float(k) for k in pair)
    if not lo <= hi:  # NaN too: bounds of a push where nothing sticks
        raise ValueError(f"bounds must have k_min <= k_max (a push that sticks), got "
                         f"({lo!r}, {hi!r})")
    return lo, hi


#: The box farther than this from its phase's path (metres) has left the plan.
REPLAN_DISTANCE = 0.10
#: The box turned more than this from its phase's path (radians, 10 deg) has left it.
REPLAN_HEADING = float(np.radians(10.0))
#: The box moved on the bumper by more than this since its phase began (metres) slid.
SLIDE_THRESHOLD = 0.02
#: Plans made again at most in one execution.
MAX_REPLANS = 3
#: Without a workspace, plans made again keep within the plan's poses grown by this, m.
REPLAN_MARGIN = 3.0


#: Gains of :func:`repositioning_controller`: along (1/s), across (1/m^2), heading (1/s).
FOLLOW_GAINS = (2.0, 4.0, 3.0)
#: Speed (m/s) and reach (m) of the creep that docks the bumper flush on the face.
DOCK_SPEED, DOCK_REACH = 0.02, 0.02
#: Fraction of the robot's limits a repositioning's reference uses (the rest is for the
#: feedback).
FOLLOW_FRACTION = 0.8
#: Fraction of the robot's acceleration limits a repositioning's reference uses: the
#: feedback catching up a lag needs the rest, or the robot overshoots its arrival.
FOLLOW_ACCELERATION = 0.8
#: A repositioning ends when its reference has ended and the robot is this close to its
#: last pose along its heading and in heading (metres, radians; across, a robot at rest
#: cannot correct), or this many seconds after the reference ended.
FOLLOW_TOLERANCE = (1e-3, np.radians(0.05), 3.0)


def _primitives(poses: FloatArray, limits: RobotLimits) -> tuple[FloatArray, FloatArray,
                                                                  FloatArray, FloatArray]:
    """The reference schedule of a pose sequence: sample times and velocities.

    The sequence is cut where the robot's direction of travel changes (forward, back, a
    turn in place); each piece is run at :data:`FOLLOW_FRACTION` of the speed limits
    along a trapezoidal profile that starts and ends at rest and keeps within
    :data:`FOLLOW_ACCELERATION` of the acceleration limits.
    """
    d = np.diff(poses, axis=0)
    ds = np.cos(poses[:-1, 2] + 0.5 * d[:, 2]) * d[:, 0] + np.sin(
        poses[:-1, 2] + 0.5 * d[:, 2]) * d[:, 1]
    dth = wrap_angle(d[:, 2])
    v_c, w_c = FOLLOW_FRACTION * limits.v_max, FOLLOW_FRACTION * limits.omega_max
    sig = np.maximum(np.abs(ds) / v_c, np.abs(dth) / w_c)  # seconds at cruise
    rate_acc = FOLLOW_ACCELERATION * min(limits.a_max / v_c, limits.alpha_max / w_c)
    kind = np.where(np.abs(ds) > 1e-9, np.sign(ds), 0.0)
    times = np.zeros(len(poses))
    edges = np.flatnonzero(np.r_[True, kind[1:] != kind[:-1], True])
    now = 0.0
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        s_cum = np.r_[0.0, np.cumsum(sig[a:b])]
        total = s_cum[-1]
        # trapezoid of the rate r in [0, 1], r' = +-rate_acc: s(t) and its inverse t(s)
        t_ramp = min(1.0 / rate_acc, np.sqrt(total / rate_acc))
        r_top = rate_acc * t_ramp
        s_ramp = 0.5 * rate_acc * t_ramp**2
        t_flat = max(total - 2 * s_ramp, 0.0) / r_top if r_top > 0 else 0.0

        def t_of(sv: FloatArray, s_ramp: float = s_ramp, t_ramp: float = t_ramp,
                 t_flat: float = t_flat, r_top: float = r_top,
                 total: float = total) -> FloatArray:
            up = np.sqrt(2 * np.minimum(sv, s_ramp) / rate_acc)
            flat = np.clip(sv - s_ramp, 0.0, total - 2 * s_ramp) / r_top
            down_s = np.clip(sv - (total - s_ramp), 0.0, s_ramp)
            down = t_ramp - np.sqrt(np.maximum(t_ramp**2 - 2 * down_s / rate_acc, 0.0))
            return up + flat + down

        times[a:b + 1] = now + (t_of(s_cum) if total > 0 else 0.0 * s_cum)
        now = float(times[b])
    dt = np.diff(times)
    with np.errstate(invalid="ignore", divide="ignore"):
        v = np.where(dt > 0, ds / np.where(dt > 0, dt, 1.0), 0.0)
        w = np.where(dt > 0, dth / np.where(dt > 0, dt, 1.0), 0.0)
    return times, v, w, ds


def _fine(poses: FloatArray, step: float = 0.01, turn: float = np.radians(1.0)) -> FloatArray:
    """The poses with every step split into pieces of at most ``step`` m and ``turn`` rad."""
    d = np.diff(poses, axis=0)
    d[:, 2] = wrap_angle(d[:, 2])
    n = np.maximum(np.ceil(np.maximum(np.hypot(d[:, 0], d[:, 1]) / step,
                                      np.abs(d[:, 2]) / turn)), 1).astype(int)
    out = [poses[:1]]
    for k in range(len(d)):
        f = (np.arange(1, n[k] + 1) / n[k])[:, None]
        out.append(poses[k] + f * d[k])
    return np.vstack(out)


def repositioning_controller(poses: ArrayLike, *, limits: RobotLimits | None = None,
                             period: float = 0.05,
                             gains: tuple[float, float, float] = FOLLOW_GAINS,
                             docking: bool = True) -> Controller:
    r"""A controller that drives the robot along a repositioning's poses, within limits.

    The poses (a :class:`~motioncone.planning.reposition.Repositioning`'s: drives
    forward or back, arcs, turns in place) are timed as a reference: cut where the
    direction of travel changes, each piece at :data:`FOLLOW_FRACTION` of the speed
    limits with a trapezoidal profile from rest to rest. Each period the robot's error to
    the reference pose, in its own frame ``(e_x, e_y, e_theta)``, is fed back to the
    reference's ``(v_r, omega_r)``:
    :math:`v = v_r \cos e_\theta + g_x e_x`,
    :math:`\omega = \omega_r + g_y v_r e_y + g_\theta \sin e_\theta`, clipped to the
    speed limits and rate-limited by the acceleration limits of ``limits`` over the
    period; arriving forward (the last second of the last drive on), ``v`` is held to
    what braking at half ``a_max`` allows before the last pose, so the bumper does not
    run into the face it arrives at. It asks to stop when the reference has ended and
    the robot is within :data:`FOLLOW_TOLERANCE` of the last pose (or that many
    seconds later).

    Parameters
    ----------
    poses : array_like, shape (n, 3)
        The robot's poses in W, in order.
    limits : RobotLimits, optional
        Speed and acceleration limits (default :class:`RobotLimits`).
    period : float, optional
        The control period, seconds (default 0.05).
    gains : tuple of float, optional
        ``(g_x, g_y, g_theta)``, default :data:`FOLLOW_GAINS`.
    docking : bool, optional
        When the poses end driving forward (arriving at a face): on arrival creep on
        straight at ``DOCK_SPEED`` (2 cm/s) until the face lies flush on the bumper (a line
        contact, ``state.contact == 2``) or ``DOCK_REACH`` (2 cm) further (default True),
        so the push that follows starts flush, not on a corner.

    Returns
    -------
    callable
        ``controller(state) -> Command(v, omega, stop)`` (batch of one); its
        ``duration`` attribute is the reference's length in seconds.

    Examples
    --------
    >>> import numpy as np
    >>> c = repositioning_controller(np.array([[0, 0, 0], [-1, 0, 0], [-1, 0, np.pi]]))
    >>> round(c.duration, 2)
    8.43
    """
    lim = RobotLimits() if limits is None else limits
    p = as_float_array("poses", poses, meaning="robot poses (x, y, theta)")
    if p.ndim != 2 or p.shape[1] != 3 or len(p) < 1:
        raise ValueError(f"poses must have shape (n, 3), n >= 1, got shape {p.shape}")
    if len(p) == 1:
        p = np.vstack([p, p])
    p = _fine(p)
    times, v_ref, w_ref, ds = _primitives(p, lim)
    unwrapped = p.copy()
    unwrapped[:, 2] = p[0, 2] + np.r_[0.0, np.cumsum(wrap_angle(np.diff(p[:, 2])))]
    t_end = float(times[-1])
    # each drive's end: (its end time, its end pose, its direction), to brake on arrival
    kind = np.where(np.abs(ds) > 1e-9, np.sign(ds), 0.0)
    cuts = np.flatnonzero(np.r_[kind[1:] != kind[:-1], True])
    arrivals = [(float(times[j + 1]), unwrapped[j + 1], float(kind[j])) for j in cuts]
    memory: dict[str, Any] = {"v": 0.0, "w": 0.0, "t0": None, "docking": False}
    last = unwrapped[-1]
    dock = bool(docking and arrivals[-1][2] > 0)

    def controller(state: SimState) -> Command:
        r = np.asarray(state.robot_W, float).reshape(-1, 3)[0]
        if memory["t0"] is None:
            memory["t0"] = float(state.t)
        t = float(state.t) - memory["t0"]
        ref = np.array([np.interp(t, times, unwrapped[:, j]) for j in range(3)])
        i = int(np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(v_ref) - 1))
        moving = t < t_end
        vr, wr = (float(v_ref[i]), float(w_ref[i])) if moving else (0.0, 0.0)
        c, s = np.cos(r[2]), np.sin(r[2])
        ex = c * (ref[0] - r[0]) + s * (ref[1] - r[1])
        ey = -s * (ref[0] - r[0]) + c * (ref[1] - r[1])
        eth = float(wrap_angle(ref[2] - r[2]))
        arrived = abs(ex) < FOLLOW_TOLERANCE[0] and abs(eth) < FOLLOW_TOLERANCE[1]
        if dock and not moving and (arrived or memory["docking"]):
            # creep straight on until the face lies flush on the bumper (a line contact)
            memory["docking"] = True
            flush = bool(np.all(np.asarray(state.contact) == 2))
            crept = float(np.hypot(*(r[:2] - last[:2])))
            done = flush or crept > DOCK_REACH or t > t_end + FOLLOW_TOLERANCE[2]
            shape = np.shape(state.robot_W)[:-1]
            v = 0.0 if done else DOCK_SPEED
            memory["v"], memory["w"] = v, 0.0
            return Command(np.full(shape, v), np.zeros(shape), np.full(shape, done))
        done = not moving and (arrived or t > t_end + FOLLOW_TOLERANCE[2])
        v_des = vr * np.cos(eth) + gains[0] * ex
        w_des = wr + gains[1] * vr * ey + gains[2] * np.sin(eth)
        end = next((a for a in arrivals if a[0] >= t), arrivals[-1])
        if end[2] != 0.0 and t >= end[0] - 1.0:  # arriving: brake at a_max / 2 at most
            ahead = end[2] * (c * (end[1][0] - r[0]) + s * (end[1][1] - r[1]))
            cap = float(np.sqrt(lim.a_max * max(ahead, 0.0)))
            v_des = float(np.clip(v_des, -cap, cap))
        v_des = float(np.clip(v_des, -lim.v_max, lim.v_max))
        w_des = float(np.clip(w_des, -lim.omega_max, lim.omega_max))
        dv, dw = lim.a_max * period, lim.alpha_max * period
        v = memory["v"] + float(np.clip(v_des - memory["v"], -dv, dv))
        w = memory["w"] + float(np.clip(w_des - memory["w"], -dw, dw))
        if done:
            v = w = 0.0
        memory["v"], memory["w"] = v, w
        shape = np.shape(state.robot_W)[:-1]
        return Command(np.full(shape, v), np.full(shape, w), np.full(shape, done))

    controller.duration = t_end  # type: ignore[attr-defined]
    return controller


@dataclass(frozen=True)
class StepResult:
    """What one step of a plan measured.

    Parameters
    ----------
    kind : str
        ``"push"`` or ``"reposition"``.
    face : int
        The face pushed (a repositioning: the face it goes to).
    distance, time : float
        The robot's distance (m) and the step's duration on the plant (s).
    max_slide, max_violation, max_k_ratio : float
        A push: the box's largest slide on the bumper (m), the largest violation of
        ``k_min v <= omega <= k_max v`` and of ``|k| / bound`` by what the robot drove
        while touching (0 for a repositioning), against the quasi-static bounds of the
        face's push with the box where it sat on the bumper when the push began (a box
        docked off the face's centre sticks with that contact's bounds). A knock
        (``disturbances``) is no slide: the slide is measured within the pieces between
        knocks.
    min_gap : float
        A repositioning: the smallest separation of the robot's footprint from the box
        between leaving and reaching it, metres (> 0: never touches); NaN for a push.
    in_workspace, clear_of_obstacles : bool
        Whether the robot's footprint and (pushing) the box stayed inside the workspace
        and clear of every obstacle at every simulated instant, tested as the
        rectangles they are.
    end_error : float
        A push: the box's distance from where the plan ends the phase, metres (NaN for
        a repositioning).
    box_W : numpy.ndarray, shape (3,)
        The box frame's pose at the end.
    trajectory : PushTrajectory
        Batch shape ``(1,)``, from ``t = 0`` (a :attr:`resumed` push: from the time its
        cut part ran): the plant's run of the step (its first state the previous step's
        last).
    poses : numpy.ndarray, shape (n, 3)
        The robot's poses.
    replanned : bool
        A repositioning: whether its way was planned again round the box where it
        really lay; False when that failed and the plan's own way was followed. True
        for a push.
    plan_index : int
        Which plan the step is from: 0 the one given, ``n`` the ``n``-th plan made again
        (:attr:`PlanExecution.plans`).
    left_plan : str
        Why the step was cut short and the rest planned again ("the box 0.151 m off its
        path", "... turned ... deg ...", "... slid ... on the bumper"); "" when it ran
        to its end. When no plan is found from there the next step is the rest of the
        same push (:attr:`resumed`); once ``max_replans`` are used up no push is cut.
    resumed : bool
        A push: the rest of the push before it, cut short when no new plan took its
        place; its controller carries on where it stopped, to the end of the path, and
        is not cut again. Its :attr:`trajectory` starts at the time the cut part ran
        (the phase's clock goes on).
    """

    kind: str
    face: int
    distance: float
    time: float
    max_slide: float
    max_violation: float
    max_k_ratio: float
    min_gap: float
    in_workspace: bool
    clear_of_obstacles: bool
    end_error: float
    box_W: FloatArray = field(compare=False)
    trajectory: PushTrajectory = field(compare=False)
    poses: FloatArray = field(compare=False)
    replanned: bool = True
    plan_index: int = 0
    left_plan: str = ""
    resumed: bool = False


@dataclass(frozen=True)
class PlanExecution:
    """A plan run on a plant.

    Parameters
    ----------
    steps : tuple of StepResult
        One per step run, in order (the given plan's, then those of the plans made
        again).
    goal : numpy.ndarray, shape (2,) or (3,)
        The box's goal: a position, or the pose of its frame B.
    tolerance : float
        Delivery distance, metres.
    plans : tuple of PushPlan
        The plan given, then every plan made again from the measured world.
    goal_symmetry : None, "pi" or "half_pi", optional
        For a goal pose, the box's heading is compared modulo pi or pi / 2
        (:func:`~motioncone.planning.world.heading_error`); default None: as given.
    """

    steps: tuple[StepResult, ...]
    goal: FloatArray = field(compare=False)
    tolerance: float = 0.1
    plans: tuple[PushPlan, ...] = field(default=(), compare=False)
    goal_symmetry: str | None = None

    @property
    def replans(self) -> int:
        """How many times the rest of the plan was planned again."""
        return max(len(self.plans) - 1, 0)

    @property
    def trajectory(self) -> PushTrajectory:
        """The steps on one time line (batch ``(1,)``): ``phase`` is the step's index.

        Each step's trajectory starts where the previous one ends.
        """
        pieces, now = [], 0.0
        for step in self.steps:
            piece = shifted(step.trajectory, now - float(step.trajectory.t[0]))
            pieces.append(piece)
            now = float(piece.t[-1])
        return PushTrajectory.concatenate(pieces)

    @property
    def final_distance(self) -> float:
        """The box's distance from its goal at the end, metres."""
        return float(np.hypot(*(self.steps[-1].box_W[:2] - self.goal[:2])))

    @property
    def heading_error(self) -> float | None:
        """A goal pose: the box's heading error at the end, radians (modulo the symmetry).

        None for a goal position.
        """
        if np.shape(self.goal) != (3,):
            return None
        return float(heading_error(self.steps[-1].box_W[2], float(self.goal[2]),
                                   self.goal_symmetry))

    @property
    def status(self) -> Status:
        """``DELIVERED`` or ``NOT_DELIVERED``.

        Delivered: the box ended within ``tolerance`` of its goal and, for a goal pose,
        within :data:`~motioncone.planning.world.GOAL_HEADING_TOL` (5 deg) of its heading.
        """
        error = self.heading_error
        there = self.final_distance < self.tolerance and (
            error is None or error <= world.GOAL_HEADING_TOL)  # read here: one tolerance
        return Status.DELIVERED if there else Status.NOT_DELIVERED

    @property
    def success(self) -> bool:
        """Whether the box was delivered (:attr:`status`)."""
        return self.status.success

    @property
    def distance(self) -> float:
        """The robot's total distance, metres."""
        return float(sum(s.distance for s in self.steps))

    @property
    def time(self) -> float:
        """The total duration, seconds."""
        return float(sum(s.time for s in self.steps))

    @property
    def max_slide(self) -> float:
        """The largest slide of the box on the bumper over the pushes, metres."""
        return float(max(s.max_slide for s in self.steps))

    @property
    def max_violation(self) -> float:
        """The largest sticking violation over the pushes."""
        return float(max(s.max_violation for s in self.steps))

    @property
    def touched(self) -> bool:
        """Whether the robot touched the box while repositioning."""
        return any(s.kind == "reposition" and not s.min_gap > 0 for s in self.steps)

    @property
    def in_workspace(self) -> bool:
        """Whether every step stayed in the workspace."""
        return all(s.in_workspace for s in self.steps)

    @property
    def clear_of_obstacles(self) -> bool:
        """Whether every step stayed clear of the obstacles."""
        return all(s.clear_of_obstacles for s in self.steps)


def shifted(traj: PushTrajectory, by: float) -> PushTrajectory:
    """``traj`` ``by`` seconds later (its times and its final state's)."""
    return replace(traj, t=traj.t + by,
                   final_state=replace(traj.final_state, t=float(traj.final_state.t) + by))


def rectangle_gap(centre_a: FloatArray, half_a: tuple[float, float], angle_a: FloatArray,
                  centre_b: FloatArray, half_b: tuple[float, float],
                  angle_b: float) -> FloatArray:
    """Separation of rectangles ``a`` (a batch, ``(n, 2)``, ``(n,)``) and ``b`` (kernel).

    The largest gap along the four separating axes: > 0 exactly when they are disjoint
    (then a lower bound on their distance), <= 0 when they touch or overlap.
    """
    d = np.asarray(centre_b, float) - centre_a
    gaps = []
    for axis_angle in (angle_a, angle_a + 0.5 * np.pi, np.full_like(angle_a, angle_b),
                       np.full_like(angle_a, angle_b + 0.5 * np.pi)):
        u = np.stack([np.cos(axis_angle), np.sin(axis_angle)], -1)
        reach: Any = 0.0
        for half, ang in ((half_a, angle_a), (half_b, angle_b)):
            reach = reach + half[0] * np.abs(np.cos(ang - axis_angle)) + half[1] * np.abs(
                np.sin(ang - axis_angle))
        gaps.append(np.abs(np.einsum("...i,...i", d, u)) - reach)
    return np.max(np.stack(gaps), axis=0)


class _SimPlant:
    """The quasi-static simulator as a plant: ``run`` is one :func:`simulate_push`."""

    name = "sim"

    def __init__(self, body: RobotBody | None = HUSKY_BODY, dt: float = 0.01) -> None:
        self.body, self.dt = body, dt

    def run(self, push: PushConfiguration, start: SimState, controller: Controller, *,
            duration: float, control_period: float) -> PushTrajectory:
        """Drive ``controller`` from ``start`` for ``duration`` s at most (module docs)."""
        return simulate_push(push, v=np.zeros(start.shape), duration=duration, dt=self.dt,
                             controller=controller, start=start,
                             control_period=control_period, body=self.body)


class _Guard:
    """A push phase's controller, stopping the phase when the box leaves its plan.

    Each call compares the measured box with the phase's box path (the nearest of its
    samples): farther than ``distance`` or turned more than ``heading`` from it, or
    moved on the bumper by more than ``slide`` since it first touched in the phase, the
    guard asks to stop and says why (:attr:`reason`).
    """

    def __init__(self, inner: Controller, phase: PushPhase, thresholds: tuple[float, ...]) -> None:
        self.inner, self.thresholds = inner, thresholds
        self.path = phase.path.object_poses(0.01)
        self.reason = ""
        self._seat: FloatArray | None = None

    def __call__(self, state: SimState) -> Command:
        pushed = np.asarray(state.pushed_W, float).reshape(-1, 3)[0]
        seat = np.asarray(state.object_R, float).reshape(-1, 3)[0]
        if self._seat is None and np.all(np.asarray(state.contact) > 0):
            self._seat = seat  # the box's seat on the bumper, once it touches
        moved = np.zeros(3) if self._seat is None else seat - self._seat
        self.reason = _deviation(pushed, self.path, moved, self.thresholds)
        if self.reason:
            shape = np.shape(state.robot_W)[:-1]
            return Command(np.zeros(shape), np.zeros(shape), np.ones(shape, bool))
        return Command(*self.inner(state))


def _deviation(pushed: FloatArray, path: FloatArray, moved: FloatArray,
               thresholds: tuple[float, ...]) -> str:
    """Why the pushed face's pose ``pushed`` has left a path of its poses ("" if not)."""
    far, turned, slide = thresholds
    gaps = np.hypot(path[:, 0] - pushed[0], path[:, 1] - pushed[1])
    i = int(np.argmin(gaps))
    if gaps[i] > far:
        return f"the box {gaps[i]:.3f} m off its path"
    yaw = abs(float(wrap_angle(pushed[2] - path[i, 2])))
    if yaw > turned:
        return f"the box turned {np.degrees(yaw):.1f} deg off its path"
    shift = float(np.hypot(moved[0], moved[1]))
    if shift > slide:
        return f"the box slid {shift:.3f} m on the bumper"
    return ""


@dataclass(frozen=True)
class _Setup:
    """What every step of an execution needs."""

    pushes: tuple[PushConfiguration, ...]
    workspace: Any
    obstacles: tuple[Obstacle, ...]
    robot: Any  # the robot's footprint for the planners (None: the body's)
    clearance: float
    body: RobotBody
    speeds: tuple[float, float, float]
    period: float
    controller: Callable[[PushPhase, PushConfiguration], Controller] | None
    plant: Any
    limits: RobotLimits
    thresholds: tuple[float, float, float] | None  # None: no replanning
    disturbances: list[tuple[float, float, float, float]]  # pending, in time order


def _drive(push: PushConfiguration, state: SimState, ctrl: Controller, duration: float,
           clock: float, setup: _Setup) -> tuple[PushTrajectory, float]:
    """``ctrl`` on the plant from ``state`` (its time the step's, from 0), knocks applied.

    A disturbance due within the run splits it: the plant runs up to its time, the box is
    moved by it, and the same controller carries on from there. Returns the trajectory
    (one phase) and the largest slide of the box on the bumper within a piece (a knock
    is no slide).
    """
    pieces: list[PushTrajectory] = []
    now, left = state, duration
    while True:
        knock = setup.disturbances[0] if setup.disturbances else None
        until = float("inf") if knock is None else knock[0] - clock - float(now.t)
        if until > left:
            knock, until = None, left
        if until >= setup.period or (knock is None and not pieces):
            tr = setup.plant.run(push, now, ctrl, duration=max(until, setup.period),
                                 control_period=setup.period)
            pieces.append(tr)
            now = tr.final_state
            ran = float(tr.t[-1] - tr.t[0])
            left -= ran
            if ran < until - 1e-6:  # the controller stopped
                break
        if knock is None:
            break
        setup.disturbances.pop(0)
        now = replace(now, object_W=np.asarray(now.object_W, float)
                      + np.asarray(knock[1:], float))
    slide = max(float(bumper_slide(p).max()) for p in pieces)
    if len(pieces) == 1:
        return pieces[0], slide
    joined = PushTrajectory.concatenate(pieces)
    return replace(joined, phase=None, final_state=now), slide


def _run_push(phase: PushPhase, state: SimState, clock: float, setup: _Setup,
              resume: tuple[Controller, float] | None = None, guarded: bool = True
              ) -> tuple[StepResult, SimState, str, Controller]:
    """One push phase on the plant from the world as it is; why it left its plan ("").

    ``resume``: the controller of this phase cut short before and the seconds it ran,
    carried on unguarded from there (it knows how far along the path it was; its clock
    goes on from those seconds). ``guarded``: whether the phase may be cut (False once no
    plan may be made again). Also returns the phase's controller.
    """
    push = setup.pushes[phase.face]
    ran = 0.0 if resume is None else resume[1]
    start = replace(state, t=ran, face=np.full(state.shape, phase.face, np.intp))
    ctrl = resume[0] if resume is not None else (
        path_tracking_controller(phase.path, phase.bounds, speed=setup.speeds[0],
                                 period=setup.period, push=push)
        if setup.controller is None else setup.controller(phase, push))
    guard = (None if setup.thresholds is None or resume is not None or not guarded
             else _Guard(ctrl, phase, setup.thresholds))
    # the phase's length at the controller's own speed when it says one (the NMPC tracks
    # its reference at a fraction of its top speed), plus the slack; the robot's path or
    # the box's, whichever is longer (on a tight turn with the box to one side, the box's)
    duration = (max(phase.length, phase.path.object_length)
                / float(getattr(ctrl, "speed", setup.speeds[0])) + SLACK)
    tr, slide = _drive(push, start, ctrl if guard is None else guard, duration, clock - ran,
                       setup)
    end = tr.object_W[0, -1]
    row = seat_metrics(push, tr)
    rob, box = tr.robot_W[0], tr.object_W[0]
    res = StepResult(
        "push", phase.face, row["distance"], float(tr.t[-1] - tr.t[0]), slide,
        row["max_violation"], row["max_k_ratio"], float("nan"),
        *_free(rob, push, setup, box, tr.face[0]),
        float(np.hypot(*(end[:2] - phase.box_pose[:2]))), end.copy(), tr, rob.copy(),
        resumed=resume is not None)
    return res, tr.final_state, "" if guard is None else guard.reason, ctrl


def seat_metrics(push: PushConfiguration, tr: PushTrajectory) -> dict[str, Any]:
    """:func:`~motioncone.planning.closed_loop.push_metrics` of a push phase's run (kernel).

    Its goal the box's end, its sticking violation against :func:`seat_bounds`.
    """
    end = np.asarray(tr.object_W, float)[0, -1]
    return push_metrics(tr, end[None, :2], bounds=seat_bounds(push, tr))[0]


def seat_bounds(push: PushConfiguration, tr: PushTrajectory) -> CurvatureBounds:
    """The quasi-static bounds of ``push`` with the box where it sat on the bumper (kernel).

    At the phase's first instant with the face flush on the bumper (else its first in
    contact): a box docked off the face's centre sticks with the bounds of that contact,
    not of the centred one. The bounds are :func:`~motioncone.compute_curvature_bounds`'
    (the simulator's physics: its limit surface, e.g. the ellipsoid), not the trackers'
    :func:`~motioncone.planning.limits.planning_bounds`, which may be narrower. The push's
    own bounds where the box never touched, its face misses the bumper there, or nothing
    sticks there (the slide then shows what happened). A seat that changes later in the
    phase (a slide, a knock) is not followed.
    """
    contact = np.asarray(tr.contact).reshape(-1)
    flush = np.flatnonzero((contact != 0) & (contact != 1))  # a line, or a flush start
    touching = flush if flush.size else np.flatnonzero(contact != 0)
    if touching.size:
        seat = np.asarray(tr.object_R, float).reshape(-1, 3)[touching[0], :2]
        try:
            b = compute_curvature_bounds(seated(push, seat))
        except ValueError:  # the face off the bumper there
            b = None
        if b is not None and not (np.isnan(float(b.k_min)) or np.isnan(float(b.k_max))):
            return b
    return compute_curvature_bounds(push)


def _free(robot_W: FloatArray, push: PushConfiguration, setup: _Setup,
          box_W: FloatArray | None = None, face: Any = None) -> tuple[bool, bool]:
    """(inside the workspace, clear of the obstacles) of a step, by the true shapes.

    The robot's footprint at every simulated robot pose and, for a push, the box (the
    rectangle of its pushed face's depth and width, at its simulated pose and face): exact
    tests (:mod:`~motioncone.planning.collision`; ellipses to 1e-9 m).
    """
    from .collision import (
        centres_from_poses,
        rectangles_clear_of_ellipses,
        rectangles_clear_of_polygons,
        rectangles_inside_workspace,
    )
    from .world import footprint_of, split_obstacles

    shapes = footprint_of(push, setup.robot)
    rob = np.asarray(robot_W, float).reshape(-1, 3)
    bodies = [(centres_from_poses(rob, shapes.robot_centre), rob[:, 2], shapes.robot_half)]
    if box_W is not None:
        box = np.asarray(box_W, float).reshape(-1, 3)
        heading = box[:, 2] + np.asarray(face, float).reshape(-1) * QUARTER_TURN
        half_box = (0.5 * float(push.depth), 0.5 * float(push.width))
        bodies.append((box[:, :2], heading, half_box))
    ells, polys = split_obstacles(setup.obstacles)
    inside, clear = True, True
    for centres, headings, half in bodies:
        if setup.workspace is not None:
            inside &= bool(rectangles_inside_workspace(centres, headings, half,
                                                        setup.workspace).all())
        if ells:
            clear &= bool(rectangles_clear_of_ellipses(centres, headings, half, ells).all())
        if polys:
            clear &= bool(rectangles_clear_of_polygons(centres, headings, half, polys).all())
    return inside, clear


def _way_round(rep: Repositioning, state: SimState, setup: _Setup) -> Repositioning | None:
    """``rep``'s way planned again round the box where it really lies (None: none)."""
    box_W = np.asarray(state.object_W, float).reshape(-1, 3)[0]
    return repositioning_path(
        setup.pushes, box_W, rep.from_face, rep.to_face,
        workspace=(-1e9, 1e9, -1e9, 1e9) if setup.workspace is None else setup.workspace,
        obstacles=setup.obstacles, robot=setup.robot, clearance=setup.clearance)


def _run_reposition(rep: Repositioning, state: SimState, clock: float, setup: _Setup,
                    again: Repositioning | None) -> tuple[StepResult, SimState]:
    """A repositioning driven on the plant, checked.

    ``again`` is its way round the box where it really lies; None: the plan's own way.
    """
    box_W = np.asarray(state.object_W, float).reshape(-1, 3)[0]
    way = rep if again is None else again
    robot0 = np.asarray(state.robot_W, float).reshape(-1, 3)[0]
    ctrl = repositioning_controller(np.vstack([robot0, way.poses]), limits=setup.limits,
                                    period=setup.period)
    start = replace(state, t=0.0, face=np.full(state.shape, rep.to_face, np.intp))
    tr, _ = _drive(setup.pushes[rep.to_face], start, ctrl,
                float(ctrl.duration) + FOLLOW_TOLERANCE[2] + setup.period,  # type: ignore[attr-defined]
                clock, setup)
    poses, boxes = tr.robot_W[0], tr.object_W[0]
    line = float(setup.pushes[0].d_ro) - 0.5 * float(setup.pushes[0].depth)
    back = np.array([line - 0.5 * setup.body.length, setup.body.offset])
    c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
    centre = poses[:, :2] + np.stack([c * back[0] - s * back[1], s * back[0] + c * back[1]],
                                     -1)
    half_box = (0.5 * float(setup.pushes[0].depth), 0.5 * float(setup.pushes[0].width))
    gap = rectangle_gap(centre, (0.5 * setup.body.length, 0.5 * setup.body.width),
                        poses[:, 2], box_W[:2], half_box, float(box_W[2]))
    moving = np.hypot(*(poses[:, :2] - poses[0, :2]).T) > 1e-3
    # the last DOCK_REACH is the docking: the bumper meets the face there by design
    arriving = np.hypot(*(poses[:, :2] - poses[-1, :2]).T) > DOCK_REACH + 1e-3
    inner = gap[moving & arriving]
    return StepResult(
        "reposition", rep.to_face, float(np.hypot(*np.diff(poses[:, :2], axis=0).T).sum()),
        float(tr.t[-1] - tr.t[0]), 0.0, 0.0, 0.0,
        float(inner.min()) if inner.size else float("inf"),
        *_free(poses, setup.pushes[rep.to_face], setup), float("nan"),
        boxes[-1].copy(), tr, poses.copy(), again is not None), tr.final_state


def execute_plan(
    push: PushConfiguration | Sequence[PushConfiguration], plan: PushPlan, *,
    controller: Callable[[PushPhase, PushConfiguration], Any] | None = None,
    workspace: Any = None, obstacles: Sequence[EllipticalObstacle] = (),
    clearance: float = 0.05,
    body: RobotBody = HUSKY_BODY, push_speed: float = 0.5, travel_speed: float = 0.5,
    turn_rate: float = 1.0, dt: float = 0.01, control_period: float = 0.05,
    tolerance: float = 0.1, start: SimState | None = None, plant: Any = None,
    limits: RobotLimits | None = None, replan: bool = True,
    replan_distance: float = REPLAN_DISTANCE, replan_heading: float = REPLAN_HEADING,
    slide_threshold: float = SLIDE_THRESHOLD, max_replans: int = MAX_REPLANS,
    planner_options: dict[str, Any] | None = None,
    disturbances: Sequence[ArrayLike] = (), robot: Any = None,
) -> PlanExecution:
    """Run a plan on a plant (the simulator by default), step by step (module docs).

    Parameters
    ----------
    push : PushConfiguration or sequence of four
        As given to :func:`~motioncone.planning.reposition.plan_repositioning_push` (each
        phase runs its face's push).
    plan : PushPlan
        A found plan.
    controller : callable, optional
        ``controller(phase, push) -> controller`` of one push phase (called once per
        phase); default :func:`path_tracking_controller` of the phase's path and bounds
        at ``push_speed``. A phase runs for its length at ``push_speed`` plus
        :data:`~motioncone.planning.execute.SLACK` seconds at most, or at the
        controller's ``speed`` attribute (m/s) when it has one.
    workspace : array_like, shape (4,), optional
        ``(x_min, x_max, y_min, y_max)`` to check the robot's footprint and the box
        against (default unchecked) and to plan again in (default: the plan's box and
        robot poses grown by :data:`REPLAN_MARGIN`).
    obstacles : sequence of EllipticalObstacle or PolygonalObstacle, optional
        What the robot's footprint and the box are checked against, by their true
        shapes (and planned round when planning again).
    clearance : float, optional
        As given to the planner (the repositionings are planned again with it).
    body : RobotBody, optional
        The robot's footprint behind the bumper (default a Husky's, 0.985 x 0.67 m): the
        simulator's body, and the rectangle checked against the box while repositioning.
    push_speed : float, optional
        m/s of the default push controller.
    travel_speed, turn_rate : float, optional
        Unused by the execution (the repositionings are driven within ``limits``); kept
        for the planner's options.
    dt, control_period : float, optional
        The simulator's step (of the default plant) and the control period, seconds.
    tolerance : float, optional
        Delivery distance, metres (default 0.1).
    start : SimState, optional
        The true world at the start (shape ``(1,)``): the robot's and the box's poses
        and the face on the bumper, e.g. a box off the bumper's centre. Default: the
        plan's start, the box flush and centred on its first face.
    plant : optional
        What runs a step: an object with ``run(push, start, controller, *, duration,
        control_period) -> PushTrajectory`` (default the quasi-static simulator with
        ``body`` and ``dt``).
    limits : RobotLimits, optional
        The robot's speed and acceleration limits the repositionings are driven within
        (default :class:`RobotLimits`).
    replan : bool, optional
        Plan again from the measured world when the box leaves the plan (default True;
        module docs).
    replan_distance, replan_heading, slide_threshold : float, optional
        When the box leaves the plan: farther than ``replan_distance`` from its path
        (metres, default :data:`REPLAN_DISTANCE`), turned more than ``replan_heading``
        from it (radians, default :data:`REPLAN_HEADING`), or moved on the bumper by more
        than ``slide_threshold`` since the phase began (metres, default
        :data:`SLIDE_THRESHOLD`).
    max_replans : int, optional
        Plans made again at most (default :data:`MAX_REPLANS`).
    planner_options : dict, optional
        Keywords for :func:`~motioncone.planning.reposition.plan_repositioning_push` when
        planning again. The execution sets the workspace, the obstacles and the start face
        itself (they may not be given here) and, for a goal pose, the plan's goal symmetry
        (given here, it must be the plan's); ``robot`` and ``clearance`` given here
        replace the execution's.
    disturbances : sequence of (t, dx, dy, dtheta), optional
        Knocks: at ``t`` seconds of the execution (its clock: every step's time), the
        box's pose in W is moved by ``(dx, dy, dtheta)`` (metres, radians), between two
        pieces of the plant's run; the same step's controller carries on from there.
    robot : optional
        The robot's footprint as the planners take it (a ``motioncone.cases.Robot``,
        ``(x, y, half_x, half_y)`` in R, or a ``RobotBody``): the repositionings and the
        plans made again keep it clear (default ``body``).

    Returns
    -------
    PlanExecution

    Raises
    ------
    ValueError
        For a plan that was not found or a malformed argument.

    Examples
    --------
    >>> from motioncone.cases import PAPER_PUSH, PAPER_WORKSPACE
    >>> from motioncone.planning.reposition import plan_repositioning_push
    >>> plan = plan_repositioning_push(PAPER_PUSH, (-2, 1, 0), (2, 1),
    ...                                workspace=PAPER_WORKSPACE)
    >>> run = execute_plan(PAPER_PUSH, plan, workspace=PAPER_WORKSPACE)
    >>> str(run.status), round(run.distance, 2), run.max_slide < 1e-9, run.replans
    ('delivered', 3.34, True, 0)
    """
    if not isinstance(plan, PushPlan) or not plan.success:
        raise ValueError(f"plan must be a found PushPlan, got "
                         f"{getattr(plan, 'status', type(plan).__name__)!r}")
    if not isinstance(push, (PushConfiguration, list, tuple)):
        raise ValueError(f"push must be a PushConfiguration or four of them, got {push!r}")
    pushes = face_pushes(push) if isinstance(push, PushConfiguration) else tuple(push)
    if len(pushes) != 4 or not all(isinstance(p, PushConfiguration) for p in pushes):
        raise ValueError(f"push must be a PushConfiguration or four of them, got {push!r}")
    if controller is not None and not callable(controller):
        raise ValueError(f"controller must be callable (phase, push) -> controller, got "
                         f"{controller!r}")
    if not isinstance(body, RobotBody):
        raise ValueError(f"body must be a RobotBody, got {body!r}")
    if plant is not None and not callable(getattr(plant, "run", None)):
        raise ValueError(f"plant must have run(push, start, controller, *, duration, "
                         f"control_period), got {plant!r}")
    if start is not None and (not isinstance(start, SimState) or start.shape != (1,)):
        raise ValueError(f"start must be a SimState of shape (1,), got {start!r}")
    if limits is not None and not isinstance(limits, RobotLimits):
        raise ValueError(f"limits must be RobotLimits, got {limits!r}")
    if not isinstance(max_replans, int | np.integer) or max_replans < 0:
        raise ValueError(f"max_replans must be an integer >= 0, got {max_replans!r}")
    _planner_options(planner_options, plan)
    ws = None if workspace is None else as_workspace(workspace)
    nums = [float(as_float_array(n, v, lower=0.0, strict=True)) for n, v in (
        ("push_speed", push_speed), ("travel_speed", travel_speed), ("turn_rate", turn_rate),
        ("dt", dt), ("control_period", control_period), ("replan_distance", replan_distance),
        ("replan_heading", replan_heading), ("slide_threshold", slide_threshold))]
    knocks = sorted(_disturbance(d) for d in disturbances)
    setup = _Setup(pushes, ws, as_obstacles(obstacles),
                   body if robot is None else robot,
                   as_scalar("clearance", clearance, lower=0.0), body,
                   (nums[0], nums[1], nums[2]), nums[4], controller,
                   _SimPlant(body, nums[3]) if plant is None else plant,
                   RobotLimits() if limits is None else limits,
                   (nums[5], nums[6], nums[7]) if replan else None, knocks)
    tol = float(as_float_array("tolerance", tolerance, lower=0.0, strict=True))
    state = _start_state(plan, pushes) if start is None else start
    steps: list[Any] = list(plan.steps)
    origin = [0] * len(steps)  # which plan each step is from: 0 the given one
    plans, results, clock, i = [plan], [], 0.0, 0
    carry: tuple[Controller, float] | None = None  # a cut push's controller and its time

    def plan_rest() -> bool:  # the rest, from step i, planned again from the world now
        nonlocal steps, origin
        again = (_plan_again(state, plan, setup, planner_options or {})
                 if len(plans) <= max_replans else None)
        if again is None:
            return False
        plans.append(again)
        steps = steps[:i] + list(again.steps)
        origin = origin[:i] + [len(plans) - 1] * len(again.steps)
        return True

    while i < len(steps):
        step = steps[i]
        if isinstance(step, PushPhase):
            res, state, reason, ctrl = _run_push(step, state, clock, setup, carry,
                                                 len(plans) <= max_replans)
        else:
            way = _way_round(step, state, setup)
            # no way to the next face round the box where it lies: plan the rest again
            if way is None and setup.thresholds is not None and plan_rest():
                continue
            (res, state), reason = _run_reposition(step, state, clock, setup, way), ""
        res = replace(res, plan_index=origin[i], left_plan=reason)
        results.append(res)
        clock += res.time
        i += 1
        carry = None
        if reason and not plan_rest():  # no plan from here: the cut push carries on
            steps.insert(i, step)
            origin.insert(i, origin[i - 1])
            carry = ctrl, res.time
    return PlanExecution(tuple(results), np.array(plan.goal), tol, tuple(plans),
                         plan.goal_symmetry)


#: Keywords of the planner the execution sets itself when it plans again.
_OWN_OPTIONS = ("workspace", "obstacles", "start_face")


def _planner_options(options: Any, plan: PushPlan) -> None:
    """``planner_options`` checked: a dict without the execution's own keywords."""
    if options is None:
        return
    if not isinstance(options, dict):
        raise ValueError(f"planner_options must be a dict of plan_repositioning_push's "
                         f"keywords, got {options!r}")
    own = [k for k in _OWN_OPTIONS if k in options]
    if own:
        raise ValueError(f"planner_options must not hold {', '.join(own)}: the execution "
                         f"sets them itself (give workspace and obstacles to execute_plan)")
    if len(plan.goal) == 3 and options.get("goal_symmetry",
                                           plan.goal_symmetry) != plan.goal_symmetry:
        raise ValueError(f"planner_options' goal_symmetry {options['goal_symmetry']!r} is "
                         f"not the plan's ({plan.goal_symmetry!r}): plans made again keep "
                         f"the plan's goal")


def _disturbance(d: ArrayLike) -> tuple[float, float, float, float]:
    """One knock ``(t, dx, dy, dtheta)``."""
    k = as_float_array("disturbances", d, meaning="(t, dx, dy, dtheta)")
    if k.shape != (4,):
        raise ValueError(f"disturbances must hold (t, dx, dy, dtheta) each, got {d!r}")
    return float(k[0]), float(k[1]), float(k[2]), float(k[3])


def _start_state(plan: PushPlan, pushes: tuple[PushConfiguration, ...]) -> SimState:
    """The plan's start: the box flush and centred on the face of its first step."""
    step = plan.steps[0]
    face = step.face if isinstance(step, PushPhase) else step.from_face
    return SimState.against(pushes[face], _box_at_start(plan)[None], face=np.array([face]))


def _plan_again(state: SimState, plan: PushPlan, setup: _Setup,
                options: dict[str, Any]) -> PushPlan | None:
    """A plan from the measured world: the box where it is, on the face it is pushed by.

    The planner's start is the robot's pose that would hold the box flush and centred on
    that face; the push controller's measured contact absorbs the difference.
    """
    box = np.asarray(state.object_W, float).reshape(-1, 3)[0]
    face = int(np.asarray(state.face).reshape(-1)[0])
    p = setup.pushes[face]
    robot = robot_from_box(box, face, (float(p.d_ro), float(p.y_o)))
    ws = setup.workspace
    if ws is None:
        pts = np.vstack([plan.box_poses(0.1)[:, :2], box[None, :2], robot[None, :2]])
        lo, hi = pts.min(axis=0) - REPLAN_MARGIN, pts.max(axis=0) + REPLAN_MARGIN
        ws = (float(lo[0]), float(hi[0]), float(lo[1]), float(hi[1]))
    kw = {"robot": setup.robot, "clearance": setup.clearance,  # options first
          "goal_symmetry": plan.goal_symmetry, **options}
    again = plan_repositioning_push(setup.pushes, robot, plan.goal, workspace=ws,
                                    obstacles=setup.obstacles, start_face=face, **kw)
    return again if again.success else None


def _box_at_start(plan: PushPlan) -> FloatArray:
    """The box frame's pose at the plan's start."""
    step = plan.steps[0]
    if isinstance(step, PushPhase):
        return box_from_robot(np.array(step.path.start), step.face, step.path.offset)
    return np.array(step.box, float)
