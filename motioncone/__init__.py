"""motioncone: analytical planar-pushing mechanics.

Motion cones and stable-pushing curvature bounds for a differential-drive
robot pushing an object with a flat bumper, computed from first principles:
friction cones -> contact wrench cone -> limit surface -> object motion cone ->
nonholonomic plane -> robot motion cone -> ``k_min <= omega/v <= k_max``.

The top level holds what a user calls; each mechanical object has its own module
(``friction_cone``, ``contact``, ``wrench_cone``, ``limit_surface``,
``exact_limit_surface``, ``pressure``, ``polyhedral_cone``, ``motion_cone``,
``closed_form``), the independent routes that cross-check the core are in
``motioncone.reference``, the simulator in ``motioncone.sim``. Frames, signs and
units are in ``docs/conventions.md``; the layers in ``docs/architecture.md``.

Examples
--------
>>> from motioncone import compute_curvature_bounds
>>> from motioncone.cases import PAPER_MU, PAPER_PUSH
>>> b = compute_curvature_bounds(mu=PAPER_MU, d_ro=0.66, depth=0.32, width=0.48)
>>> round(float(b.k_max), 5)
0.32206
>>> float(compute_curvature_bounds(PAPER_PUSH).k_max) == float(b.k_max)
True
>>> import motioncone
>>> "importlib" in dir(motioncone) or "Any" in dir(motioncone)
False
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

#: Where each top-level name lives: name -> module. ``import motioncone`` imports
#: none of them (nor scipy.optimize, nor the simulator): each module is imported when
#: one of its names is first used (PEP 562).
_LAZY = {
    **dict.fromkeys(("LIMITS", "REGIMES", "CurvatureBounds", "compute_curvature_bounds"),
                    "motioncone.bounds"),
    **dict.fromkeys(("closed_form_half_span", "closed_form_is_valid",
                     "paper_curvature_bounds", "point_contact_curvature"),
                    "motioncone.closed_form"),
    "contact_jacobian": "motioncone.contact",
    "ExactLimitSurface": "motioncone.exact_limit_surface",
    **dict.fromkeys(("EllipsoidalLimitSurface", "LimitSurface", "gamma_disc",
                     "gamma_from_points", "gamma_polygon", "gamma_rectangle"),
                    "motioncone.limit_surface"),
    **dict.fromkeys(("robot_command_from_twist", "twist_from_robot_command"),
                    "motioncone.motion_cone"),
    "PressureDistribution": "motioncone.pressure",
    **dict.fromkeys(("PushConfiguration", "bumper_from_contact", "contact_from_bumper"),
                    "motioncone.push"),
    **dict.fromkeys(("RobustCurvatureBounds", "compute_robust_curvature_bounds"),
                    "motioncone.robust"),
    **dict.fromkeys(("face_wrench_cone_facets", "face_wrench_cone_rays"),
                    "motioncone.wrench_cone"),
    **dict.fromkeys(("simulate_push", "PushTrajectory"), "motioncone.sim"),
}
_SUBMODULES = ("sim", "plot", "symbolic", "reference", "cases", "outcome", "poses",
               "numerics")

if TYPE_CHECKING:  # the same names, for type checkers and editors
    from .bounds import LIMITS, REGIMES, CurvatureBounds, compute_curvature_bounds
    from .closed_form import (
        closed_form_half_span,
        closed_form_is_valid,
        paper_curvature_bounds,
        point_contact_curvature,
    )
    from .contact import contact_jacobian
    from .exact_limit_surface import ExactLimitSurface
    from .limit_surface import (
        EllipsoidalLimitSurface,
        LimitSurface,
        gamma_disc,
        gamma_from_points,
        gamma_polygon,
        gamma_rectangle,
    )
    from .motion_cone import robot_command_from_twist, twist_from_robot_command
    from .pressure import PressureDistribution
    from .push import PushConfiguration, bumper_from_contact, contact_from_bumper
    from .robust import RobustCurvatureBounds, compute_robust_curvature_bounds
    from .sim import PushTrajectory, simulate_push
    from .wrench_cone import face_wrench_cone_facets, face_wrench_cone_rays

__all__ = [
    "LIMITS",
    "REGIMES",
    "CurvatureBounds",
    "EllipsoidalLimitSurface",
    "ExactLimitSurface",
    "LimitSurface",
    "PressureDistribution",
    "PushConfiguration",
    "PushTrajectory",
    "RobustCurvatureBounds",
    "__version__",
    "bumper_from_contact",
    "closed_form_half_span",
    "closed_form_is_valid",
    "compute_curvature_bounds",
    "compute_robust_curvature_bounds",
    "contact_from_bumper",
    "contact_jacobian",
    "face_wrench_cone_facets",
    "face_wrench_cone_rays",
    "gamma_disc",
    "gamma_from_points",
    "gamma_polygon",
    "gamma_rectangle",
    "paper_curvature_bounds",
    "point_contact_curvature",
    "robot_command_from_twist",
    "simulate_push",
    "twist_from_robot_command",
]


def __getattr__(name: str) -> Any:
    """Import a top-level name's module (or a subpackage) on first use."""
    if name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value  # later uses are plain attribute look-ups
        return value
    if name in _SUBMODULES:
        return importlib.import_module(f"motioncone.{name}")
    raise AttributeError(f"module 'motioncone' has no attribute {name!r}")


def __dir__() -> list[str]:
    """The public names, the subpackages and the module's dunders (no import helpers)."""
    dunders = {n for n in globals() if n.startswith("__") and n.endswith("__")}
    return sorted(set(__all__) | set(_SUBMODULES) | dunders)
