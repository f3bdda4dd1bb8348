"""motioncone: analytical planar-pushing mechanics.

Motion cones and stable-pushing curvature bounds for a differential-drive
robot pushing an object with a flat bumper, computed from first principles:
friction cones -> contact wrench cone -> limit surface -> object motion cone ->
nonholonomic plane -> robot motion cone -> ``k_min <= omega/v <= k_max``.

Frames, signs and units are in ``docs/conventions.md``.

Examples
--------
>>> import numpy as np
>>> from motioncone import compute_curvature_bounds
>>> b = compute_curvature_bounds(mu=np.tan(np.radians(12)), d_ro=0.66, depth=0.32, width=0.48)
>>> round(float(b.k_max), 5)
0.32206
"""

from __future__ import annotations

from . import sim
from ._checks import as_float_array, check_contact
from .bounds import LIMITS, REGIMES, CurvatureBounds, compute_curvature_bounds
from .closed_form import (
    closed_form_half_span,
    closed_form_is_valid,
    paper_curvature_bounds,
    point_contact_curvature,
)
from .contact import contact_jacobian, edge_wrenches, face_contact_points, wrench_from_force
from .exact_limit_surface import (
    EllipsoidFit,
    ExactLimitSurface,
    exact_curvature_bounds,
    rectangle_wrench_from_twist,
)
from .friction_cone import friction_cone_edges, friction_cone_facets, friction_half_angle
from .limit_surface import (
    EllipsoidalLimitSurface,
    gamma_disc,
    gamma_from_points,
    gamma_polygon,
    gamma_rectangle,
    mean_radius_rectangle,
)
from .motion_cone import (
    curvature_interval_from_half_planes,
    curvature_interval_from_robot_rays,
    nonholonomic_plane_normal,
    object_motion_cone,
    robot_command_from_twist,
    robot_half_planes,
    robot_motion_cone_rays,
    twist_from_robot_command,
)
from .polyhedral_cone import (
    PolyhedralCone,
    cone_from_facets,
    cone_from_rays,
    dual_cone,
    intersect_cone_with_plane,
)
from .pressure import PressureDistribution
from .robust import RobustCurvatureBounds, compute_robust_curvature_bounds
from .wrench_cone import (
    FACE_FACET_NAMES,
    face_wrench_cone_facets,
    face_wrench_cone_rays,
    wrench_cone_from_contacts,
)

__version__ = "0.1.0"

__all__ = [
    "FACE_FACET_NAMES",
    "LIMITS",
    "REGIMES",
    "CurvatureBounds",
    "EllipsoidFit",
    "EllipsoidalLimitSurface",
    "ExactLimitSurface",
    "PolyhedralCone",
    "PressureDistribution",
    "RobustCurvatureBounds",
    "__version__",
    "as_float_array",
    "check_contact",
    "closed_form_half_span",
    "closed_form_is_valid",
    "compute_curvature_bounds",
    "compute_robust_curvature_bounds",
    "cone_from_facets",
    "cone_from_rays",
    "contact_jacobian",
    "curvature_interval_from_half_planes",
    "curvature_interval_from_robot_rays",
    "dual_cone",
    "edge_wrenches",
    "exact_curvature_bounds",
    "face_contact_points",
    "face_wrench_cone_facets",
    "face_wrench_cone_rays",
    "friction_cone_edges",
    "friction_cone_facets",
    "friction_half_angle",
    "gamma_disc",
    "gamma_from_points",
    "gamma_polygon",
    "gamma_rectangle",
    "intersect_cone_with_plane",
    "mean_radius_rectangle",
    "nonholonomic_plane_normal",
    "object_motion_cone",
    "paper_curvature_bounds",
    "point_contact_curvature",
    "rectangle_wrench_from_twist",
    "robot_command_from_twist",
    "robot_half_planes",
    "robot_motion_cone_rays",
    "sim",
    "twist_from_robot_command",
    "wrench_cone_from_contacts",
    "wrench_from_force",
]
