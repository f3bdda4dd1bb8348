"""Closed-loop control of a simulated push: the controller protocol and its schedule.

A controller is called at the **control instants**, the multiples of ``control_period``
(counted in steps of ``dt`` from ``t = 0``, so a simulation split into pieces calls it
at the same times), and its command is held until the next one (zero-order hold). It is
given a :class:`~motioncone.sim.state.SimState` and returns ``(v, omega)`` or
``(v, omega, stop)``:

* ``v``, ``omega``: the commands, broadcasting to the batch shape;
* ``stop`` (bool, broadcasting to the batch shape): a configuration that asks to stop
  is held at rest, ``(0, 0)``, until the next call; the simulation ends at the first
  call at which every configuration asks to stop.

The form of earlier versions, ``controller(t, robot_W, object_W) -> (v, omega)`` with
flat (B, 3) world poses, called at every step, is still accepted: a callable with
three or more positional parameters is taken for it.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from .._checks import FloatArray, as_float_array
from .state import SimState

__all__ = ["PERIOD_RTOL", "Command", "Controller", "LegacyController"]

#: ``control_period`` counts as a whole number ``m`` of steps when
#: ``|control_period / dt - m| <= PERIOD_RTOL * m``.
PERIOD_RTOL = 1e-9

Controller = Callable[[SimState], Any]
LegacyController = Callable[[float, FloatArray, FloatArray], tuple[ArrayLike, ArrayLike]]
AnyController = Controller | LegacyController


class Command(NamedTuple):
    """What a controller returns (a plain 2- or 3-tuple does as well).

    Parameters
    ----------
    v : array_like
        Forward speed, m/s.
    omega : array_like
        Yaw rate, rad/s.
    stop : array_like of bool, optional
        Ask to stop (default False).

    Examples
    --------
    >>> Command(0.1, 0.02).stop
    False
    """

    v: ArrayLike
    omega: ArrayLike
    stop: ArrayLike = False


def is_legacy(controller: Any) -> bool:
    """Whether ``controller`` has the old form ``(t, robot_W, object_W)``.

    A signature that cannot be read (some builtins) is taken for the old form.
    """
    try:
        params = inspect.signature(controller).parameters.values()
    except (TypeError, ValueError):
        return True
    positional = [p for p in params if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)
                  and p.default is p.empty]
    return len(positional) >= 3 or any(p.kind == p.VAR_POSITIONAL for p in params)


def steps_per_call(control_period: float | None, dt: float) -> int:
    """The number of simulation steps in a control period (1 without one)."""
    if control_period is None:
        return 1
    period = as_float_array("control_period", control_period, lower=0.0, strict=True,
                            meaning="seconds")
    if period.ndim != 0:
        raise ValueError(f"control_period must be a single number of seconds, got "
                         f"{control_period!r}")
    ratio = float(period) / dt
    m = max(1, round(ratio))
    if abs(ratio - m) > PERIOD_RTOL * m:
        raise ValueError(f"control_period must be a whole number of steps dt = {dt!r}, got "
                         f"{control_period!r} ({ratio:.6g} steps)")
    return m


def control_instants(t0: float, dt: float, n_steps: int, every: int,
                     first: bool) -> np.ndarray:
    """Which steps start at a control instant; ``first`` forces the first step."""
    start = round(t0 / dt)
    calls = (start + np.arange(n_steps)) % every == 0
    calls[0] |= first
    return calls


def parse_command(out: Any, shape: tuple[int, ...]) -> tuple[FloatArray, FloatArray,
                                                               np.ndarray]:
    """A controller's reply, validated and flattened: ``v``, ``omega``, ``stop`` (B,)."""
    if not isinstance(out, tuple) or len(out) not in (2, 3):
        raise ValueError(f"the controller must return (v, omega) or (v, omega, stop), got "
                         f"{out!r}")
    v = as_float_array("v", out[0], meaning="forward speed, m/s")
    w = as_float_array("omega", out[1], meaning="yaw rate, rad/s")
    stop = np.asarray(out[2] if len(out) == 3 else False)
    if stop.dtype != bool:
        raise ValueError(f"stop must be boolean, got {out[2]!r}")
    try:
        flat = [np.broadcast_to(a, shape).ravel() for a in (v, w, stop)]
    except ValueError:
        raise ValueError(f"the controller's commands must broadcast to the batch shape "
                         f"{shape}, got v of shape {v.shape}, omega of shape {w.shape}, "
                         f"stop of shape {stop.shape}") from None
    return flat[0].astype(float), flat[1].astype(float), flat[2]
