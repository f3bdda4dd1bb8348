"""The one controller protocol of motioncone, and its schedule.

A **controller** is any callable ``controller(state) -> Command``: it is given a
:class:`~motioncone.sim.state.SimState` (time, world poses of the robot and the box, the
pushed face, the contact, the mode of the last step, the command in force, the contact
events since the last call) and returns a :class:`Command` ``(v, omega, stop)``, or a
plain ``(v, omega)`` or ``(v, omega, stop)`` tuple:

* ``v``, ``omega``: the robot's forward speed (m/s) and yaw rate (rad/s), broadcasting
  to the state's batch shape;
* ``stop`` (bool, broadcasting to the batch shape, default False): a configuration that
  asks to stop is held at rest, ``(0, 0)``, until the next call; the run ends at the
  first call at which every configuration asks to stop.

The same object drives every plant: the simulator
(:func:`~motioncone.sim.simulate_push` ``(push, controller=...)``), the MuJoCo engine
(:func:`motioncone.validation.engine_closed_loop`), and a robot (its driver builds a
:class:`~motioncone.sim.state.SimState` from the measured poses, calls the controller
and sends ``(v, omega)``).

**The schedule.** A controller is called at the **control instants**, the multiples of
``control_period`` (counted in steps of ``dt`` from ``t = 0``, so a simulation split
into pieces calls it at the same times; every step without a period), and its command
is held until the next one (zero-order hold). A start state without a command (a fresh
:meth:`~motioncone.sim.state.SimState.flush`) has it called at the start as well.
"""

from __future__ import annotations

from typing import Any, NamedTuple, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike

from .._checks import FloatArray, as_float_array
from .state import SimState

__all__ = ["PERIOD_RTOL", "Command", "Controller"]

#: ``control_period`` counts as a whole number ``m`` of steps when
#: ``|control_period / dt - m| <= PERIOD_RTOL * m``.
PERIOD_RTOL = 1e-9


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


@runtime_checkable
class Controller(Protocol):
    """A controller: ``controller(state) -> Command`` (module docs).

    Any callable of one argument satisfies it, a function as well as an object with a
    ``__call__``.

    Examples
    --------
    >>> def forward(state):
    ...     return Command(0.1, 0.0)
    >>> isinstance(forward, Controller)
    True
    """

    def __call__(self, state: SimState, /) -> Command | tuple[Any, ...]:
        """The command for ``state``."""
        ...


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
