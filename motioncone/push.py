"""The description of a push: what every layer above the mechanics speaks.

A :class:`PushConfiguration` holds what a push is made of: the friction at the
bumper, where the object sits in the robot frame R, its footprint, the bumper or
the contact segment, and the object's limit surface, validated once when it is
built. It is the one form of a push: the bounds, the robust and unknown-load
bounds, the simulator and the plots take one as their first argument and read
its attributes (only :func:`~motioncone.compute_curvature_bounds` keeps a keyword
convenience, ``compute_curvature_bounds(mu, d_ro, depth=..., ...)``, which builds
one). Every field broadcasts (NumPy rules): one description can hold a batch.

Users describe the bumper by its width and lateral offset on the robot
(:meth:`PushConfiguration.from_bumper`); the contact segment in O follows from
it and from where the box sits (:func:`contact_from_bumper`, and back,
:func:`bumper_from_contact`). :meth:`PushConfiguration.from_pressure` turns a
load distribution and where the box sits into the O-frame parameters.

:func:`resolve_limit_surface` is the one place where a user's choice of limit
surface (``None``, ``"ellipsoid"``, ``"exact"`` or any
:class:`~motioncone.LimitSurface`, such as an
:class:`~motioncone.EllipsoidalLimitSurface` or an
:class:`~motioncone.ExactLimitSurface`) becomes a limit-surface object, with one
set of checks and messages.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, cast

import numpy as np
from numpy.typing import ArrayLike

from ._checks import (
    MAGNITUDE_RANGE,
    FloatArray,
    as_d_ro,
    as_float_array,
    as_y_o,
    broadcast_named,
    check_contact,
)
from .exact_limit_surface import ExactLimitSurface
from .limit_surface import EllipsoidalLimitSurface, LimitSurface, gamma_rectangle
from .pressure import PressureDistribution

__all__ = [
    "PushConfiguration",
    "bumper_from_contact",
    "contact_from_bumper",
    "resolve_limit_surface",
]

#: Relative agreement required between a limit surface's own extent and the depth and
#: width a caller gives with it (rounding of ``depth + 2 c_x`` and the like).
EXTENT_RTOL = 1e-9

_CHOICES = (
    "limit_surface must be None (the ellipsoid of a uniform pressure on the depth x width "
    "footprint), 'ellipsoid', 'exact' (the exact surface of that pressure), or a "
    "LimitSurface (an EllipsoidalLimitSurface, an ExactLimitSurface or another model)"
)

LimitSurfaceLike = LimitSurface | str | None


def resolve_limit_surface(
    limit_surface: LimitSurfaceLike, depth: Any, width: Any
) -> LimitSurface:
    """The limit-surface object of a user's choice, checked against the footprint.

    Parameters
    ----------
    limit_surface : None, "ellipsoid", "exact" or LimitSurface
        ``None`` and ``"ellipsoid"``: the paper's ellipsoid of a uniform pressure
        on the ``depth x width`` footprint; ``"exact"``: the exact surface of that
        pressure (closed form, batched over footprints); a surface object (any
        :class:`~motioncone.LimitSurface`) is returned as it is, once checked.
    depth, width : numpy.ndarray or None
        The object's extent in O (validated), or ``None`` when no geometry is
        known (then only an ellipsoid object can be used).

    Returns
    -------
    LimitSurface
        The surface.

    Raises
    ------
    ValueError
        For an unknown choice; for a string or ``None`` without a footprint; for
        a surface whose extent in O (:attr:`~motioncone.LimitSurface.extent_O`)
        differs from ``depth`` and ``width`` (the message names both).

    Examples
    --------
    >>> ls = resolve_limit_surface(None, np.asarray(0.32), np.asarray(0.48))
    >>> round(float(ls.gamma), 4)
    6.4559
    >>> resolve_limit_surface("exact", np.asarray(0.32), np.asarray(0.48)).matrix is None
    True
    """
    if limit_surface is None or isinstance(limit_surface, str):
        if limit_surface not in (None, "ellipsoid", "exact"):
            raise ValueError(f"{_CHOICES}, got {limit_surface!r}")
        if depth is None or width is None:
            raise ValueError(
                f"limit_surface={limit_surface!r} needs the object's footprint: pass depth "
                "and width too"
            )
        if limit_surface == "exact":
            return ExactLimitSurface.uniform_rectangle(depth, width)
        return EllipsoidalLimitSurface(gamma_rectangle(depth, width))
    if not isinstance(limit_surface, LimitSurface):
        raise ValueError(f"{_CHOICES}, got {limit_surface!r}")
    if limit_surface.extent_O is not None and depth is not None and width is not None:
        _check_extent(limit_surface, depth, width)
    return limit_surface


def _check_extent(surface: LimitSurface, depth: Any, width: Any) -> None:
    own_depth, own_width = cast(tuple[Any, Any], surface.extent_O)
    footprint = surface.footprint if surface.footprint is not None else (own_depth, own_width)
    for name, given, own in (("depth", depth, own_depth), ("width", width, own_width)):
        if not np.allclose(given, own, rtol=EXTENT_RTOL, atol=0.0):
            raise ValueError(
                f"limit_surface belongs to an object with {name} = {_show(own)} m in O "
                f"(its footprint is {_show(footprint[0])} x "
                f"{_show(footprint[1])} m, centre of friction "
                f"{np.round(surface.centre, 12).tolist()!r}), but {name} = {_show(given)} was "
                "given; "
                "build the push with PushConfiguration.from_pressure, or pass the surface's "
                "extent_O"
            )


def _show(x: Any) -> str:
    """A value for a message: a float for a scalar, a list for an array."""
    arr = np.asarray(x, dtype=float)
    return repr(float(arr)) if arr.ndim == 0 else repr(arr.tolist())


def contact_from_bumper(bumper: ArrayLike, y_o: ArrayLike, width: ArrayLike) -> FloatArray:
    """The contact segment in O where a bumper meets the pushed face.

    Parameters
    ----------
    bumper : array_like, shape (..., 2)
        The bumper's extent ``(y_lo, y_hi)`` across the robot, in R, metres.
    y_o : array_like
        y of the object centre in R, metres.
    width : array_like
        Extent of the pushed face (symmetric about O), metres, > 0.

    Returns
    -------
    numpy.ndarray, shape (..., 2)
        ``(y_1, y_2)`` in O: the face ``[-width/2, width/2]`` cut by the bumper
        ``[y_lo - y_o, y_hi - y_o]``.

    Raises
    ------
    ValueError
        If the bumper does not reach the face (no contact, so no push).

    Examples
    --------
    >>> contact_from_bumper((-0.3, 0.1), 0.05, 0.48).round(6).tolist()
    [-0.24, 0.05]
    """
    b = as_float_array("bumper", bumper, meaning="bumper extent (y_lo, y_hi) in R, metres")
    if b.ndim == 0 or b.shape[-1] != 2:
        raise ValueError(f"bumper must have shape (..., 2) holding (y_lo, y_hi), got {bumper!r}")
    if np.any(b[..., 0] > b[..., 1]):
        raise ValueError(f"bumper must have y_lo <= y_hi, got {bumper!r}")
    y = as_y_o(y_o)
    w = as_float_array("width", width, lower=0.0, strict=True, meaning="metres")
    broadcast_named(bumper=b[..., 0], y_o=y, width=w)
    y1 = np.maximum(b[..., 0] - y, -0.5 * w)
    y2 = np.minimum(b[..., 1] - y, 0.5 * w)
    if np.any(y1 > y2):
        raise ValueError(
            f"bumper {_show(b)} (in R) does not reach the pushed face, which spans "
            f"y_o -+ width/2 = {np.asarray(y - 0.5 * w).tolist()!r} .. "
            f"{np.asarray(y + 0.5 * w).tolist()!r}: no contact, no push"
        )
    return np.stack(np.broadcast_arrays(y1, y2), axis=-1)


def bumper_from_contact(contact: ArrayLike, y_o: ArrayLike) -> FloatArray:
    """The shortest bumper, in R, that makes a given contact segment.

    Parameters
    ----------
    contact : array_like, shape (..., 2)
        ``(y_1, y_2)`` in O.
    y_o : array_like
        y of the object centre in R, metres.

    Returns
    -------
    numpy.ndarray, shape (..., 2)
        ``(y_o + y_1, y_o + y_2)``: the bumper's extent in R.

    Examples
    --------
    >>> bumper_from_contact((-0.24, 0.05), 0.05).round(6).tolist()
    [-0.19, 0.1]
    """
    y1, y2 = check_contact(contact, None)
    y = as_y_o(y_o)
    broadcast_named(contact=y1, y_o=y)
    return np.stack(np.broadcast_arrays(y + y1, y + y2), axis=-1)


@dataclass(frozen=True, eq=False)  # its fields are arrays: identity, like numpy arrays
class PushConfiguration:
    """What a push is made of, validated once; every field broadcasts.

    Parameters
    ----------
    mu : array_like
        Bumper-object Coulomb friction coefficient, finite, >= 0.
    d_ro : array_like
        x of the object centre (its centre of friction) in R, metres, > 0.
    y_o : array_like, optional
        y of the object centre in R, metres (default 0).
    depth, width : array_like, optional
        The object's extent in O along the push and across it, metres, > 0
        (both or neither; without them only the paper's closed form applies).
    contact : array_like, shape (..., 2), optional
        Contact segment ``(y_1, y_2)`` on the face, in O. Default: where the
        bumper meets the face, or the whole face when no bumper is given.
    limit_surface : optional
        As :func:`resolve_limit_surface` takes it; stored resolved (``None``
        stays ``None``, meaning the paper's ellipsoid of the footprint).
    bumper : array_like, shape (..., 2), optional
        The bumper's extent ``(y_lo, y_hi)`` across the robot in R, metres
        (``None``: wider than anything the box can slide over).

    Raises
    ------
    ValueError
        For a value out of range, shapes that do not broadcast, a contact off
        the face or outside the bumper, or a limit surface that does not fit the
        footprint; the message names the parameter and the value.

    Examples
    --------
    >>> push = PushConfiguration.from_bumper(0.2, 0.66, depth=0.32, width=0.48,
    ...                                      bumper_width=0.3, bumper_offset=0.1)
    >>> push.contact.round(6).tolist()
    [-0.05, 0.24]
    """

    mu: Any
    d_ro: Any
    y_o: Any = 0.0
    depth: Any = None
    width: Any = None
    contact: Any = None
    limit_surface: Any = None
    bumper: Any = None

    def __post_init__(self) -> None:
        # the validation's extremes of mu, d_ro, y_o, depth and width (min, max): the
        # bounds read them to pick the scale and to skip the pole check
        ext: dict[str, list[float]] = {n: [] for n in ("mu", "d_ro", "y_o", "depth", "width")}
        mu = as_float_array("mu", self.mu, lower=0.0, meaning="a Coulomb friction coefficient",
                            extent=ext["mu"])
        d = as_d_ro(self.d_ro, ext["d_ro"])
        y = as_y_o(self.y_o, ext["y_o"])
        object.__setattr__(self, "mu", mu)
        object.__setattr__(self, "d_ro", d)
        object.__setattr__(self, "y_o", y)
        object.__setattr__(self, "_extents", ext)
        if (self.depth is None) != (self.width is None):
            given, missing = ("depth", "width") if self.width is None else ("width", "depth")
            raise ValueError(
                f"depth and width must be given together: got {given} but not {missing}")
        if self.depth is None:
            for name in ("contact", "limit_surface", "bumper"):
                value = getattr(self, name)
                if value is not None:
                    raise ValueError(
                        f"{name} needs the object geometry: pass depth and width too, got "
                        f"{name}={value!r} without them"
                    )
            broadcast_named(mu=mu, d_ro=d, y_o=y)
            return
        self._validate_geometry(mu, d, y, ext)

    def _validate_geometry(self, mu: FloatArray, d: FloatArray, y: FloatArray,
                           ext: dict[str, list[float]]) -> None:
        """Check and store depth, width, bumper, contact and the limit surface."""
        dep = as_float_array("depth", self.depth, lower=0.0, strict=True, meaning="metres",
                             extent=ext["depth"])
        wid = as_float_array("width", self.width, lower=0.0, strict=True, meaning="metres",
                             extent=ext["width"])
        broadcast_named(depth=dep, width=wid)
        bumper, contact = self.bumper, self.contact
        if bumper is not None:
            reach = contact_from_bumper(bumper, y, wid)
            object.__setattr__(self, "bumper", as_float_array("bumper", bumper))
        if contact is None:
            seg = reach if bumper is not None else np.stack(
                np.broadcast_arrays(-0.5 * wid, 0.5 * wid), axis=-1)
        else:
            seg = as_float_array("contact", contact,
                                 meaning="contact endpoints (y_1, y_2) in metres")
            y1, y2 = check_contact(seg, wid)  # views of seg: no copy of a large batch
            if bumper is not None and (np.any(y1 < reach[..., 0] - EXTENT_RTOL * wid)
                                       or np.any(y2 > reach[..., 1] + EXTENT_RTOL * wid)):
                raise ValueError(
                    f"contact {contact!r} must lie where the bumper {bumper!r} meets the "
                    f"face, {reach.tolist()!r} in O"
                )
        broadcast_named(mu=mu, d_ro=d, y_o=y, depth=dep, width=wid, contact=seg[..., 0])
        surface = (None if self.limit_surface is None
                   else resolve_limit_surface(self.limit_surface, dep, wid))
        if surface is not None and surface.matrix is not None:  # an ellipsoid's gamma batch
            broadcast_named(mu=mu, depth=dep, limit_surface=np.asarray(surface.gamma))
        for name, value in (("depth", dep), ("width", wid), ("contact", seg),
                            ("limit_surface", surface)):
            object.__setattr__(self, name, value)

    @classmethod
    def _trusted(cls, mu: Any, d_ro: Any, y_o: Any, depth: Any, width: Any, contact: Any,
                 limit_surface: Any, bumper: Any) -> PushConfiguration:
        """A push of fields known to be valid (a valid push rescaled): no checks."""
        push = object.__new__(cls)
        for name, value in (("mu", mu), ("d_ro", d_ro), ("y_o", y_o), ("depth", depth),
                            ("width", width), ("contact", contact),
                            ("limit_surface", limit_surface), ("bumper", bumper),
                            ("_extents", None)):
            object.__setattr__(push, name, value)
        return push

    @classmethod
    def from_bumper(
        cls, mu: ArrayLike, d_ro: ArrayLike, *, depth: ArrayLike, width: ArrayLike,
        bumper_width: ArrayLike, bumper_offset: ArrayLike = 0.0, y_o: ArrayLike = 0.0,
        limit_surface: LimitSurfaceLike = None,
    ) -> PushConfiguration:
        """A push by a bumper of a given width, centred ``bumper_offset`` left of R's x axis.

        Parameters
        ----------
        mu, d_ro, depth, width, y_o, limit_surface
            As in the class.
        bumper_width : array_like
            The bumper's width, metres, > 0.
        bumper_offset : array_like, optional
            y of the bumper's middle in R, metres (default 0).

        Returns
        -------
        PushConfiguration
            With ``bumper`` set and ``contact`` where it meets the face.
        """
        bw = as_float_array("bumper_width", bumper_width, lower=0.0, strict=True,
                            meaning="metres")
        off = as_float_array("bumper_offset", bumper_offset, meaning="metres")
        broadcast_named(bumper_width=bw, bumper_offset=off)
        bumper = np.stack(np.broadcast_arrays(off - 0.5 * bw, off + 0.5 * bw), axis=-1)
        try:
            return cls(mu, d_ro, y_o, depth, width, None, limit_surface, bumper)
        except ValueError as exc:
            if "does not reach the pushed face" not in str(exc):
                raise
            raise ValueError(
                f"bumper_offset = {_show(off)} and bumper_width = {_show(bw)} put the bumper "
                f"beside the box: {exc}"
            ) from None

    @classmethod
    def from_pressure(
        cls, pressure: PressureDistribution, mu: ArrayLike, d_centre: float,
        y_centre: float = 0.0, *, contact: ArrayLike | None = None,
        bumper: ArrayLike | None = None, mu_g: float = 1.0, normal_force: float = 1.0,
    ) -> PushConfiguration:
        """A push of an object with a given load distribution, placed by its footprint.

        Parameters
        ----------
        pressure : PressureDistribution
            The support pressure (in its footprint frame).
        mu : array_like
            Bumper-object friction.
        d_centre, y_centre : float
            The footprint's geometric centre in R, metres.
        contact : array_like, shape (2,), optional
            Contact segment on the face in the *footprint* frame (default: the
            whole face, or where ``bumper`` meets it).
        bumper : array_like, shape (2,), optional
            The bumper's extent in R.
        mu_g, normal_force : float, optional
            Scale of the exact limit surface (never changes a bound).

        Returns
        -------
        PushConfiguration
            In O: ``d_ro``, ``y_o`` locate the centre of friction, ``depth`` is
            twice its distance to the pushed face, ``width`` twice the farthest
            face end from O's centre line, and ``limit_surface`` is the exact
            surface of ``pressure``.

        Examples
        --------
        >>> p = PressureDistribution.point_supports(
        ...     [(-0.1, 0.0), (0.1, 0.0)], [1, 3], depth=0.32, width=0.48)
        >>> push = PushConfiguration.from_pressure(p, 0.2, 0.66)
        >>> round(float(push.d_ro), 3), round(float(push.depth), 3), push.contact.tolist()
        (0.71, 0.42, [-0.24, 0.24])
        """
        if not isinstance(pressure, PressureDistribution):
            raise ValueError(
                f"pressure must be a PressureDistribution, got {type(pressure).__name__}"
            )
        surface = ExactLimitSurface(pressure, mu_g, normal_force)
        cx, cy = (float(c) for c in surface.centre)
        depth_o, width_o = surface.extent_O
        d = as_float_array("d_centre", d_centre, meaning="metres")
        y = as_float_array("y_centre", y_centre, meaning="metres")
        if np.any(d + cx <= 0):
            raise ValueError(
                "d_centre must put the centre of friction ahead of the wheel axis, d_centre + "
                f"{cx!r} > 0 (the centre of friction is {cx!r} m ahead of the footprint's "
                f"centre), got d_centre = {_show(d)}"
            )
        lo, hi = MAGNITUDE_RANGE
        if np.any(d + cx < lo) or np.any(d + cx > hi):  # d_ro, the centre's distance
            raise ValueError(
                f"d_centre + {cx!r} (the centre of friction's distance ahead of the wheel "
                f"axis, d_ro) must be within {lo:g}..{hi:g} m, got d_centre = {_show(d)}"
            )
        if contact is None:
            face = np.array(surface.face_O)
            seg = face if bumper is None else contact_from_bumper(bumper, y + cy, width_o)
            seg = np.clip(seg, face[0], face[1])
        else:
            y1, y2 = check_contact(contact, np.asarray(pressure.width))
            seg = np.stack([y1 - cy, y2 - cy], axis=-1)
        return cls(mu, d + cx, y + cy, depth_o, width_o, seg, surface, bumper)

    @property
    def geometry(self) -> dict[str, Any]:
        """Everything but ``mu``, as the keyword form takes it (``f(mu, **push.geometry)``)."""
        return dict(d_ro=self.d_ro, y_o=self.y_o, depth=self.depth, width=self.width,
                    contact=self.contact, limit_surface=self.limit_surface,
                    bumper=self.bumper)

    @property
    def has_geometry(self) -> bool:
        """Whether the footprint is known (else only the paper's closed form applies)."""
        return self.depth is not None

    @property
    def shape(self) -> tuple[int, ...]:
        """Broadcast shape of the configurations it holds."""
        arrays: list[Any] = [self.mu, self.d_ro, self.y_o]
        if self.depth is not None:
            arrays += [self.depth, self.width, self.contact[..., 0]]
        return tuple(np.broadcast_shapes(*(np.shape(a) for a in arrays)))

    @property
    def footprint_frame(self) -> tuple[Any, Any, FloatArray] | None:
        """``(depth, width, centre)``: the object's footprint and its centre of friction in it.

        The footprint of the limit surface's load distribution when it has one
        (:attr:`~motioncone.LimitSurface.pressure`; the centre of friction then sits
        off the footprint's middle), else the ``depth x width`` rectangle centred at
        O; ``None`` without geometry. The footprint frame has O's axes, its origin at
        the footprint's middle.

        Examples
        --------
        >>> p = PressureDistribution.point_supports(
        ...     [(-0.1, 0.0), (0.1, 0.0)], [1, 3], depth=0.32, width=0.48)
        >>> dep, wid, centre = PushConfiguration.from_pressure(p, 0.2, 0.66).footprint_frame
        >>> float(dep), float(wid), centre.round(3).tolist()
        (0.32, 0.48, [0.05, 0.0])
        """
        if self.depth is None:
            return None
        surface = self.limit_surface
        if surface is not None and surface.pressure is not None:
            p = surface.pressure
            return np.asarray(p.depth), np.asarray(p.width), np.asarray(p.centre, dtype=float)
        return self.depth, self.width, np.zeros(2)

    @property
    def face(self) -> tuple[Any, Any] | None:
        """The pushed face's ends ``(y_lo, y_hi)`` in O, metres (``None`` without geometry).

        ``-+ width/2`` for a footprint centred at O; shifted by the centre of friction's
        offset for a load distribution (:attr:`footprint_frame`).
        """
        frame = self.footprint_frame
        if frame is None:
            return None
        _, wid, centre = frame
        cy = centre[1]
        return -0.5 * wid - cy, 0.5 * wid - cy

    @property
    def extents(self) -> dict[str, list[float]] | None:
        """``(min, max)`` of ``mu``, ``d_ro``, ``y_o``, ``depth``, ``width``, found by the checks.

        An empty list for a field not given; ``None`` for a push built without checks
        (a checked push rescaled by the bounds). The bounds read them to pick their
        length scale without another pass over a large batch.
        """
        return cast(dict[str, list[float]] | None, getattr(self, "_extents", None))

    def surface(self) -> LimitSurface:
        """The limit-surface object (``None`` resolved to the footprint's ellipsoid)."""
        return resolve_limit_surface(self.limit_surface, self.depth, self.width)
