"""Test helpers: the paper's case; the LP oracle (one copy, in motioncone.reference); a
per-call time limit (:func:`call_within`); the modules an import loads
(:func:`modules_after`); the unicycle's RK4 step written out (:func:`unicycle_rk4`)."""

from __future__ import annotations

import signal
import subprocess
import sys
from collections.abc import Iterator
from contextlib import contextmanager

import numpy as np

from motioncone import gamma_rectangle
from motioncone.cases import PAPER_MU
from motioncone.reference import lp_curvature_bounds

__all__ = ["HUSKY", "CallTimedOut", "call_within", "husky_gamma", "lp_curvature_bounds",
           "modules_after", "unicycle_rk4"]

HUSKY = dict(mu=PAPER_MU, d_ro=0.66, depth=0.32, width=0.48)


def husky_gamma():
    return float(gamma_rectangle(HUSKY["depth"], HUSKY["width"]))


class CallTimedOut(BaseException):
    """A call did not return within its time limit (no ``Exception``: nothing swallows it)."""


@contextmanager
def call_within(seconds: float) -> Iterator[None]:
    """Raise :class:`CallTimedOut` in the block after ``seconds`` of wall time.

    A SIGALRM timer: it works in the main thread of a process, where pytest (and every
    xdist worker, a process of its own) runs the tests.
    """
    def expire(signum: int, frame: object) -> None:
        raise CallTimedOut(f"no return within {seconds} s")

    old = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, old)


def modules_after(code: str) -> set[str]:
    """The modules loaded in a fresh interpreter after running ``code``."""
    out = subprocess.run([sys.executable, "-c", f"{code}\nimport sys\n"
                          "print(' '.join(sorted(sys.modules)))"],
                         capture_output=True, text=True, check=True).stdout.split()
    return set(out)


def unicycle_rk4(x: np.ndarray, u: np.ndarray, dt: float) -> np.ndarray:
    """One RK4 step of ``(x, y, theta, v, omega)`` with accelerations ``(a, alpha)``."""
    def f(s: np.ndarray) -> np.ndarray:
        return np.array([s[3] * np.cos(s[2]), s[3] * np.sin(s[2]), s[4], u[0], u[1]])
    k1 = f(x)
    k2 = f(x + 0.5 * dt * k1)
    k3 = f(x + 0.5 * dt * k2)
    k4 = f(x + dt * k3)
    return x + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
