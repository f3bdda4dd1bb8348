"""The paper's sensitivity experiment: how far the box slides on an arc of the robot.

:func:`slide_after_arc` drives the robot at a constant speed along arcs of given
curvatures (Sec. V-C of the paper) and returns the box's slid distance in the robot
frame: zero inside the curvature bounds, growing beyond them.
"""

from __future__ import annotations

from numpy.typing import ArrayLike

from .._checks import FloatArray, as_float_array
from ..push import PushConfiguration
from .integrator import simulate_push

__all__ = ["slide_after_arc"]


def slide_after_arc(
    push: PushConfiguration,
    *,
    k: ArrayLike,
    speed: float = 0.1,
    duration: float = 4.0,
    dt: float = 0.01,
) -> FloatArray:
    """Slid distance of the object after pushing along an arc of curvature ``k``.

    The paper's sensitivity experiment (Sec. V-C): the robot drives at
    ``speed`` along an arc of curvature ``k`` for ``duration`` seconds; the
    result is the object's displacement in the robot frame at the end
    (:attr:`~motioncone.sim.PushTrajectory.slid_distance`).

    Parameters
    ----------
    push : PushConfiguration
        The push, with its footprint (as :func:`~motioncone.sim.simulate_push`
        takes it).
    k : array_like
        Curvature(s), 1/m; the result broadcasts over it (and the push).
    speed : float, optional
        Forward speed, m/s (default 0.1).
    duration : float, optional
        Seconds (default 4).
    dt : float, optional
        Integration step, seconds (default 0.01).

    Returns
    -------
    numpy.ndarray
        Slid distance, metres.

    Raises
    ------
    ValueError
        As :func:`~motioncone.sim.simulate_push`, and for a negative ``speed`` or an
        invalid ``k``.

    Examples
    --------
    >>> from motioncone import PushConfiguration
    >>> from motioncone.cases import PAPER_MU
    >>> push = PushConfiguration(PAPER_MU, 0.66, depth=0.32, width=0.48)
    >>> s = slide_after_arc(push, k=[0.0, 0.3, 0.4])
    >>> (s < 1e-12).tolist()
    [True, True, False]
    """
    sp_ = as_float_array("speed", speed, lower=0.0, meaning="m/s")
    k_ = as_float_array("k", k, meaning="curvature, 1/m")
    tr = simulate_push(push, v=sp_, omega=k_ * sp_, duration=duration, dt=dt)
    return tr.slid_distance
