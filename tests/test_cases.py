"""The robots and boxes of the paper, and what a robot's geometry accepts."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from motioncone.cases import (
    BOXER,
    HUSKY,
    HUSKY_BODY,
    PAPER_BOX,
    PAPER_LARGE_BOX,
    PAPER_MU,
    PAPER_PUSH,
    ROBOTS,
    Robot,
)


def test_the_husky_pushes_the_papers_box_as_the_paper_does() -> None:
    """d_ro = 0.50 + 0.32 / 2 = 0.66 m, the 0.67 m bumper centred: the paper's push."""
    push = HUSKY.push(*PAPER_BOX)
    assert float(push.d_ro) == 0.66 == float(PAPER_PUSH.d_ro)
    assert push.bumper.tolist() == [-0.335, 0.335]
    assert push.contact.tolist() == PAPER_PUSH.contact.tolist() == [-0.24, 0.24]
    assert float(push.mu) == PAPER_MU
    assert HUSKY.body == HUSKY_BODY
    assert (HUSKY_BODY.length, HUSKY_BODY.width) == (0.985, 0.67)


def test_the_presets_have_the_papers_sizes() -> None:
    assert (HUSKY.length, HUSKY.width, HUSKY.bumper_width) == (0.97, 0.67, 0.67)
    assert (BOXER.length, BOXER.width, BOXER.bumper_width) == (0.75, 0.55, 0.55)
    assert ROBOTS == {"husky": HUSKY, "boxer": BOXER}
    assert tuple(PAPER_LARGE_BOX) == (0.39, 0.59)


def test_the_footprint_is_the_body_behind_the_bumper_line() -> None:
    """Husky: x from 0.50 - 0.985 = -0.485 to 0.50 m, y +-0.335 m."""
    x, y, hx, hy = HUSKY.footprint
    assert (x - hx, x + hx) == pytest.approx((-0.485, 0.50), abs=1e-12)
    assert (y - hy, y + hy) == pytest.approx((-0.335, 0.335), abs=1e-12)
    assert HUSKY.radius == pytest.approx(np.hypot(0.50, 0.335), abs=1e-12)


def test_a_bumper_wider_than_the_body_widens_the_footprint() -> None:
    r = Robot("cart", 0.8, 0.5, bumper_width=0.6, bumper_offset=0.1)  # ends at -0.2, 0.4
    x, y, hx, hy = r.footprint
    assert (y - hy, y + hy) == pytest.approx((-0.25, 0.4))
    assert (x - hx, x + hx) == pytest.approx((-0.4, 0.4))


def test_the_boxer_pushes_the_large_box_where_its_bumper_meets_it() -> None:
    push = BOXER.push(*PAPER_LARGE_BOX)
    assert float(push.d_ro) == pytest.approx(0.375 + 0.195)
    assert push.contact.tolist() == pytest.approx([-0.275, 0.275])


@pytest.mark.parametrize(("change", "name"), [
    (dict(length=0.0), "length"),
    (dict(width=-1.0), "width"),
    (dict(bumper_width=float("nan")), "bumper_width"),
    (dict(bumper_width=2.0), "bumper_width"),           # a bumper wider than reason
    (dict(bumper_offset=0.6), "bumper_offset"),         # a bumper off to one side
    (dict(axle_to_bumper=0.0), "axle_to_bumper"),       # the bumper on the axle
    (dict(axle_to_bumper=-0.2), "axle_to_bumper"),      # the box face behind the axle
    (dict(axle_to_bumper=1.0), "axle_to_bumper"),       # the axle behind the robot
    (dict(name=""), "name"),
])
def test_nonsense_geometry_is_a_value_error_naming_the_parameter(change: dict, name: str) -> None:
    with pytest.raises(ValueError, match=name):
        dataclasses.replace(HUSKY, **change)


def test_a_box_beside_the_bumper_is_refused() -> None:
    """y_o puts the 0.48 m face beyond a 0.67 m bumper's end: no contact."""
    with pytest.raises(ValueError, match="bumper"):
        HUSKY.push(0.32, 0.48, y_o=0.6)
    with pytest.raises(ValueError, match="depth"):
        HUSKY.push(-0.32, 0.48)
