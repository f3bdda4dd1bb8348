"""Argument validation and broadcasting shared by every public function.

Every public function of motioncone validates its arguments here, once, at the
top, and then works on broadcast float64 arrays. A bad argument raises a
:class:`ValueError` whose message names the parameter, the offending value and
what was expected, e.g. ``mu must be finite and >= 0 (a Coulomb friction
coefficient), got -0.1``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]

#: The magnitudes a finite parameter may have, and a positive scale (``lower=0``,
#: ``strict``: a length, a ``gamma``) at least: the formulas square and cube lengths, and
#: IEEE doubles span 1e-308..1e308, so beyond these a result would overflow or underflow
#: into garbage. Zero stays allowed wherever the parameter allows it.
MAGNITUDE_RANGE = (1e-100, 1e100)

__all__ = [
    "FloatArray",
    "as_d_ro",
    "as_float_array",
    "as_scalar",
    "as_y_o",
    "broadcast_named",
    "check_contact",
    "degrees_hint",
    "scalar_or_array",
]

#: An angle from which a refused value was most likely meant in degrees, radians.
DEGREES_LIKELY = 1.5


def degrees_hint(angles: Any) -> str:
    """The end of an error message for a refused angle: a hint where it looks like degrees.

    Examples
    --------
    >>> degrees_hint(9.6), degrees_hint([0.2, 0.3])
    (' (angles are radians: np.radians of degrees)', '')
    """
    a = np.abs(np.asarray(angles, dtype=float))
    return " (angles are radians: np.radians of degrees)" if a.size and np.nanmax(
        a, initial=0.0) >= DEGREES_LIKELY else ""


def _describe(value: NDArray[Any], bad: NDArray[np.bool_]) -> str:
    """Name the first offending element of ``value``."""
    if value.ndim == 0:
        return repr(value.item())
    index = tuple(int(i) for i in np.argwhere(bad)[0])
    return f"{value[index].item()!r} at index {index}"


def as_float_array(
    name: str,
    value: ArrayLike,
    *,
    finite: bool = True,
    lower: float | None = None,
    strict: bool = False,
    upper: float | None = None,
    meaning: str = "",
    allow_empty: bool = False,
    extent: list[float] | None = None,
) -> FloatArray:
    """Convert ``value`` to a float64 array and check its range.

    Parameters
    ----------
    name : str
        Parameter name used in error messages.
    value : array_like
        Scalar or array of real numbers (ints, floats of any precision).
    finite : bool, optional
        Require every element to be finite (default True).
    lower : float, optional
        Lower bound, inclusive unless ``strict``.
    strict : bool, optional
        Make ``lower`` exclusive (default False).
    upper : float, optional
        Inclusive upper bound.
    meaning : str, optional
        What the parameter is, appended to error messages.
    allow_empty : bool, optional
        Accept an array with no elements (default False: a ValueError naming the
        parameter, since an empty batch is almost always a mistake).
    extent : list, optional
        If given, the smallest and largest element are appended to it (the check
        computes them anyway: callers that need them save two passes).

    Returns
    -------
    numpy.ndarray
        float64 array with the shape of ``value``.

    Raises
    ------
    ValueError
        If ``value`` is not real-valued or breaks a bound.

    Examples
    --------
    >>> as_float_array("mu", [0.1, 0.2], lower=0.0)
    array([0.1, 0.2])
    >>> as_float_array("mu", -1.0, lower=0.0)
    Traceback (most recent call last):
    ...
    ValueError: mu must be finite and >= 0.0, got -1.0
    """
    if isinstance(value, float) or type(value) is int:  # fast path for scalars
        try:
            x = float(value)
        except OverflowError:
            raise ValueError(
                f"{name} must be a real number within the float range (magnitude below "
                f"1.8e308), got an integer of {len(str(abs(value)))} digits"
            ) from None
        ok = x == x and (not finite or abs(x) <= MAGNITUDE_RANGE[1])
        if ok and lower is not None:
            ok = x > lower if strict else x >= lower
            if ok and strict and lower == 0.0:
                ok = x >= MAGNITUDE_RANGE[0]
        if ok and upper is not None:
            ok = x <= upper
        if ok:
            if extent is not None:
                extent += (x, x)
            return np.asarray(x)
    try:
        raw = np.asarray(value)
    except Exception as exc:  # pragma: no cover - numpy raises many types here
        raise ValueError(f"{name} must be a real number or array, got {value!r}") from exc
    if raw.dtype == np.bool_:
        raise ValueError(f"{name} must be a real number, not a boolean, got {value!r}")
    if raw.dtype.kind not in "iuf":
        raise ValueError(f"{name} must be a real number or array of them, got {value!r}")
    try:
        arr = raw.astype(np.float64, copy=False)
    except OverflowError:  # pragma: no cover - numpy makes huge ints object arrays first
        raise ValueError(f"{name} must lie within the float range, got {value!r}") from None
    if arr.size == 0 and allow_empty:
        return arr
    if arr.size == 0:
        raise ValueError(f"{name} must not be empty (an array of no values), got {value!r}")
    # fast check: NaN propagates through min and max (Python's for tiny arrays)
    if arr.size <= 8:
        vals = arr.ravel().tolist()
        lo = math.nan if any(v != v for v in vals) else min(vals)
        hi = math.nan if lo != lo else max(vals)
    else:
        lo, hi = arr.min(), arr.max()
    ok = lo == lo and hi == hi
    if ok and finite:
        ok = -MAGNITUDE_RANGE[1] <= lo and hi <= MAGNITUDE_RANGE[1]
    if ok and lower is not None:
        ok = bool(lo > lower) if strict else bool(lo >= lower)
        if ok and strict and lower == 0.0:
            ok = bool(lo >= MAGNITUDE_RANGE[0])
    if ok and upper is not None:
        ok = bool(hi <= upper)
    if ok:
        if extent is not None:
            extent += (float(lo), float(hi))
        return arr
    parts = []
    if finite:
        parts.append("finite")
    if lower is not None:
        parts.append(f"{'>' if strict else '>='} {lower}")
    if upper is not None:
        parts.append(f"<= {upper}")
    if not parts:  # finite=False and no bound: only NaN is refused
        parts.append("a number (not NaN)")
    suffix = f" ({meaning})" if meaning else ""
    bad = np.isnan(arr)
    if finite:
        bad = bad | ~np.isfinite(arr)
    if lower is not None:
        bad = bad | ((arr <= lower) if strict else (arr < lower))
    if upper is not None:
        bad = bad | (arr > upper)
    if not bad.any():  # only the magnitude is out of range
        scale = strict and lower == 0.0
        parts.append(f"within {MAGNITUDE_RANGE[0]:g}..{MAGNITUDE_RANGE[1]:g}" if scale
                     else f"at most {MAGNITUDE_RANGE[1]:g} in magnitude")
        big = np.abs(arr) > MAGNITUDE_RANGE[1]
        bad = big | ((arr < MAGNITUDE_RANGE[0]) if scale else big)
    expected = " and ".join(parts)
    raise ValueError(f"{name} must be {expected}{suffix}, got {_describe(arr, bad)}")


def as_scalar(name: str, value: ArrayLike, **checks: Any) -> float:
    """One real number, checked as :func:`as_float_array` checks it, as a Python float.

    Parameters
    ----------
    name : str
        Parameter name used in error messages.
    value : float
        One real number (an int, a float, a NumPy scalar or a 0-d array).
    **checks
        Keywords of :func:`as_float_array` (``lower``, ``strict``, ``upper``,
        ``meaning``, ...).

    Returns
    -------
    float

    Raises
    ------
    ValueError
        As :func:`as_float_array`, and for an array of any other shape than ``()``.

    Examples
    --------
    >>> as_scalar("speed", np.int64(1), lower=0.0)
    1.0
    >>> as_scalar("speed", [0.1, 0.2])
    Traceback (most recent call last):
    ...
    ValueError: speed must be one number, got shape (2,): [0.1, 0.2]
    """
    arr = as_float_array(name, value, **checks)
    if arr.ndim:
        meaning = checks.get("meaning")
        what = f"one number ({meaning})" if meaning else "one number"
        raise ValueError(f"{name} must be {what}, got shape {arr.shape}: {value!r}")
    return float(arr)


def broadcast_named(**arrays: NDArray[Any]) -> tuple[int, ...]:
    """Return the broadcast shape of named arrays, or say which ones clash.

    Parameters
    ----------
    **arrays : numpy.ndarray
        The arrays to broadcast, keyed by parameter name.

    Returns
    -------
    tuple of int
        The common broadcast shape.

    Raises
    ------
    ValueError
        If the shapes do not broadcast; the message lists every parameter shape.

    Examples
    --------
    >>> broadcast_named(mu=np.zeros(3), d_ro=np.zeros((2, 1)))
    (2, 3)
    """
    shapes = [a.shape for a in arrays.values()]
    if all(sh == shapes[0] for sh in shapes):
        return tuple(shapes[0])
    try:
        return tuple(np.broadcast_shapes(*shapes))
    except ValueError:
        listed = ", ".join(f"{k} with shape {v.shape}" for k, v in arrays.items())
        raise ValueError(
            f"parameters do not broadcast together under NumPy rules: {listed}"
        ) from None


def check_contact(
    contact: ArrayLike,
    width: FloatArray | None,
    *,
    rtol: float = 1e-12,
) -> tuple[FloatArray, FloatArray]:
    """Validate a contact segment ``(y_1, y_2)`` on the pushed face.

    Parameters
    ----------
    contact : array_like, shape (..., 2)
        Contact endpoints in the object frame, ``y_1 <= y_2``.
    width : numpy.ndarray or None
        Extent of the pushed face; the contact must lie within
        ``[-width/2, width/2]``. ``None`` skips that check.
    rtol : float, optional
        Relative slack (times ``width``) allowed on the face limits, default 1e-12.

    Returns
    -------
    y_1, y_2 : numpy.ndarray
        The endpoints, shape ``(...)``.

    Raises
    ------
    ValueError
        If the last axis is not of length 2, an endpoint is not finite,
        ``y_1 > y_2``, or the segment leaves the face.

    Examples
    --------
    >>> check_contact((-0.1, 0.2), np.float64(0.48))
    (array(-0.1), array(0.2))
    >>> check_contact((0.2, -0.1), None)
    Traceback (most recent call last):
    ...
    ValueError: contact must have y_1 <= y_2, got (0.2, -0.1)
    """
    arr = as_float_array("contact", contact, meaning="contact endpoints (y_1, y_2) in metres")
    if arr.ndim == 0 or arr.shape[-1] != 2:
        raise ValueError(
            f"contact must have shape (..., 2) holding (y_1, y_2), got shape {arr.shape}"
        )
    y1, y2 = arr[..., 0], arr[..., 1]
    if arr.shape == (2,) and (width is None or width.ndim == 0):  # one contact: plain floats
        a, b = arr.tolist()
        reach = math.inf if width is None else (0.5 + 0.5 * rtol) * float(width)
        if a <= b and -reach <= a and b <= reach:
            return y1, y2
    bad = y1 > y2
    if bad.any():
        idx = tuple(int(i) for i in np.argwhere(bad)[0]) if bad.ndim else ()
        raise ValueError(
            f"contact must have y_1 <= y_2, got ({y1[idx].item()!r}, {y2[idx].item()!r})"
            + (f" at index {idx}" if idx else "")
        )
    if width is not None:
        limit = (0.5 + 0.5 * rtol) * width
        out = (y1 < -limit) | (y2 > limit)
        if out.any():
            shape = np.broadcast_shapes(out.shape, y1.shape)
            idx = tuple(int(i) for i in np.argwhere(np.broadcast_to(out, shape))[0])
            half = np.broadcast_to(0.5 * width, shape)[idx].item()
            a, b = np.broadcast_to(y1, shape)[idx].item(), np.broadcast_to(y2, shape)[idx].item()
            raise ValueError(
                "contact must lie on the pushed face, -width/2 <= y_1 <= y_2 <= width/2 = "
                f"{half!r}, got ({a!r}, {b!r})" + (f" at index {idx}" if idx else "")
            )
    return y1, y2


def scalar_or_array(value: NDArray[Any]) -> Any:
    """Return a NumPy scalar for 0-d arrays, the array itself otherwise.

    Parameters
    ----------
    value : numpy.ndarray
        Any array.

    Returns
    -------
    numpy.generic or numpy.ndarray
        ``value[()]`` when ``value.ndim == 0``.

    Examples
    --------
    >>> scalar_or_array(np.array(2.0))
    np.float64(2.0)
    """
    if isinstance(value, np.generic):
        return value
    return value[()] if value.ndim == 0 else value


def as_d_ro(d_ro: ArrayLike, extent: list[float] | None = None) -> FloatArray:
    """``d_ro``, x of the object centre in R (metres, > 0), validated: one message everywhere.

    Parameters
    ----------
    d_ro : array_like
        The value to check.
    extent : list, optional
        As in :func:`as_float_array`.

    Returns
    -------
    numpy.ndarray
        As :func:`as_float_array`.

    Examples
    --------
    >>> as_d_ro(0.66)
    array(0.66)
    """
    return as_float_array("d_ro", d_ro, lower=0.0, strict=True,
                          meaning="x of the object centre in R, metres", extent=extent)


def as_y_o(y_o: ArrayLike, extent: list[float] | None = None) -> FloatArray:
    """``y_o``, y of the object centre in R (metres), validated: one message everywhere.

    Parameters
    ----------
    y_o : array_like
        The value to check.
    extent : list, optional
        As in :func:`as_float_array`.

    Returns
    -------
    numpy.ndarray
        As :func:`as_float_array`.

    Examples
    --------
    >>> as_y_o(-0.05)
    array(-0.05)
    """
    return as_float_array("y_o", y_o, meaning="y of the object centre in R, metres",
                          extent=extent)
