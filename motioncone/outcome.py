"""The outcome of a search, a plan or a run: one vocabulary of statuses.

Every planner and every run of the library reports a :class:`Status`; ``success`` is
the one word for "it did what was asked" (a path or plan found, a box delivered).
A :class:`Status` is a ``str`` enum: it compares equal to its value
(``Status.FOUND == "found"``), prints as it and goes into JSON as it.
"""

from __future__ import annotations

from enum import Enum

__all__ = ["SUCCESSES", "Status"]


class Status(str, Enum):
    """What became of a search, a plan or a run.

    Examples
    --------
    >>> Status("found") is Status.FOUND, Status.FOUND == "found", Status.FOUND.success
    (True, True, True)
    >>> str(Status.NO_PLAN), Status.NO_PLAN.success
    ('no_plan_at_resolution', False)
    """

    #: A path or plan was found.
    FOUND = "found"
    #: The box was delivered to its goal.
    DELIVERED = "delivered"
    #: The box was at its goal before anything moved.
    DELIVERED_AT_START = "delivered_at_start"
    #: No path or plan exists at the search's resolution (the search was exhausted).
    NO_PLAN = "no_plan_at_resolution"
    #: The search stopped at its expansion limit before it found one or was exhausted.
    EXPANSION_LIMIT = "expansion_limit"
    #: The start (robot or box) overlaps an obstacle.
    START_IN_COLLISION = "start_in_collision"
    #: The goal overlaps an obstacle.
    GOAL_IN_COLLISION = "goal_in_collision"
    #: The start (robot or box) is outside the workspace.
    START_OUTSIDE_WORKSPACE = "start_outside_workspace"
    #: The goal is outside the workspace.
    GOAL_OUTSIDE_WORKSPACE = "goal_outside_workspace"
    #: A run ended (its time or its steps) without delivering the box.
    NOT_DELIVERED = "not_delivered"
    #: The push's sticking bounds leave no curvature on one side of straight
    #: (``k_min < 0 < k_max`` fails: zero friction, a point contact, a contact off the
    #: centre line, no sticking motion at all): no planner can steer the box with it.
    UNSTEERABLE = "unsteerable"

    def __str__(self) -> str:
        return str(self.value)

    @property
    def success(self) -> bool:
        """Whether this status is a success (:data:`SUCCESSES`)."""
        return self in SUCCESSES


#: The statuses that are a success.
SUCCESSES = frozenset({Status.FOUND, Status.DELIVERED, Status.DELIVERED_AT_START})
